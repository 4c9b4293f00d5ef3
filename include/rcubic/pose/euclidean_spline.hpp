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
/// diagonally dominant (linalg/detail/tridiagonal.hpp solves them, O(n)).
///
/// J = sum_i h_i (|M_i|^2 + M_i.M_{i+1} + |M_{i+1}|^2) / 3 (p'' is linear on each interval).
///
/// The times, points, moments and end conditions are the whole spline: the constructor from
/// moments rebuilds it without a solve, bit for bit (Python's pickle of rcubic.PoseSpline),
/// after checking that the moments satisfy the system above (`moments_residual_bound`).
/// Immutable after construction; safe to share read-only between threads.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../linalg/detail/tridiagonal.hpp"
#include "../validate.hpp"
#include "../vec3.hpp"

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
    throw invalid_argument(std::string(who) +
                           ": periodic ends need the first and last positions to be the same, "
                           "but they differ by " +
                           describe(gap) + " (the largest distance from the first is " +
                           describe(extent) + ")");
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
      : times_(times.begin(), times.end()),
        points_(points.begin(), points.end()),
        start_(start),
        end_(end) {
    constexpr const char* who = "EuclideanCubicSpline";
    validate(who);
    const std::size_t n = times_.size() - 1;
    const Differences diff = differences();
    const std::vector<S>& h = diff.h;
    const std::vector<Vec3<S>>& d = diff.d;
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
    finish(who, diff);
  }

  /// The spline with these moments M_i = p''(t_i), i = 0..n, without a solve: the one the
  /// solving constructor gives for the same times, points and end conditions, bit for bit,
  /// when `moments` are its `moment(i)`. The moments are checked against the system of the
  /// file comment: every row's residual within `moments_residual_bound`, natural ends' M
  /// exactly 0, periodic ends' M_n exactly M_0.
  /// @throws rcubic::invalid_argument for what the solving constructor rejects, a number of
  ///         moments other than the number of points, a non-finite moment, or moments that
  ///         are not a solution (naming the row and its residual).
  EuclideanCubicSpline(std::span<const S> times, std::span<const Vec3<S>> points,
                       std::span<const Vec3<S>> moments, const BasicLinearEndCondition<S>& start,
                       const BasicLinearEndCondition<S>& end)
      : times_(times.begin(), times.end()),
        points_(points.begin(), points.end()),
        moments_(moments.begin(), moments.end()),
        start_(start),
        end_(end) {
    constexpr const char* who = "EuclideanCubicSpline (from moments)";
    validate(who);
    if (moments_.size() != points_.size()) {
      throw invalid_argument(std::string(who) + ": " + std::to_string(moments_.size()) +
                             " moments for " + std::to_string(points_.size()) + " points");
    }
    for (std::size_t i = 0; i < moments_.size(); ++i)
      detail::require_finite(who, ("moment " + std::to_string(i)).c_str(), moments_[i]);
    const Differences diff = differences();
    check_moments(who, diff);
    finish(who, diff);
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
  [[nodiscard]] const BasicLinearEndCondition<S>& start_condition() const noexcept {
    return start_;
  }
  [[nodiscard]] const BasicLinearEndCondition<S>& end_condition() const noexcept { return end_; }

  /// The bound on a row's residual |sum_j A_ij M_j - b_i| (per component) that moments from
  /// the solve meet: 64 eps (sum_j |A_ij| |M_j| + |b_i|). Elimination without pivoting of a
  /// diagonally dominant tridiagonal system is backward stable with |L| |U| <= 3 |A|, so the
  /// solution's residual is within about 4 eps |L| |U| |M| <= 12 eps |A| |M|; evaluating the
  /// residual adds up to 4 eps (|A| |M| + |b|) (three products summed and b subtracted), and the
  /// periodic system's Sherman–Morrison combination of two such solves at most doubles the
  /// first term. 64 covers the sum, 32 eps, with a factor 2 to spare; a moment off by more than
  /// that relative change is not the spline's.
  static constexpr S moments_residual_factor = S(64);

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
  /// h_i = t_{i+1} - t_i and d_i = (p_{i+1} - p_i) / h_i.
  struct Differences {
    std::vector<S> h;
    std::vector<Vec3<S>> d;
  };
  [[nodiscard]] Differences differences() const {
    const std::size_t n = times_.size() - 1;
    Differences r{std::vector<S>(n), std::vector<Vec3<S>>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      r.h[i] = times_[i + 1] - times_[i];
      r.d[i] = (points_[i + 1] - points_[i]) / r.h[i];
    }
    return r;
  }

  /// The slopes and the energy from the moments.
  void finish(const char* who, const Differences& diff) {
    const std::size_t n = times_.size() - 1;
    const std::vector<S>& h = diff.h;
    slopes_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      slopes_[i] = diff.d[i] - h[i] * (S(2) * moments_[i] + moments_[i + 1]) / S(6);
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

  /// Row `row` of the system: a M_{ia} + b M_{ib} + c M_{ic} = rhs, checked to
  /// moments_residual_factor eps (|a| |M_ia| + |b| |M_ib| + |c| |M_ic| + |rhs|) per component.
  void check_row(const char* who, const std::string& row, S a, std::size_t ia, S b, std::size_t ib,
                 S c, std::size_t ic, const Vec3<S>& rhs) const {
    const Vec3<S>& x = moments_[ia];
    const Vec3<S>& y = moments_[ib];
    const Vec3<S>& z = moments_[ic];
    for (int k = 0; k < 3; ++k) {
      const S residual = std::abs(a * x[k] + b * y[k] + c * z[k] - rhs[k]);
      const S scale =
          std::abs(a * x[k]) + std::abs(b * y[k]) + std::abs(c * z[k]) + std::abs(rhs[k]);
      if (!(residual <= moments_residual_factor * std::numeric_limits<S>::epsilon() * scale)) {
        throw invalid_argument(std::string(who) + ": the moments are not the spline's: " + row +
                               " misses by " + detail::describe("residual", residual) + " (" +
                               detail::describe("scale", scale) +
                               " times 64 epsilon allowed) in component " + std::to_string(k));
      }
    }
  }

  /// The moments against the system of the file comment, with the end rows of start_, end_.
  void check_moments(const char* who, const Differences& diff) const {
    const std::size_t n = times_.size() - 1;
    const std::vector<S>& h = diff.h;
    const std::vector<Vec3<S>>& d = diff.d;
    const auto row = [](std::size_t i) {
      return "the continuity row at knot " + std::to_string(i);
    };
    if (start_.is_periodic()) {
      if (!(moments_[n] == moments_[0])) {
        throw invalid_argument(std::string(who) + ": periodic ends need M_n = M_0, got " +
                               detail::describe("M_0", moments_[0]) + " and " +
                               detail::describe("M_n", moments_[n]));
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t prev = (i + n - 1) % n;
        check_row(who, row(i), h[prev], prev, 2 * (h[prev] + h[i]), i, h[i], i + 1,
                  S(6) * (d[i] - d[prev]));
      }
      return;
    }
    for (std::size_t i = 1; i < n; ++i)
      check_row(who, row(i), h[i - 1], i - 1, 2 * (h[i - 1] + h[i]), i, h[i], i + 1,
                S(6) * (d[i] - d[i - 1]));
    const auto natural_end = [&](const char* which, std::size_t i) {
      if (!(moments_[i] == Vec3<S>{})) {
        throw invalid_argument(std::string(who) + ": a natural " + which + " needs M = 0, got " +
                               detail::describe("M", moments_[i]));
      }
    };
    if (start_.is_clamped()) {
      check_row(who, "the clamped start row", 2 * h[0], 0, h[0], 1, S(0), 1,
                S(6) * (d[0] - start_.v));
    } else {
      natural_end("start", 0);
    }
    if (end_.is_clamped()) {
      check_row(who, "the clamped end row", h[n - 1], n - 1, 2 * h[n - 1], n, S(0), n,
                S(6) * (end_.v - d[n - 1]));
    } else {
      natural_end("end", n);
    }
  }

  void validate(const char* who) {
    const BasicLinearEndCondition<S>& start = start_;
    const BasicLinearEndCondition<S>& end = end_;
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
      detail::require_finite(who, (key + ": position").c_str(), points_[i]);
    }
    detail::require_strictly_increasing(who, "times", "t", std::span<const S>(times_));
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
  BasicLinearEndCondition<S> start_, end_;
  S energy_ = 0;
};

}  // namespace rcubic
