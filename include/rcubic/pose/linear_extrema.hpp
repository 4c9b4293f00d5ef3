#pragma once
/// @file pose/linear_extrema.hpp
/// Exact maxima of a pose spline's speed |p'| and linear acceleration |p''|, per segment and
/// overall, with where they occur (the attitude's |V| and |V'| are planning/extrema.hpp's,
/// which take a pose spline as they take a CubicSpline).
///
/// On a segment p is a cubic, so p''' is constant and p'''' = 0.
///  - |p'|^2: the certified root search of planning/detail/critical_points.hpp on
///    (V, V', V'') = (p', p'', p'''). Its rate scheme needs |V''| constant on the segment and
///    |phi''| = |3 V'.V'' + V.V'''| <= 3 |V'| |V''|, with V''' = V'' x V for a Riemannian
///    cubic; here V''' = p'''' = 0, so both hold, and phi' = |p''|^2 + p'.p''' is exact. The
///    maximum is at a root of the cubic phi = p'.p'' or at an end, found to the same relative
///    accuracy (kFlat).
///  - |p''|^2 = |M_i + (t - t_i) p'''|^2 is a convex quadratic in t, so its maximum on the
///    segment is at an end: max(|M_i|, |M_{i+1}|), exactly.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../planning/detail/critical_points.hpp"
#include "../planning/extrema.hpp"
#include "pose_spline.hpp"

namespace rcubic {

namespace detail {

template <class S>
void require_segment(const PoseSpline<S>& s, std::size_t i) {
  if (i >= s.segments()) {
    throw invalid_argument("segment index " + std::to_string(i) + " out of range (" +
                           std::to_string(s.segments()) + " segments)");
  }
}

template <class S>
SegmentPoint<S> linear_point(const PoseSpline<S>& s, std::size_t i, S t) {
  const LinearState<S> l = s.position().evaluate_in(i, t);
  return SegmentPoint<S>{t, l.dp, l.ddp, l.dddp};
}

}  // namespace detail

/// max |p'| on segment i, [t_i, t_{i+1}]. @throws rcubic::invalid_argument if i >= segments().
template <class S>
BasicExtremum<S> max_speed(const PoseSpline<S>& spline, std::size_t i) {
  detail::require_segment(spline, i);
  const auto t = spline.times();
  auto at = [&](S u) { return detail::linear_point(spline, i, u); };
  const auto [f, where] = detail::segment_peak<detail::Peak::rate>(
      detail::linear_point(spline, i, t[i]), detail::linear_point(spline, i, t[i + 1]), at);
  return BasicExtremum<S>{std::sqrt(f), where, i};
}

/// max |p''| on segment i (at one of its ends). @throws rcubic::invalid_argument if
/// i >= segments().
template <class S>
BasicExtremum<S> max_linear_acceleration(const PoseSpline<S>& spline, std::size_t i) {
  detail::require_segment(spline, i);
  const auto t = spline.times();
  const S a = norm(spline.position().moment(i));
  const S b = norm(spline.position().moment(i + 1));
  return b > a ? BasicExtremum<S>{b, t[i + 1], i} : BasicExtremum<S>{a, t[i], i};
}

/// max |p'| on every segment, in order.
template <class S>
std::vector<BasicExtremum<S>> segment_max_speeds(const PoseSpline<S>& spline) {
  std::vector<BasicExtremum<S>> r;
  r.reserve(spline.segments());
  for (std::size_t i = 0; i < spline.segments(); ++i)
    r.push_back(max_speed(spline, i));
  return r;
}

/// max |p''| on every segment, in order.
template <class S>
std::vector<BasicExtremum<S>> segment_max_linear_accelerations(const PoseSpline<S>& spline) {
  std::vector<BasicExtremum<S>> r;
  r.reserve(spline.segments());
  for (std::size_t i = 0; i < spline.segments(); ++i)
    r.push_back(max_linear_acceleration(spline, i));
  return r;
}

/// max |p'| over [t_0, t_n].
template <class S>
BasicExtremum<S> max_speed(const PoseSpline<S>& spline) {
  return detail::largest(segment_max_speeds(spline));
}

/// max |p''| over [t_0, t_n].
template <class S>
BasicExtremum<S> max_linear_acceleration(const PoseSpline<S>& spline) {
  return detail::largest(segment_max_linear_accelerations(spline));
}

}  // namespace rcubic
