#pragma once
/// @file spline/detail/piecewise_cubic.hpp
/// Evaluation of a converged spline or Hermite segment from the Taylor steps of its last
/// integration (spline/detail/segment_flow.hpp): the polynomials the integrator used are the dense
/// output, so evaluation is as accurate as the integration and costs one binary search over
/// the step start times and two Horner sums (V with V', V''; the quaternion), one
/// normalisation and the quaternion-to-matrix map.

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../../error.hpp"
#include "segment_flow.hpp"

namespace rcubic::detail {

/// Immutable after construction; safe to share read-only between threads.
template <class S>
class PiecewiseCubic {
 public:
  PiecewiseCubic() = default;

  /// `store` holds steps that cover [t_begin, t_end] in order, each starting where the
  /// previous one ends; the object takes it over.
  PiecewiseCubic(StepStore<S>&& store, S t_begin, S t_end)
      : store_(std::move(store)), t_begin_(t_begin), t_end_(t_end) {
    // The store was reserved with a little headroom; copying it to drop that is not worth it.
    starts_.reserve(store_.steps.size());
    for (const StepRecord<S>& s : store_.steps) {
      starts_.push_back(s.t0);
      energy_ += step_energy(&store_.coefs[s.offset], s.order, s.length);
    }
  }

  [[nodiscard]] S t_begin() const noexcept { return t_begin_; }
  [[nodiscard]] S t_end() const noexcept { return t_end_; }
  [[nodiscard]] std::size_t steps() const noexcept { return store_.steps.size(); }
  /// J = int |V'|^2 dt over [t_begin, t_end], summed exactly over the step polynomials.
  [[nodiscard]] S energy() const noexcept { return energy_; }

  /// The solution at t. At a knot the segment that starts there is used (V'' may jump there;
  /// x, V, V' are continuous); at t_end, the last segment.
  /// @throws rcubic::invalid_argument if t is not finite or outside [t_begin, t_end].
  [[nodiscard]] FlowPoint<S> evaluate(S t, const char* who) const {
    if (!(t >= t_begin_ && t <= t_end_)) throw_outside(t, who);
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
    const auto i = it == starts_.begin() ? 0 : static_cast<std::size_t>(it - starts_.begin()) - 1;
    const StepRecord<S>& h = store_.steps[i];
    return evaluate_step(&store_.coefs[h.offset], h.order, t - h.t0);
  }

 private:
  [[noreturn]] void throw_outside(S t, const char* who) const {
    std::ostringstream os;
    os.precision(17);
    os << who << ": t = " << t << " is outside [" << t_begin_ << ", " << t_end_
       << "] (no extrapolation)";
    throw invalid_argument(os.str());
  }

  StepStore<S> store_;
  std::vector<S> starts_;
  S t_begin_ = 0, t_end_ = 0, energy_ = 0;
};

}  // namespace rcubic::detail
