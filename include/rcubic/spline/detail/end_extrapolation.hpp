#pragma once
/// @file spline/detail/end_extrapolation.hpp
/// Evaluation beyond a spline's ends (Extrapolation::continue_cubic): the end segment's
/// Riemannian cubic continued past its end, eq. (3) and x' = x hat(V) integrated by the Taylor
/// flow (spline/detail/segment_flow.hpp) from the state at that end to t.
///
/// Backward from t_0 the cubic is integrated forward in reversed time: y(s) = x(t_0 - s) has
/// the body velocity W(s) = -V(t_0 - s), and W' = V', W'' = -V'' (at t_0 - s) satisfy eq. (3)
/// again (W''' = V''' = V'' x V = W'' x W), so the state (x, -V, V', -V'') at t_0 is integrated
/// over s = t_0 - t and mapped back. Each evaluation integrates from the end afresh, so it
/// depends on t alone (a batch is bitwise the single evaluation) and costs steps in proportion
/// to the distance from the end.

#include <string>

#include "../../error.hpp"
#include "../../vec3.hpp"
#include "segment_flow.hpp"

namespace rcubic::detail {

/// The state a spline is continued from at one of its ends.
template <class S>
struct CubicEnd {
  S t = 0;
  Quat<S> q;           ///< attitude, unit
  Vec3<S> V, dV, ddV;  ///< the end segment's body rates at t
  /// The time scale of the truncation measure (the end segment's length): the flow keeps its
  /// error below kTaylorTolerance in the units of that segment's residual.
  S scale = 1;
};

/// The cubic continued from `e` to t (either side of e.t).
/// @throws rcubic::invalid_argument if the flow cannot reach t (farther than
///         kMaxStepsPerSegment Taylor steps, or a rate that overflows on the way).
template <class S>
FlowPoint<S> continue_cubic(const CubicEnd<S>& e, S t, const char* who) {
  const bool backward = t < e.t;
  const S sign = backward ? S(-1) : S(1);
  const S distance = backward ? e.t - t : t - e.t;
  FlowPoint<S> p{e.V, e.dV, e.ddV, e.q};
  if (distance > 0) {
    SegmentEnd<S> out;
    if (!integrate_segment<S>(S(0), distance, sign * e.V, e.dV, sign * e.ddV, e.q, out, nullptr,
                              nullptr, FlowAccuracy<S>{}, nullptr, e.scale)) {
      // In the end segment's lengths: e's times may be the solver's, not the caller's.
      throw invalid_argument(
          std::string(who) + ": a time " + describe(distance / e.scale) + " end-segment lengths " +
          (backward ? "before the first keyframe" : "after the last keyframe") +
          " is too far to continue the end cubic there (more than " +
          describe(kMaxStepsPerSegment) + " Taylor steps, or the rates overflow)");
    }
    p = FlowPoint<S>{sign * out.V, out.dV, sign * out.ddV, out.q};
  }
  return p;
}

}  // namespace rcubic::detail
