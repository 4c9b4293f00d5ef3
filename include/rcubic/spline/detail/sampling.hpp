#pragma once
/// @file spline/detail/sampling.hpp
/// Evaluation of a solved spline or Hermite segment at physical times: the end-slack check in
/// physical time, the map to the solver's time, the dense output, and the rates mapped back.

#include <cstddef>
#include <span>
#include <string>

#include "../../cubic_state.hpp"
#include "../../error.hpp"
#include "piecewise_cubic.hpp"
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

/// The sample at t, or at the end t is within the end slack of (its t is then that end's;
/// spline/detail/piecewise_cubic.hpp states the rule, in physical time). `c`'s steps are in
/// the solver's time of `scale`.
/// @throws rcubic::invalid_argument for t not finite or farther outside.
template <class S>
CubicState<S> sample_at(const PiecewiseCubic<S>& c, const TimeScale<S>& scale, S t,
                        const char* who) {
  const S tc = c.checked_time(t, who);
  const S tau = scale.to_solver(tc);
  return make_sample(tc, c.evaluate_in(c.step_at(tau), tau), scale);
}

/// out[k] = sample_at(c, t[k], who) for every k, bitwise: the same step and the same
/// arithmetic. Every time is checked before anything is written (no partial result); the step
/// of each time is found by walking from the previous time's, so non-decreasing times cost
/// O(1) a point, and times in any other order a binary search each.
/// @throws rcubic::invalid_argument if the sizes differ or a time is rejected by sample_at.
template <class S>
void sample_all(const PiecewiseCubic<S>& c, const TimeScale<S>& scale, std::span<const S> t,
                std::span<CubicState<S>> out, const char* who) {
  if (t.size() != out.size()) {
    throw invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                           " times but room for " + std::to_string(out.size()) + " samples");
  }
  for (const S tk : t)
    (void)c.checked_time(tk, who);
  std::size_t step = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const S tk = c.checked_time(t[k], who);
    const S tau = scale.to_solver(tk);
    step = c.step_at(tau, step);
    out[k] = make_sample(tk, c.evaluate_in(step, tau), scale);
  }
}

}  // namespace rcubic::detail
