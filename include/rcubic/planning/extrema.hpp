#pragma once
/// @file extrema.hpp
/// Exact extrema of a spline's angular rate |V| and angular acceleration |V'|, over the whole
/// spline and per segment, with where they occur: by a certified root search on
/// d/dt |V|^2 = 2 V.V' (resp. d/dt |V'|^2 = 2 V'.V''), not by sampling
/// (planning/detail/critical_points.hpp explains the scheme and why it cannot miss a peak).
///
/// Takes any AttitudeSpline (rcubic/spline.hpp: rcubic::CubicSpline<S>, rcubic::PoseSpline<S>),
/// and computes in its scalar type S.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "../vec3.hpp"
#include "detail/critical_points.hpp"

namespace rcubic {

/// A maximum: its value and where it occurs. `Extremum` is the double one.
template <class S>
struct BasicExtremum {
  S value = 0;              ///< max |V| (rad per time unit) or max |V'| (rad per unit^2)
  S t = 0;                  ///< where it occurs (the first time found if it is attained twice)
  std::size_t segment = 0;  ///< the segment [t_i, t_{i+1}] that t belongs to
};
using Extremum = BasicExtremum<double>;

/// The extremum type of a spline type's scalar.
template <AttitudeSpline Spline>
using ExtremumOf = BasicExtremum<spline_scalar_t<Spline>>;

namespace detail {

template <Peak kind, class Spline>
ExtremumOf<Spline> segment_extremum(const Spline& spline, std::size_t i) {
  using S = spline_scalar_t<Spline>;
  if (i >= spline.segments()) {
    throw invalid_argument("segment index " + std::to_string(i) + " out of range (" +
                           std::to_string(spline.segments()) + " segments)");
  }
  const auto data = spline.segment_data(i);
  const Vec3<S> C = data.C();
  const auto times = spline.times();
  const S a = times[i], b = times[i + 1];
  auto at = [&](S t) {
    const auto s = spline.evaluate(t);
    return SegmentPoint<S>{t, s.V, s.dV, cross(s.dV, s.V) + C};
  };
  const auto [f, t] =
      segment_peak<kind>(SegmentPoint<S>{a, data.V0(), data.dV0(), data.ddV0()}, at(b), at);
  return ExtremumOf<Spline>{std::sqrt(f), t, i};
}

template <Peak kind, class Spline>
std::vector<ExtremumOf<Spline>> segment_extrema(const Spline& spline) {
  std::vector<ExtremumOf<Spline>> r;
  r.reserve(spline.segments());
  for (std::size_t i = 0; i < spline.segments(); ++i)
    r.push_back(segment_extremum<kind>(spline, i));
  return r;
}

template <class S>
BasicExtremum<S> largest(const std::vector<BasicExtremum<S>>& e) {
  BasicExtremum<S> best = e.front();
  for (const auto& x : e) {
    if (x.value > best.value) best = x;
  }
  return best;
}

}  // namespace detail

/// max |V| on segment i, [t_i, t_{i+1}]. @throws rcubic::invalid_argument if i >= segments().
template <AttitudeSpline Spline>
ExtremumOf<Spline> max_rate(const Spline& spline, std::size_t i) {
  return detail::segment_extremum<detail::Peak::rate>(spline, i);
}
/// max |V'| on segment i. @throws rcubic::invalid_argument if i >= segments().
template <AttitudeSpline Spline>
ExtremumOf<Spline> max_acceleration(const Spline& spline, std::size_t i) {
  return detail::segment_extremum<detail::Peak::acceleration>(spline, i);
}
/// max |V| on every segment, in order.
template <AttitudeSpline Spline>
std::vector<ExtremumOf<Spline>> segment_max_rates(const Spline& spline) {
  return detail::segment_extrema<detail::Peak::rate>(spline);
}
/// max |V'| on every segment, in order.
template <AttitudeSpline Spline>
std::vector<ExtremumOf<Spline>> segment_max_accelerations(const Spline& spline) {
  return detail::segment_extrema<detail::Peak::acceleration>(spline);
}
/// max |V| over [t_0, t_n].
template <AttitudeSpline Spline>
ExtremumOf<Spline> max_rate(const Spline& spline) {
  return detail::largest(segment_max_rates(spline));
}
/// max |V'| over [t_0, t_n].
template <AttitudeSpline Spline>
ExtremumOf<Spline> max_acceleration(const Spline& spline) {
  return detail::largest(segment_max_accelerations(spline));
}

}  // namespace rcubic
