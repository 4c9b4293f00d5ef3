#pragma once
/// @file spline/extrapolation.hpp
/// What evaluation of a spline or Hermite segment does with a time outside [t_0, t_n]
/// (`CubicSpline::evaluate`, `HermiteSegment::evaluate`, `rcubic::sample`).

namespace rcubic {

enum class Extrapolation {
  /// The default: a time within 4 epsilon max(|t_0|, |t_n|) outside is evaluated at that end;
  /// farther outside, rcubic::invalid_argument.
  none,
  /// The end segment's Riemannian cubic continued past the end: eq. (3) and x' = x hat(V)
  /// integrated from the curve's state at t_0 (backward) or t_n (forward)
  /// (spline/detail/end_extrapolation.hpp). x, V, V' and V'' are continuous at the end. Far
  /// outside the data this is still that cubic (its rates keep growing along eq. 3), not a
  /// guess at what the keyframes would have gone on to do.
  continue_cubic,
};

}  // namespace rcubic
