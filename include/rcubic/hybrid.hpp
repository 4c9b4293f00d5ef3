#pragma once
/// @file hybrid.hpp
/// "As cheap as possible at a stated accuracy": the closed forms of Theorems 3 and 4 where
/// their error indicator trusts them, the geometric integrator where not (issue 4).
///
/// The evaluator keeps an anchor: an accurate state (t_a, V, V', V'', x) of the cubic, first
/// the initial data. About it, a NearlyGeodesic (D = V(t_a)) is trusted on
/// [t_a, t_a + h_a], h_a = trusted_horizon(tolerance / 2) (both indicators below tolerance/2).
/// Output times inside that window are answered by V^2 and x^. The first output time t beyond it is
/// reached by the adaptive RKMK4 integrator restarted from the anchor (the last trusted state),
/// at rtol = tolerance / 100, and becomes the next anchor. So the integrator runs over the whole
/// span once, unbroken by output times inside windows; where the windows turn out shorter than the
/// gaps between outputs, closed forms are built ever more rarely (the run of outputs handed to
/// the integrator in one call doubles). Every answer is within tolerance of the cubic
/// as far as the indicators are right (the indicator is an estimate, not a bound: the tests
/// check the stated tolerance against CVODE on Example 9 and on delta ladders).

#include <algorithm>
#include <optional>
#include <span>
#include <vector>

#include "approx.hpp"
#include "cubic_state.hpp"
#include "geometric.hpp"
#include "validate.hpp"

namespace rcubic {

template <class S>
struct HybridOptions {
  /// Target accuracy of every answer: ||x - x_true||_F and |V - V_true|. Finite, > 0, and at
  /// least 1000 eps (the integrator runs at tolerance / 100).
  S tolerance = S(1e-6);
  /// Longest closed-form window, > 0: beyond about a radian of rotation the indicator's
  /// quadrature costs more than the integrator it would save.
  S max_window = S(10);
};

/// The former sample type of the hybrid evaluator; `closed_form` is now
/// `HybridSolution::closed_form[i]`.
template <class S>
using HybridSample [[deprecated("use rcubic::CubicState<S>")]] = CubicState<S>;

struct HybridStats {
  long closed_form_answers = 0;
  long integrator_answers = 0;
  long anchors = 0;           ///< closed forms built (one per anchor)
  long integrator_steps = 0;  ///< accepted RKMK4 steps
};

template <class S>
struct HybridSolution {
  /// One per output time. V''' is eq. (3) of the sample's V and V'' for both kinds of answer.
  std::vector<CubicState<S>> samples;
  std::vector<bool> closed_form;  ///< samples[i] answered by V^2 and x^ (else by the integrator)
  HybridStats stats;
};

/// Evaluates the cubic with initial data `lq` and x(t0) = x0 at the sorted `times` (finite,
/// >= t0, strictly increasing).
/// @throws rcubic::invalid_argument for bad times or options; rcubic::integration_error if the
///         integrator fails. Degenerate closed forms (beta = 0, undefined frames) are not
///         errors here: those windows are left to the integrator.
/// A pure function of its arguments (each call builds its own closed forms and integrator
/// state): any number of threads may call it at once.
template <class S>
HybridSolution<S> solve_hybrid(const LieQuadratic<S>& lq, const SO3<S>& x0,
                               std::type_identity_t<std::span<const S>> times,
                               const HybridOptions<std::type_identity_t<S>>& options = {}) {
  constexpr S eps = std::numeric_limits<S>::epsilon();
  const char* who = "solve_hybrid";
  detail::require_at_least(who, "HybridOptions::tolerance (must be finite and >= 1000 eps)",
                           options.tolerance, S(1000) * eps);
  detail::require_positive(who, "HybridOptions::max_window (must be finite and > 0)",
                           options.max_window);
  detail::validate_output_times(who, lq.t0(), times);
  const S tolerance = options.tolerance;
  GeometricAdaptiveOptions<S> integrator;
  integrator.rtol = tolerance / S(100);
  integrator.atol = tolerance / S(1e4);

  HybridSolution<S> out;
  out.samples.reserve(times.size());
  out.closed_form.reserve(times.size());
  LieQuadratic<S> anchor = lq;
  SO3<S> x_anchor = x0;
  std::optional<NearlyGeodesic<S>> closed;
  S window = S(0);
  const auto build = [&] {
    closed.reset();
    window = S(0);
    ++out.stats.anchors;
    if (!(squared_norm(anchor.V0()) > S(0))) return;  // no default D
    try {
      closed.emplace(anchor, x_anchor, anchor.V0());
      // The horizon is needed only up to the last output time: past it the scan is wasted.
      const S last = times.back() - anchor.t0();
      window = closed->trusted_horizon(tolerance / S(2),
                                       last < options.max_window ? last : options.max_window);
    } catch (const rcubic::error&) {  // degenerate here: the integrator takes this stretch
      closed.reset();
      window = S(0);
    }
  };
  build();
  // Runs of output times beyond the window go to the integrator in one call. When a fresh
  // closed form answers nothing (its window ends before the next output), building the next
  // one is postponed by doubling the run length: building costs ~20 x^ evaluations per radian.
  std::size_t run = 1;
  for (std::size_t i = 0; i < times.size();) {
    const S t = times[i];
    if (closed && t <= anchor.t0() + window) {
      const auto v = closed->V2_jet(t);
      out.samples.push_back(make_cubic_state(t, closed->x(t), v[0], v[1], v[2]));
      out.closed_form.push_back(true);
      ++out.stats.closed_form_answers;
      run = 1;
      ++i;
      continue;
    }
    const std::size_t n = std::min(run, times.size() - i);
    const auto sol = solve_geometric_adaptive(anchor, x_anchor, times.subspan(i, n), integrator);
    out.stats.integrator_steps += sol.stats.steps;
    out.samples.insert(out.samples.end(), sol.samples.begin(), sol.samples.end());
    out.closed_form.insert(out.closed_form.end(), n, false);
    out.stats.integrator_answers += static_cast<long>(n);
    const auto& last = sol.samples.back();
    anchor = LieQuadratic<S>(last.t, last.V, last.dV, last.ddV);
    x_anchor = last.x;
    i += n;
    if (i == times.size()) break;  // no output left for a closed form about the new anchor
    build();
    if (!(closed && times[i] <= anchor.t0() + window)) {
      run = std::min<std::size_t>(2 * run, 1u << 16);
    }
  }
  return out;
}

}  // namespace rcubic
