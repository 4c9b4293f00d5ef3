#pragma once
/// @file spline/detail/sampling.hpp
/// Evaluation of a solved spline or Hermite segment at physical times: the end-slack check in
/// physical time, the map to the solver's time, the dense output (or, beyond the ends with
/// Extrapolation::continue_cubic, the end cubic continued), and the rates mapped back.

#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "../../cubic_state.hpp"
#include "../../error.hpp"
#include "../extrapolation.hpp"
#include "piecewise_cubic.hpp"
#include "spline_evaluation.hpp"
#include "step_store.hpp"
#include "taylor_series.hpp"
#include "time_scale.hpp"

namespace rcubic::detail {

/// The sample at physical time t from the solver's flow point p (in tau units).
template <class S>
CubicState<S> make_sample(S t, const FlowPoint<S>& p, const TimeScale<S>& scale) {
  return make_cubic_state(t, rotation_of(p.q), scale.to_physical(p.V, 1),
                          scale.to_physical(p.dV, 2), scale.to_physical(p.ddV, 3));
}

/// Whether t is evaluated by continuing an end cubic: outside [t_0, t_n] (physical) and
/// finite, with Extrapolation::continue_cubic.
template <class S>
bool continues(const PiecewiseCubic<S>& c, S t, Extrapolation extrapolation) noexcept {
  return extrapolation == Extrapolation::continue_cubic && std::isfinite(t) &&
         (t < c.t_begin() || t > c.t_end());
}

/// The sample at t: in [t_0, t_n] (or at the end t is within the end slack of: its t is then
/// that end's; spline/detail/piecewise_cubic.hpp states the rule, in physical time) the dense
/// output; outside, with Extrapolation::continue_cubic, the end cubic continued. `c`'s steps
/// and `ends` are in the solver's time of `scale`.
/// @throws rcubic::invalid_argument for t not finite, or farther outside without
///         continue_cubic (or too far for it: spline/detail/end_extrapolation.hpp).
template <class S>
CubicState<S> sample_at(const PiecewiseCubic<S>& c, const TimeScale<S>& scale,
                        const ContinuedEnds<S>& ends, S t, Extrapolation extrapolation,
                        const char* who) {
  if (continues(c, t, extrapolation))
    return make_sample(t, ends.continued(scale.to_solver(t), who), scale);
  const S tc = c.checked_time(t, who);
  const S tau = scale.to_solver(tc);
  return make_sample(tc, c.evaluate_in(c.step_at(tau), tau), scale);
}

/// out[k] = sample_at(c, scale, ends, t[k], extrapolation, who) for every k, bitwise: the same
/// step and the same arithmetic. Every time is checked before anything is written (no partial
/// result); the step of each time is found by walking from the previous time's, so
/// non-decreasing times cost O(1) a point, and times in any other order a binary search each.
/// @throws rcubic::invalid_argument if the sizes differ or a time is rejected by sample_at.
template <class S>
void sample_all(const PiecewiseCubic<S>& c, const TimeScale<S>& scale, const ContinuedEnds<S>& ends,
                std::span<const S> t, std::span<CubicState<S>> out, Extrapolation extrapolation,
                const char* who) {
  if (t.size() != out.size()) {
    throw invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                           " times but room for " + std::to_string(out.size()) + " samples");
  }
  for (const S tk : t) {
    if (!continues(c, tk, extrapolation)) (void)c.checked_time(tk, who);
  }
  std::size_t step = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (continues(c, t[k], extrapolation)) {
      out[k] = make_sample(t[k], ends.continued(scale.to_solver(t[k]), who), scale);
      continue;
    }
    const S tk = c.checked_time(t[k], who);
    const S tau = scale.to_solver(tk);
    step = c.step_at(tau, step);
    out[k] = make_sample(tk, c.evaluate_in(step, tau), scale);
  }
}

}  // namespace rcubic::detail
