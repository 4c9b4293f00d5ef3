#pragma once
/// @file planning.hpp
/// Motion planning on Riemannian cubic splines (rcubic/spline.hpp), as free function
/// templates over the spline type, built on its public API only:
/// - planning/extrema.hpp: exact max |V| and max |V'|, per segment and overall, with where;
/// - planning/world_rates.hpp: omega = x V, omega' = x V', omega'' = x (V'' + V x V');
/// - planning/retiming.hpp: `Limits`, `retimed_uniform`, `retimed` (per-interval);
/// - planning/knot_times.hpp: the exact gradient dJ/dt_i and `optimise_times`;
/// - planning/knot_time_search.hpp: `minimise_over_knot_times`, generic over the objective;
/// - planning/sampling.hpp: batch and uniform sampling, sign-continuous quaternion streams;
/// - planning/spline_ends.hpp: `SplineEnds`, the end conditions a rebuild is given;
/// - planning/eigen_io.hpp: keyframes from Eigen quaternions or matrices, samples as Eigen.
/// docs/architecture.md ("Planning") explains the methods.

#include "planning/eigen_io.hpp"
#include "planning/extrema.hpp"
#include "planning/knot_time_search.hpp"
#include "planning/knot_times.hpp"
#include "planning/retiming.hpp"
#include "planning/sampling.hpp"
#include "planning/spline_ends.hpp"
#include "planning/world_rates.hpp"

// rcubic::precompiled: this area's instantiations for double, declared extern.
#if defined(RCUBIC_PRECOMPILED)
#define RCUBIC_PRECOMPILE_PLANNING
#include "precompiled/instantiations.hpp"
#endif
