#pragma once
/// @file spline/detail/input_checks.hpp
/// The checks of a spline solve's options and of its result's representability, shared by
/// CubicSpline and HermiteSegment.

#include <cmath>
#include <span>
#include <string>

#include "../../error.hpp"
#include "../../validate.hpp"
#include "../options.hpp"
#include "problem.hpp"
#include "time_scale.hpp"

namespace rcubic::detail {

inline void validate_options(const char* who, const SplineOptions& o) {
  require_positive(who, "SplineOptions::residual_tolerance (must be finite and > 0)",
                   o.residual_tolerance);
  require_positive_count(who, "SplineOptions::max_iterations (must be >= 1)", o.max_iterations);
  require_positive_count(who, "SplineOptions::threads (must be >= 1)", o.threads);
}

/// J and the knot data must be representable in physical units: J is summed from step
/// polynomials in powers of the step length and mapped back by 1/T^3, V'' by 1/T^3 too; for
/// intervals so long or so short that these overflow (fuzz finding: keys at t = 5 and
/// t = 1e19) the solve is rejected rather than returning J = NaN or infinite rates.
template <class S>
void require_representable(const char* who, S J, const TimeScale<S>& scale,
                           std::span<const KnotData<S>> knots) {
  bool finite = std::isfinite(J);
  for (const KnotData<S>& d : knots) {
    finite = finite && isfinite(scale.to_physical(d.V, 1)) &&
             isfinite(scale.to_physical(d.dV, 2)) && isfinite(scale.to_physical(d.ddV, 3));
  }
  if (!finite) {
    throw invalid_argument(
        std::string(who) +
        ": the energy J or the angular rates are not representable in the scalar type for "
        "these keyframe times (an interval is too long or too short)");
  }
}

}  // namespace rcubic::detail
