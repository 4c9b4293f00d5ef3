#pragma once
/// @file pose/euclidean_spline.hpp
/// The Euclidean cubic spline in R^3: the C^2 curve p(t) through points (t_i, p_i), i = 0..n,
/// cubic on every interval, critical for J = int |p''|^2 dt (each coordinate is the classical
/// interpolating cubic spline). The position part of a pose spline (pose/pose_spline.hpp).
///
/// Moments. With M_i = p''(t_i), h_i = t_{i+1} - t_i and d_i = (p_{i+1} - p_i) / h_i, the
/// cubic on [t_i, t_{i+1}] is, with u = t - t_i,
///   p(t) = p_i + (d_i - h_i (2 M_i + M_{i+1}) / 6) u + M_i u^2 / 2 + (M_{i+1} - M_i) u^3 / (6
///   h_i),
/// which interpolates and has p'' continuous; p' is continuous at the interior knots iff
///   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}),  i = 1..n-1.
/// End conditions close the system: natural M = 0 there (p'' = 0, the criticality condition of
/// a free end); clamped p'(t_0) = v_0: 2 h_0 M_0 + h_0 M_1 = 6 (d_0 - v_0), and
/// p'(t_n) = v_n: h_{n-1} M_{n-1} + 2 h_{n-1} M_n = 6 (v_n - d_{n-1}); periodic (p_n = p_0):
/// M_n = M_0 and the continuity row at knot 0 wraps round (cyclic). Every system is strictly
/// diagonally dominant (pose/detail/tridiagonal.hpp solves them, O(n)).
///
/// J = sum_i h_i (|M_i|^2 + M_i.M_{i+1} + |M_{i+1}|^2) / 3 (p'' is linear on each interval).
/// Immutable after construction; safe to share read-only between threads.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../validate.hpp"
#include "../vec3.hpp"
#include "detail/tridiagonal.hpp"

namespace rcubic {

/// What the position part does at one end. `LinearEndCondition` is the double one.
template <class S>
struct BasicLinearEndCondition {
  enum class Kind { natural, clamped, periodic };
  Kind kind = Kind::natural;
  /// The given velocity p' (world frame, length per time unit) for `clamped`.
  Vec3<S> v{};

