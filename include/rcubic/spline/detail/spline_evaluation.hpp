#pragma once
/// @file spline/detail/spline_evaluation.hpp
/// What a spline's dense output gets before it is evaluated: each segment's knot correction
/// folded into its step polynomials (spline/detail/knot_correction.hpp), and the states at t_0
/// and t_n that the ends are continued from (spline/detail/end_extrapolation.hpp). Folding the
/// correction into the polynomials keeps evaluation as it is: the corrected curve is again a
/// piecewise polynomial, and V', V'' are the derivatives of its V.

#include <algorithm>
#include <cstddef>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "../../parallel/detail/segment_ranges.hpp"
#include "../../so3.hpp"
#include "../../vec3.hpp"
#include "end_extrapolation.hpp"
#include "knot_correction.hpp"
#include "segment_flow.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// The states the two ends of a spline are continued from. Immutable; safe to share.
template <class S>
struct ContinuedEnds {
  CubicEnd<S> first, last;

  /// The curve at t outside [first.t, last.t]: the end cubic continued.
  [[nodiscard]] FlowPoint<S> continued(S t, const char* who) const {
    return continue_cubic(t < first.t ? first : last, t, who);
  }
};

/// Every step raised to at least kKnotCorrectionOrder (zero coefficients appended), so that
/// the correction's polynomial fits; a copy only if a step is below it.
template <class S>
void raise_orders(StepStore<S>& store) {
  bool low = false;
  for (const StepRecord<S>& r : store.steps)
    low = low || r.order < kKnotCorrectionOrder;
  if (!low) return;
  StepStore<S> raised;
  raised.reserve(store.steps.size(),
                 store.coefs.size() + kKnotCorrectionOrder * store.steps.size());
  for (const StepRecord<S>& r : store.steps) {
    const auto order = std::max(r.order, kKnotCorrectionOrder);
    raised.steps.push_back(
        StepRecord<S>{r.t0, r.length, static_cast<std::uint32_t>(raised.coefs.size()), order});
    for (std::uint32_t k = 0; k <= order; ++k) {
      raised.coefs.push_back(k <= r.order ? store.coefs[r.offset + k]
                                          : Coef<S>{Vec3<S>{}, Quat<S>{0, 0, 0, 0}});
    }
  }
  store = std::move(raised);
}

/// Folds the knot corrections into `store`, the dense output of segments [t_i, t_{i+1}]
/// (t_0..t_n, steps in order) through the keyframes R with start data (V, V', V'') z[i]:
/// segment i's end goes to R_{i+1} and z[i+1]'s V, V' (i < n - 1), the last segment's to R_n
/// and the rates `end_V`, `end_dV` where they are given (the end condition; nullptr: free).
/// A segment's correction reads and writes only its own steps, so `threads` > 1 runs ranges of
/// segments on threads of their own (as a shooting pass, parallel/detail/segment_ranges.hpp)
/// with the same bits.
/// @return the states at t_0 (the knot data) and t_n (the corrected curve's).
template <class S, class Knot>
ContinuedEnds<S> correct_knots(StepStore<S>& store, std::span<const S> t, std::span<const SO3<S>> R,
                               std::span<const Knot> z, const Vec3<std::type_identity_t<S>>* end_V,
                               const Vec3<std::type_identity_t<S>>* end_dV, int threads = 1) {
  raise_orders(store);
  const std::size_t n = z.size();
  ContinuedEnds<S> ends;
  ends.first = CubicEnd<S>{t[0], quat_of(R[0]), z[0].V, z[0].dV, z[0].ddV, t[1] - t[0]};
  const std::size_t ranges = segment_range_count(n, threads, kMinSegmentsPerRange);
  for_each_segment_range(n, ranges, [&](std::size_t, std::size_t begin, std::size_t end) {
    // The range's first step: the first to start at t_begin or later (the steps are in order).
    std::size_t step =
        begin == 0
            ? 0
            : static_cast<std::size_t>(
                  std::partition_point(store.steps.begin(), store.steps.end(),
                                       [&](const StepRecord<S>& r) { return r.t0 < t[begin]; }) -
                  store.steps.begin());
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t first = step;
      while (step < store.steps.size() && (i + 1 == n || store.steps[step].t0 < t[i + 1]))
        ++step;
      if (step == first) continue;
      const StepRecord<S>& last = store.steps[step - 1];
      Coef<S>* c = &store.coefs[last.offset];
      const S b = t[i + 1];
      const FlowPoint<S> e = evaluate_step(c, last.order, b - last.t0);
      const Vec3<S>& V = i + 1 < n ? z[i + 1].V : end_V != nullptr ? *end_V : e.V;
      const Vec3<S>& dV = i + 1 < n ? z[i + 1].dV : end_dV != nullptr ? *end_dV : e.dV;
      const KnotCorrection<S> k = fit_knot_correction(t[i], b - t[i], e, quat_of(R[i + 1]), V, dV);
      for (std::size_t j = first; j < step; ++j)
        fold_knot_correction(k, store.steps[j], &store.coefs[store.steps[j].offset]);
      if (i + 1 == n) {
        const FlowPoint<S> f = evaluate_step(c, last.order, b - last.t0);
        ends.last = CubicEnd<S>{b, quat_of(R[n]), f.V, f.dV, f.ddV, b - t[i]};
      }
    }
  });
  return ends;
}

}  // namespace rcubic::detail
