#pragma once
/// @file spline/knot_data.hpp
/// A fitted spline's knot data as one value: what `CubicSpline::knot_data()` reads out and the
/// constructor `CubicSpline(const BasicSplineKnotData<S>&)` rebuilds a spline from without a
/// Newton solve (rcubic/spline.hpp). The cubic on [t_i, t_{i+1}] is the one with x(t_i) = R_i
/// and the initial data (V_i, V'_i, V''_i), so these numbers, the end conditions and the
/// options of the solve are the whole spline: the rebuild integrates every segment from them
/// with the solver's final (exact) pass, which reproduces the solve's dense output bit for bit,
/// and checks that they are a solution (spline/detail/knot_data_rebuild.hpp).
///
/// The value is plain data (vectors of numbers), for serialisation: Python's pickle of
/// `rcubic.RotationSpline` goes through it (docs/scaleout.md).

#include <vector>

#include "../so3.hpp"
#include "../vec3.hpp"
#include "options.hpp"

namespace rcubic {

/// The knot data of a spline of n segments. `SplineKnotData` is the double one.
template <class S>
struct BasicSplineKnotData {
  std::vector<S> times;           ///< t_0..t_n, strictly increasing
  std::vector<SO3<S>> rotations;  ///< the keyframes R_0..R_n (periodic ends: R_n is R_0)
  /// V, V', V'' of segment i at its start t_i, i = 0..n-1 (`CubicSpline::segment_data(i)`).
  std::vector<Vec3<S>> V, dV, ddV;
  /// The end conditions as the spline was built with them (a world-frame clamp stays one).
  BasicEndCondition<S> start, end;
  /// The options of the solve: `residual_tolerance` is what the rebuild checks the data against,
  /// and `threads` splits the rebuild's integration as it split the solve's final pass (the dense
  /// output's rounding depends on it; SplineOptions::threads).
  SplineOptions options;
};
using SplineKnotData = BasicSplineKnotData<double>;

}  // namespace rcubic
