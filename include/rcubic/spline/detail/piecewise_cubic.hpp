#pragma once
/// @file spline/detail/piecewise_cubic.hpp
/// Evaluation of a converged spline or Hermite segment from the Taylor steps of its last
/// integration (spline/detail/segment_flow.hpp): the polynomials the integrator used are the dense
/// output, so evaluation is as accurate as the integration and costs one binary search over
/// the step start times and two Horner sums (V with V', V''; the quaternion), one
/// normalisation and the quaternion-to-matrix map. A batch of sorted times walks the steps
/// from the previous time's instead of searching (O(1) a point).
///
/// End clamping. A time t with |t - t_begin| <= slack or |t - t_end| <= slack just outside
/// [t_begin, t_end] is evaluated at that end, where slack = 4 epsilon max(|t_begin|, |t_end|)
/// (4 to 8 ulps of the larger end: the rounding of computed times such as t_0 + k dt or
/// t_0 + (t_n - t_0) k / m). The difference t_begin - t is exact there (Sterbenz), so the
/// rule is decided exactly. Farther out, evaluation throws: there is no extrapolation.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../../error.hpp"
#include "segment_flow.hpp"

namespace rcubic::detail {

/// J = int |V'|^2 dt over the steps of `store`, summed exactly over their polynomials.
template <class S>
S stored_energy(const StepStore<S>& store) noexcept {
  S energy = 0;
  for (const StepRecord<S>& s : store.steps)
    energy += step_energy(&store.coefs[s.offset], s.order, s.length);
  return energy;
}

/// Immutable after construction; safe to share read-only between threads.
template <class S>
class PiecewiseCubic {
 public:
  PiecewiseCubic() = default;

  /// `store` holds steps that cover [t_begin, t_end] in order, each starting where the
  /// previous one ends; the object takes it over. The steps may be in a time of their own
  /// (the spline solver's tau, spline/detail/time_scale.hpp): then t_begin and t_end are the
  /// physical ends, which checked_time and the end slack use, while step_at, evaluate_in and
  /// energy() are in the steps' time.
  PiecewiseCubic(StepStore<S>&& store, S t_begin, S t_end)
      : store_(std::move(store)),
        t_begin_(t_begin),
        t_end_(t_end),
        slack_(4 * std::numeric_limits<S>::epsilon() *
               std::max(std::abs(t_begin), std::abs(t_end))) {
    // The store was reserved with a little headroom; copying it to drop that is not worth it,
    // but its untouched pages go back (the last huge page would stay resident whole).
    release_unused_capacity(store_.coefs);
    starts_.reserve(store_.steps.size());
    for (const StepRecord<S>& s : store_.steps)
      starts_.push_back(s.t0);
    energy_ = stored_energy(store_);
  }

  [[nodiscard]] S t_begin() const noexcept { return t_begin_; }
  [[nodiscard]] S t_end() const noexcept { return t_end_; }
  [[nodiscard]] std::size_t steps() const noexcept { return store_.steps.size(); }
  /// J = int |V'|^2 dt over [t_begin, t_end], summed exactly over the step polynomials.
  [[nodiscard]] S energy() const noexcept { return energy_; }

  /// How far outside [t_begin, t_end] a time is still clamped to the end (file comment).
  [[nodiscard]] S end_slack() const noexcept { return slack_; }

  /// t, or the end it is within end_slack() of (file comment).
  /// @throws rcubic::invalid_argument if t is not finite or farther outside [t_begin, t_end].
  [[nodiscard]] S checked_time(S t, const char* who) const {
    if (t >= t_begin_ && t <= t_end_) return t;
    if (t < t_begin_ && t_begin_ - t <= slack_) return t_begin_;
    if (t > t_end_ && t - t_end_ <= slack_) return t_end_;
    throw_outside(t, who);
  }

  /// The step that contains t in [t_begin, t_end]: the last one starting at or before t, so
  /// at a knot the segment that starts there (V'' may jump there; x, V, V' are continuous),
  /// and at t_end the last step. Binary search.
  [[nodiscard]] std::size_t step_at(S t) const noexcept {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
    return it == starts_.begin() ? 0 : static_cast<std::size_t>(it - starts_.begin()) - 1;
  }

  /// step_at(t), found by walking forward from step `from` (the previous time's step) when t
  /// is at most a few steps ahead, so that sorted times cost O(1) each; a time behind `from`
  /// or farther ahead is searched for. Always the same step as step_at(t).
  [[nodiscard]] std::size_t step_at(S t, std::size_t from) const noexcept {
    constexpr std::size_t kWalk = 8;
    if (from >= starts_.size() || t < starts_[from]) return step_at(t);
    for (std::size_t k = 0; k < kWalk; ++k, ++from) {
      if (from + 1 == starts_.size() || t < starts_[from + 1]) return from;
    }
    const auto it =
        std::upper_bound(starts_.begin() + static_cast<std::ptrdiff_t>(from), starts_.end(), t);
    return static_cast<std::size_t>(it - starts_.begin()) - 1;
  }

  /// The solution at t, in step i (i = step_at(t); t in [t_begin, t_end]).
  [[nodiscard]] FlowPoint<S> evaluate_in(std::size_t i, S t) const noexcept {
    const StepRecord<S>& h = store_.steps[i];
    return evaluate_step(&store_.coefs[h.offset], h.order, t - h.t0);
  }

 private:
  // Reached only without extrapolation, or for a time that is not finite (which no
  // extrapolation takes): the message says which.
  [[noreturn]] void throw_outside(S t, const char* who) const {
    if (!std::isfinite(t)) {
      throw invalid_argument(std::string(who) + ": " + describe("t", t) + " is not a finite time");
    }
    throw invalid_argument(std::string(who) + ": " + describe("t", t) + " is outside [" +
                           describe(t_begin_) + ", " + describe(t_end_) + "] (no extrapolation)");
  }

  StepStore<S> store_;
  std::vector<S> starts_;
  S t_begin_ = 0, t_end_ = 0, slack_ = 0, energy_ = 0;
};

}  // namespace rcubic::detail