  /// p'' = 0 there.
  static BasicLinearEndCondition natural() noexcept { return BasicLinearEndCondition{}; }
  /// p' = `velocity` there (world frame).
  static BasicLinearEndCondition clamped(const Vec3<S>& velocity) noexcept {
    return BasicLinearEndCondition{Kind::clamped, velocity};
  }
  /// A closed curve: both ends periodic, p_n = p_0, and p', p'' continuous across the wrap.
  static BasicLinearEndCondition periodic() noexcept {
    return BasicLinearEndCondition{Kind::periodic, {}};
  }
  [[nodiscard]] bool is_clamped() const noexcept { return kind == Kind::clamped; }
  [[nodiscard]] bool is_periodic() const noexcept { return kind == Kind::periodic; }
  /// "natural", "clamped" or "periodic" (for messages).
  [[nodiscard]] const char* name() const noexcept {
    return kind == Kind::clamped ? "clamped" : kind == Kind::periodic ? "periodic" : "natural";
  }
};
using LinearEndCondition = BasicLinearEndCondition<double>;

/// p and its first three derivatives at one time (p''' jumps at knots).
template <class S>
struct LinearState {
  Vec3<S> p, dp, ddp, dddp;
};

namespace detail {

/// Periodic ends: p_n within 1e-12 of p_0 relative to the largest |p_i - p_0| (exactly p_0 if
/// all points coincide). @throws rcubic::invalid_argument naming the gap otherwise.
template <class S>
void require_same_ends(const char* who, std::span<const Vec3<S>> points) {
  S extent = 0;
  for (const auto& p : points)
    extent = std::max(extent, norm(p - points.front()));
  const S gap = norm(points.back() - points.front());
  if (!(gap <= S(1e-12) * extent)) {
    std::ostringstream os;
    os.precision(17);
    os << who << ": periodic ends need the first and last positions to be the same, but they "
       << "differ by " << static_cast<long double>(gap) << " (the largest distance from the "
       << "first is " << static_cast<long double>(extent) << ")";
    throw invalid_argument(os.str());
  }
}

}  // namespace detail

/// The Euclidean cubic spline through (t_i, p_i) with the given end conditions (file comment).
template <class S = double>
class EuclideanCubicSpline {
 public:
  /// Periodic ends: both, and p_n within 1e-12 of p_0 relative to the largest |p_i - p_0| (an
  /// exact match if all points coincide); p_n is then taken to be exactly p_0.
  /// @throws rcubic::invalid_argument for fewer than 2 points, sizes that differ, non-finite or
  ///         not strictly increasing times, a non-finite point or clamped velocity, one end
  ///         periodic and the other not, or periodic ends whose first and last points differ.
  EuclideanCubicSpline(std::span<const S> times, std::span<const Vec3<S>> points,
                       const BasicLinearEndCondition<S>& start,
                       const BasicLinearEndCondition<S>& end)
      : times_(times.begin(), times.end()), points_(points.begin(), points.end()) {
    constexpr const char* who = "EuclideanCubicSpline";
    validate(who, start, end);
    const std::size_t n = times_.size() - 1;
    std::vector<S> h(n);
    std::vector<Vec3<S>> d(n);
    for (std::size_t i = 0; i < n; ++i) {
      h[i] = times_[i + 1] - times_[i];
      d[i] = (points_[i + 1] - points_[i]) / h[i];
    }
    moments_.assign(n + 1, Vec3<S>{});
    if (start.is_periodic()) {
      std::vector<S> lo(n), di(n), up(n);
      std::vector<Vec3<S>> x(n);
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t prev = (i + n - 1) % n;
        lo[i] = h[prev];
        di[i] = 2 * (h[prev] + h[i]);
        up[i] = h[i];
        x[i] = S(6) * (d[i] - d[prev]);
      }
      detail::solve_cyclic_tridiagonal(std::span<const S>(lo), std::span<const S>(di),
                                       std::span<const S>(up), std::span<Vec3<S>>(x));
      std::copy(x.begin(), x.end(), moments_.begin());
      moments_[n] = moments_[0];
    } else {
      std::vector<S> lo(n + 1, S(0)), di(n + 1), up(n + 1, S(0));
      for (std::size_t i = 1; i < n; ++i) {
        lo[i] = h[i - 1];
        di[i] = 2 * (h[i - 1] + h[i]);
        up[i] = h[i];
        moments_[i] = S(6) * (d[i] - d[i - 1]);
      }
      if (start.is_clamped()) {
        di[0] = 2 * h[0];
        up[0] = h[0];
        moments_[0] = S(6) * (d[0] - start.v);
      } else {
        di[0] = 1;
      }
      if (end.is_clamped()) {
        lo[n] = h[n - 1];
        di[n] = 2 * h[n - 1];
        moments_[n] = S(6) * (end.v - d[n - 1]);
      } else {
        di[n] = 1;
      }
      detail::solve_tridiagonal(std::span<const S>(lo), std::span<const S>(di),
                                std::span<const S>(up), std::span<Vec3<S>>(moments_));
    }
    slopes_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      slopes_[i] = d[i] - h[i] * (S(2) * moments_[i] + moments_[i + 1]) / S(6);
    for (std::size_t i = 0; i < n; ++i) {
      energy_ += h[i] *
                 (squared_norm(moments_[i]) + dot(moments_[i], moments_[i + 1]) +
                  squared_norm(moments_[i + 1])) /
                 S(3);
    }
    if (!std::isfinite(energy_)) {
      throw invalid_argument(std::string(who) +
                             ": the energy is not representable in the scalar type (the points "
                             "or the times are too far apart)");
    }
  }

  /// Number of segments n.
  [[nodiscard]] std::size_t segments() const noexcept { return times_.size() - 1; }
  /// Knot times t_0..t_n.
  [[nodiscard]] std::span<const S> times() const noexcept { return times_; }
  /// p_i (with periodic ends p_n is p_0).
  [[nodiscard]] const Vec3<S>& point(std::size_t i) const { return points_.at(i); }
  /// M_i = p''(t_i).
  [[nodiscard]] const Vec3<S>& moment(std::size_t i) const { return moments_.at(i); }
  /// J = int_{t_0}^{t_n} |p''|^2 dt.
  [[nodiscard]] S energy() const noexcept { return energy_; }

