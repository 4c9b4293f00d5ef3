#pragma once
/// @file retiming.hpp
/// Retiming a spline to rate and acceleration limits, keeping t_0, the keyframe order and
/// the rotations.
///
/// Time scaling. If x(t) is a Riemannian cubic then so is y(t) = x(t_0 + (t - t_0)/k) for any
/// k > 0: its body velocity is V/k, V' becomes V'/k^2 and V'' becomes V''/k^3, and eq. (2)
/// V'' = V' x V + C holds with C/k^3. So stretching every interval by k maps the spline
/// through (t_i, R_i) to the spline through (t_0 + k (t_i - t_0), R_i), with natural ends
/// natural, periodic ends periodic and a clamped end velocity V (either frame) scaled to V/k; max
/// |V| scales by 1/k and max |V'| by 1/k^2. The smallest k meeting both limits is therefore exact:
///   k = max(max|V| / max_rate, sqrt(max|V'| / max_acceleration)),
/// and one limit is attained (to the rounding of the exact extrema, planning/extrema.hpp).
/// The new spline is solved from the scaled keyframes, warm-started from the original
/// rescaled (an exact start: no Newton step beyond the tolerance's); it equals the scaled
/// original to the solve's tolerance (tests/test_planning.cpp, "uniform retiming").

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "detail/rebuild.hpp"
#include "extrema.hpp"
#include "spline_ends.hpp"

