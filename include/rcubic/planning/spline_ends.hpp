#pragma once
/// @file planning/spline_ends.hpp
/// The end conditions a planning function rebuilds an attitude spline with
/// (planning/detail/rebuild.hpp): `BasicSplineEnds<S>`, `SplineEnds` (double) and
/// `SplineEndsOf<Spline>` (the spline type's scalar).

#include "../spline.hpp"

namespace rcubic {

/// End conditions for a rebuild. The spline reports its own (`start_condition()`,
/// `end_condition()`), which planning uses by default; planning functions still accept them
/// explicitly (an optional argument, for callers written before splines remembered them),
/// and check what they are given against the spline (detail::check_ends).
/// `SplineEnds` is the double one.
template <class S>
struct BasicSplineEnds {
  BasicEndCondition<S> start = BasicEndCondition<S>::natural();
  BasicEndCondition<S> end = BasicEndCondition<S>::natural();
};
using SplineEnds = BasicSplineEnds<double>;

/// The end conditions of an attitude spline type's scalar.
template <AttitudeSpline Spline>
using SplineEndsOf = BasicSplineEnds<spline_scalar_t<Spline>>;

}  // namespace rcubic