  /// No segment hint: segment_at bisects.
  static constexpr std::size_t no_hint = std::numeric_limits<std::size_t>::max();

  /// The segment of t: the largest i < n with t_i <= t (0 for t < t_0), searched from `hint`
  /// forward when t is at or after t_hint (O(1) for non-decreasing times), else (and without a
  /// hint) by bisection, O(log n).
  [[nodiscard]] std::size_t segment_at(S t, std::size_t hint = no_hint) const noexcept {
    const std::size_t n = segments();
    if (hint >= n || t < times_[hint]) {
      const auto it = std::upper_bound(times_.begin() + 1, times_.end() - 1, t);
      return static_cast<std::size_t>(it - times_.begin()) - 1;
    }
    while (hint + 1 < n && times_[hint + 1] <= t)
      ++hint;
    return hint;
  }

  /// p, p', p'', p''' at t by segment i's cubic (any t: the cubic extended; the callers pass a
  /// t of that segment).
  [[nodiscard]] LinearState<S> evaluate_in(std::size_t i, S t) const noexcept {
    const S h = times_[i + 1] - times_[i];
    const S u = t - times_[i];
    const Vec3<S>& a = points_[i];
    const Vec3<S>& b = slopes_[i];
    const Vec3<S> c = moments_[i] / S(2);
    const Vec3<S> dd = (moments_[i + 1] - moments_[i]) / (S(6) * h);
    return LinearState<S>{a + u * (b + u * (c + u * dd)), b + u * (S(2) * c + S(3) * u * dd),
                          moments_[i] + S(6) * u * dd, S(6) * dd};
  }

  /// p and its derivatives at t in [t_0, t_n] (at a knot, p''' of the segment starting there;
  /// at t_n, of the last). @throws rcubic::invalid_argument for t not finite or outside.
  [[nodiscard]] LinearState<S> evaluate(S t) const {
    if (!(t >= times_.front() && t <= times_.back())) {
      throw invalid_argument("EuclideanCubicSpline::evaluate: " + detail::describe("t", t) +
                             " is not in [t_0, t_n]");
    }
    return evaluate_in(segment_at(t), t);
  }

 private:
  void validate(const char* who, const BasicLinearEndCondition<S>& start,
                const BasicLinearEndCondition<S>& end) {
    if (times_.size() < 2) {
      throw invalid_argument(std::string(who) + ": need at least 2 points, got " +
                             std::to_string(times_.size()) + " times");
    }
    if (points_.size() != times_.size()) {
      throw invalid_argument(std::string(who) + ": " + std::to_string(points_.size()) +
                             " positions for " + std::to_string(times_.size()) + " keyframes");
    }
    for (std::size_t i = 0; i < times_.size(); ++i) {
      const std::string key = "keyframe " + std::to_string(i);
      if (!std::isfinite(times_[i])) {
        throw invalid_argument(std::string(who) + ": " + key + ": " +
                               detail::describe("t", times_[i]) + " is not finite");
      }
      if (i > 0 && !(times_[i] > times_[i - 1])) {
        throw invalid_argument(
            std::string(who) + ": times must be strictly increasing: " +
            detail::describe(("t[" + std::to_string(i) + "]").c_str(), times_[i]) +
            " <= " + detail::describe(("t[" + std::to_string(i - 1) + "]").c_str(), times_[i - 1]));
      }
      detail::require_finite(who, (key + ": position").c_str(), points_[i]);
    }
    if (start.is_clamped()) detail::require_finite(who, "clamped start velocity", start.v);
    if (end.is_clamped()) detail::require_finite(who, "clamped end velocity", end.v);
    if (start.is_periodic() != end.is_periodic()) {
      throw invalid_argument(std::string(who) +
                             ": periodic ends must be periodic at both ends, got " + start.name() +
                             " at the start and " + end.name() + " at the end");
    }
    if (start.is_periodic()) {
      detail::require_same_ends(who, std::span<const Vec3<S>>(points_));
      points_.back() = points_.front();
    }
  }

  std::vector<S> times_;
  std::vector<Vec3<S>> points_;
  std::vector<Vec3<S>> moments_;  ///< M_i = p''(t_i)
  std::vector<Vec3<S>> slopes_;   ///< p'(t_i^+) of segment i
  S energy_ = 0;
};

}  // namespace rcubic