namespace rcubic {

/// Actuator limits; any may be absent, not all. The linear ones need a spline with a position
/// part (rcubic::PoseSpline, rcubic/pose.hpp), whose p' and p'' scale under t -> k t as V and
/// V' do (p'/k, p''/k^2), so every formula below holds for them unchanged.
struct Limits {
  /// bound on |V| = |omega|, rad per time unit, > 0
  std::optional<double> max_rate = std::nullopt;
  /// bound on |V'| = |omega'|, rad per unit^2, > 0
  std::optional<double> max_acceleration = std::nullopt;
  /// bound on |p'|, length per time unit, > 0
  std::optional<double> max_speed = std::nullopt;
  /// bound on |p''|, length per unit^2, > 0
  std::optional<double> max_linear_acceleration = std::nullopt;
};

struct RetimeOptions {
  /// `retimed` has converged when no segment has more than this slack (relative) left to its
  /// limit: every segment's time-scale ratio r_i >= (1 - slack_tolerance) max_j r_j; in (0, 1).
  double slack_tolerance = 1e-4;
  /// Iterations (each a spline solve) allowed to `retimed`, >= 1: a guard against
  /// stagnation, above what the iteration needs (docs/benchmarks.md, "Knot times").
  int max_iterations = 500;
  /// Options of every spline solve.
  SplineOptions spline{};
};

/// The result of `retimed` and `retimed_uniform`, in the spline's scalar type S.
template <class Spline>
struct Retiming {
  using S = spline_scalar_t<Spline>;
  Spline spline;           ///< the retimed spline
  std::vector<S> factors;  ///< new interval / old interval, per interval (all k if uniform)
  S uniform_duration = 0;  ///< t_n - t_0 of `retimed_uniform` with the same limits
  int iterations = 0;      ///< solves taken by the iteration (not counting the last; 0 if uniform)
  /// Every segment within RetimeOptions::slack_tolerance of its limit (true if uniform: the
  /// uniform retiming is exact, with no iteration).
  bool converged = false;
};

namespace detail {

inline void validate_limits(const char* who, const Limits& l) {
  if (!l.max_rate && !l.max_acceleration && !l.max_speed && !l.max_linear_acceleration) {
    throw invalid_argument(std::string(who) +
                           ": Limits has none of max_rate, max_acceleration, max_speed and "
                           "max_linear_acceleration");
  }
  auto check = [&](const std::optional<double>& v, const char* name) {
    if (v && !(std::isfinite(*v) && *v > 0)) {
      throw invalid_argument(
          std::string(who) + ": " +
          describe((std::string("Limits::") + name + " (must be finite and > 0)").c_str(), *v));
    }
  };
  check(l.max_rate, "max_rate");
  check(l.max_acceleration, "max_acceleration");
  check(l.max_speed, "max_speed");
  check(l.max_linear_acceleration, "max_linear_acceleration");
}

/// The peaks of one segment that the limits bound (0 where the limit is absent).
template <class S>
struct Peaks {
  S rate = 0, acceleration = 0, speed = 0, linear_acceleration = 0;
};

/// The time-scale factor that brings the peaks exactly to the limits: the smallest k with
/// rate / k <= max_rate, accel / k^2 <= max_acceleration, and the same for speed and linear
/// acceleration.
template <class S>
S scale_for(const Limits& l, const Peaks<S>& p) noexcept {
  S k = 0;
  if (l.max_rate) k = std::max(k, p.rate / S(*l.max_rate));
  if (l.max_acceleration) k = std::max(k, std::sqrt(p.acceleration / S(*l.max_acceleration)));
  if (l.max_speed) k = std::max(k, p.speed / S(*l.max_speed));
  if (l.max_linear_acceleration) {
    k = std::max(k, std::sqrt(p.linear_acceleration / S(*l.max_linear_acceleration)));
  }
  return k;
}

/// scale_for of every segment, from the exact per-segment extrema of the limited quantities.
/// The linear extrema are found by argument-dependent lookup (rcubic/pose/linear_extrema.hpp
/// for rcubic::PoseSpline); a spline type without them rejects linear limits.
template <class Spline>
std::vector<spline_scalar_t<Spline>> segment_scales(const char* who, const Spline& s,
                                                    const Limits& limits) {
  using S = spline_scalar_t<Spline>;
  const std::size_t n = s.segments();
  std::vector<Peaks<S>> p(n);
  auto take = [&](const std::vector<BasicExtremum<S>>& e, S Peaks<S>::*field) {
    for (std::size_t i = 0; i < n; ++i)
      p[i].*field = e[i].value;
  };
  if (limits.max_rate) take(segment_max_rates(s), &Peaks<S>::rate);
  if (limits.max_acceleration) take(segment_max_accelerations(s), &Peaks<S>::acceleration);
  if (limits.max_speed || limits.max_linear_acceleration) {
    if constexpr (requires {
                    segment_max_speeds(s);
                    segment_max_linear_accelerations(s);
                  }) {
      if (limits.max_speed) take(segment_max_speeds(s), &Peaks<S>::speed);
      if (limits.max_linear_acceleration) {
        take(segment_max_linear_accelerations(s), &Peaks<S>::linear_acceleration);
      }
    } else {
      throw invalid_argument(std::string(who) +
                             ": Limits::max_speed and max_linear_acceleration need a spline with "
                             "positions (rcubic::PoseSpline)");
    }
  }
  std::vector<S> r(n);
  for (std::size_t i = 0; i < n; ++i)
    r[i] = scale_for(limits, p[i]);
  return r;
}

/// Knot times t_0 + sum_{j<i} factor_j h_j, and the end conditions with clamped velocities
/// divided by the factor of the adjacent interval.
template <class Spline>
std::vector<spline_scalar_t<Spline>> scaled_times(
    const Spline& s, const std::vector<spline_scalar_t<Spline>>& factor) {
  const auto t = s.times();
  std::vector<spline_scalar_t<Spline>> r(t.size());
  r[0] = t[0];
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    r[i + 1] = r[i] + factor[i] * (t[i + 1] - t[i]);
  return r;
}
/// (A spline type's own end conditions scale themselves: planning/detail/rebuild.hpp.)
template <class Ends, class S>
Ends scaled_ends(const Ends& e, S first, S last) {
  if constexpr (requires { e.scaled(first, last); }) {
    return e.scaled(first, last);
  } else {
    Ends r = e;
    if (r.start.is_clamped()) r.start.V = r.start.V / first;  // body or world frame alike
    if (r.end.is_clamped()) r.end.V = r.end.V / last;
    return r;
  }
}

template <class S>
void require_motion(const char* who, S k) {
  if (!(k > 0) || !std::isfinite(k)) {
    throw invalid_argument(std::string(who) +
                           ": the spline does not move (zero rate and acceleration), so no time "
                           "scaling attains a limit");
  }
}

}  // namespace detail

/// The uniform factor k of `retimed_uniform` (new interval = k old interval).
/// @throws rcubic::invalid_argument for bad limits or a spline at rest.
template <AttitudeSpline Spline>
spline_scalar_t<Spline> uniform_time_scale(const Spline& spline, const Limits& limits) {
  constexpr const char* who = "uniform_time_scale";
  detail::validate_limits(who, limits);
  const auto r = detail::segment_scales(who, spline, limits);
  const spline_scalar_t<Spline> k = *std::max_element(r.begin(), r.end());
  detail::require_motion(who, k);
  return k;
}

/// The spline retimed by one factor k on all intervals (see the file comment): the same
/// rotations at t_0 + k (t_i - t_0), natural ends natural, periodic ends periodic, clamped
/// velocities (body or world) V / k. One limit is attained. The end conditions are the
/// spline's own; `given_ends`, if given, must be the ones it was built with. The result is a
/// Retiming as `retimed`'s: every factor k, uniform_duration its t_n - t_0, no iterations,
/// converged.
/// @throws rcubic::invalid_argument for bad limits, a spline at rest, or ends that do not
///         match the spline; what the spline's constructor throws.
template <AttitudeSpline Spline>
Retiming<Spline> retimed_uniform(
    const Spline& spline, const Limits& limits,
    const std::optional<SplineEndsOf<Spline>>& given_ends = std::nullopt,
    const SplineOptions& options = {}) {
  const auto ends = detail::resolve_ends("retimed_uniform", spline, given_ends);
  const auto k = uniform_time_scale(spline, limits);
  std::vector<spline_scalar_t<Spline>> f(spline.segments(), k);
  const auto t = spline.times();
  const spline_scalar_t<Spline> T = k * (t.back() - t.front());
  Spline s = detail::rebuild(spline, detail::scaled_times(spline, f),
                             detail::scaled_ends(ends, k, k), options);
  return Retiming<Spline>{std::move(s), std::move(f), T, 0, true};
}

/// The spline retimed with one factor per interval, never longer than `retimed_uniform`,
/// with every limit respected everywhere.
///
/// Algorithm. Let r_i = scale_for(limits, peaks of segment i) on the current spline and
/// r = max_i r_i; the current spline stretched uniformly by r is feasible with one limit
/// attained (the file comment), and its duration r sum(h) is a candidate. Iteration m:
///  1. solve the spline with intervals h (the first iterate is the given spline), take r_i, r,
///     and keep the candidate h r if it is the shortest so far;
///  2. shrink every slack interval: h_i <- h_i r_i / r, the factor clamped to [1/2, 1]
///     (segments at their limit keep their length). A segment's own peaks scale like 1 / h_i
///     with its length (the file comment), so alone it would reach its limit in one step; the
///     coupling through the neighbours' peaks (|V| and |V'| are continuous at a knot, where
///     two segments can share their peak) is what makes this iterate.
/// Stopping rule: converged when every r_i >= (1 - slack_tolerance) r (no segment has slack left to
/// remove: the iteration's fixed point), else after `options.max_iterations` solves
/// (`converged` false). The best duration is no stopping rule: it has plateaus, over which it
/// gains nothing for several iterations before it falls again (docs/benchmarks.md, "Knot
/// times"). The best candidate is then solved once more; if its exact peaks exceed a limit (by
/// the solve's tolerance) it is stretched uniformly by that ratio (and 4500 epsilon of S more,
/// 1e-12 for double) and solved again, so the returned spline respects the limits to the
/// rounding of the exact extrema. The first candidate is the uniform
/// retiming, so the result is never longer than it (if no iteration improves on it, the uniform
/// spline is returned). Clamped ends: the end velocity is divided by its interval's factor, as
/// under uniform scaling; periodic ends stay periodic (the wrap joins the first and last intervals,
/// whose factors may differ). Each solve is warm-started from the latest solved iterate rescaled to
/// the new intervals (CubicSpline's warm-start constructor).
/// @throws as retimed_uniform, and rcubic::invalid_argument for bad options.
template <AttitudeSpline Spline>
Retiming<Spline> retimed(const Spline& spline, const Limits& limits,
                         const std::optional<SplineEndsOf<Spline>>& given_ends = std::nullopt,
                         const RetimeOptions& options = {}) {
  using S = spline_scalar_t<Spline>;
  constexpr const char* who = "retimed";
  detail::validate_limits(who, limits);
  if (!(options.slack_tolerance > 0 && options.slack_tolerance < 1) || options.max_iterations < 1) {
    throw invalid_argument(std::string(who) +
                           ": RetimeOptions needs 0 < slack_tolerance < 1 and max_iterations >= 1");
  }
  const auto ends = detail::resolve_ends(who, spline, given_ends);
  const std::size_t n = spline.segments();
  auto ratios = [&](const Spline& s) { return detail::segment_scales(who, s, limits); };
  const auto h0 = [&] {
    const auto t = spline.times();
    std::vector<S> h(n);
    for (std::size_t i = 0; i < n; ++i)
      h[i] = t[i + 1] - t[i];
    return h;
  }();
  auto duration = [](const std::vector<S>& f, const std::vector<S>& h) {
    S T = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      T += f[i] * h[i];
    return T;
  };

  // factors relative to the original intervals
  std::vector<S> f(n, S(1));
  std::vector<S> best;
  S best_T = 0, uniform_T = 0;
  int iterations = 0;
  bool converged = false;
  std::optional<Spline> current;
  // Runs at least once (max_iterations >= 1 is checked above), so `best` is never empty.
  for (int m = 0;; ++m) {
    if (m > 0) {
      current.emplace(detail::rebuild(spline, detail::scaled_times(spline, f),
                                      detail::scaled_ends(ends, f.front(), f.back()),
                                      options.spline, current ? &*current : &spline));
      ++iterations;
    }
    const std::vector<S> r = ratios(current ? *current : spline);
    const S rmax = *std::max_element(r.begin(), r.end());
    detail::require_motion(who, rmax);
    const S T = rmax * duration(f, h0);
    if (m == 0) uniform_T = T;
    if (best.empty() || T < best_T) {
      best_T = T;
      best = f;
      for (auto& v : best)
        v *= rmax;
    }
    converged = true;
    for (std::size_t i = 0; i < n; ++i) {
      converged = converged && r[i] >= (1 - options.slack_tolerance) * rmax;
      f[i] *= std::clamp(r[i] / rmax, S(0.5), S(1));
    }
    if (converged || m >= options.max_iterations) break;
  }

  // Solve the best candidate; stretch uniformly while rounding in the solve leaves a limit
  // exceeded.
  for (int pass = 0; pass < 3; ++pass) {
    Spline s = detail::rebuild(spline, detail::scaled_times(spline, best),
                               detail::scaled_ends(ends, best.front(), best.back()), options.spline,
                               current ? &*current : &spline);
    const std::vector<S> r = ratios(s);
    const S k = *std::max_element(r.begin(), r.end());
    if (k <= 1) {
      if (duration(best, h0) > uniform_T) break;  // never longer than uniform
      return Retiming<Spline>{std::move(s), best, uniform_T, iterations, converged};
    }
    // The next solve, warm-started from this one uniformly stretched, reproduces its peaks
    // divided by the stretch to rounding, so a stretch of exactly k would leave the ratio at
    // 1 +- an ulp; 4500 epsilon more (1e-12 for double, the extrema's accuracy) makes the next
    // pass meet the limits.
    constexpr S kMargin =
        S(1e-12) * (std::numeric_limits<S>::epsilon() / std::numeric_limits<double>::epsilon());
    for (auto& v : best)
      v *= k * (1 + kMargin);
    current.emplace(std::move(s));
  }
  Retiming<Spline> uniform = retimed_uniform(spline, limits, given_ends, options.spline);
  uniform.uniform_duration = uniform_T;
  uniform.iterations = iterations;
  uniform.converged = converged;
  return uniform;
}

}  // namespace rcubic
