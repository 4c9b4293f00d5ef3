#pragma once
/// @file spline/detail/time_scale.hpp
/// The solver's time: tau = (t - t_0) / T, with T = 2^e the power of two nearest (in log2) the
/// mean interval (t_n - t_0) / n.
///
/// A Riemannian cubic spline is invariant under t -> c t (V -> V/c, V' -> V'/c^2,
/// V'' -> V''/c^3, J -> J/c^3), so the solver works on the keyframes in tau, where the mean
/// interval is within a factor sqrt(2) of 1 whatever the unit of t, and every tolerance,
/// step limit and threshold of spline/detail/ means the same for every time unit. Results are
/// mapped back at the boundary: a rate of order p (V: 1, V': 2, V'': 3, J: 3) in tau units is
/// r / T^p in physical ones. T is a power of two so that this map is exact in both directions
/// (a change of exponent; unless the result underflows into the subnormals or overflows), and
/// knot data read out in physical units map back bitwise to the solver's. Times are not exact:
/// t - t_0 rounds (once), the division by T does not.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "../../validate.hpp"
#include "../../vec3.hpp"
#include "../options.hpp"

namespace rcubic::detail {

template <class S>
struct TimeScale {
  S origin = 0;      ///< t_0
  int exponent = 0;  ///< T = 2^exponent
  /// 2^(-p exponent) for p = 0..3 (exact: powers of two), and whether each of them and its
  /// inverse is a normal number, so that multiplying by it rounds exactly as ldexp does
  /// (a product is then exact unless it is itself subnormal or overflows). Evaluation maps
  /// four numbers per sample; a multiplication is much cheaper than a call of ldexp.
  std::array<S, 4> to_physical_factor{S(1), S(1), S(1), S(1)};
  std::array<S, 4> to_solver_factor{S(1), S(1), S(1), S(1)};
  bool factors_normal = true;

  /// The scale of keyframe times starting at `t0`, `segments` intervals spanning `span`
  /// (finite and > 0): T = 2^round(log2(span / segments)).
  static TimeScale of(S t0, S span, std::size_t segments) noexcept {
    using std::frexp;
    using std::sqrt;
    int e = 0;
    const S m = frexp(span / static_cast<S>(segments), &e);  // mean = m 2^e, 0.5 <= m < 1
    return with_exponent(t0, m < sqrt(S(0.5)) ? e - 1 : e);
  }
  /// The scale with origin t0 and T = 2^exponent.
  static TimeScale with_exponent(S t0, int exponent) noexcept {
    using std::ldexp;
    TimeScale s{t0, exponent};
    const int limit = std::numeric_limits<S>::max_exponent - 2;  // 2^(+-limit) normal
    s.factors_normal = 3 * (exponent < 0 ? -exponent : exponent) <= limit;
    for (int p = 0; p <= 3; ++p) {
      s.to_physical_factor[static_cast<std::size_t>(p)] = ldexp(S(1), -p * exponent);
      s.to_solver_factor[static_cast<std::size_t>(p)] = ldexp(S(1), p * exponent);
    }
    return s;
  }

  /// tau of a physical time t.
  [[nodiscard]] S to_solver(S t) const noexcept { return scaled(t - origin, 1, 1); }
  /// A physical interval length in tau units (exact).
  [[nodiscard]] S length_to_solver(S h) const noexcept { return scaled(h, 1, 1); }
  /// A rate of order p given in tau units (per tau^p), in physical units: r / T^p (exact).
  [[nodiscard]] S to_physical(S r, int p) const noexcept { return scaled(r, p, p); }
  [[nodiscard]] Vec3<S> to_physical(const Vec3<S>& r, int p) const noexcept {
    return Vec3<S>{to_physical(r[0], p), to_physical(r[1], p), to_physical(r[2], p)};
  }
  /// A physical rate of order p in tau units: r T^p (exact).
  [[nodiscard]] Vec3<S> to_solver(const Vec3<S>& r, int p) const noexcept {
    return Vec3<S>{scaled(r[0], -p, p), scaled(r[1], -p, p), scaled(r[2], -p, p)};
  }

 private:
  /// r 2^(-power exponent), |power| = p <= 3: by the cached factor where it is normal, else
  /// by ldexp (the same result: both round only a subnormal or overflowing product).
  [[nodiscard]] S scaled(S r, int power, int p) const noexcept {
    using std::ldexp;
    if (factors_normal) {
      // p <= 3 by the callers; the bound is spelled out so that an out-of-line copy of a
      // caller, where p is unknown, still indexes the 4 factors provably in range.
      const std::size_t k = std::min(static_cast<std::size_t>(p), std::size_t{3});
      return r * (power >= 0 ? to_physical_factor[k] : to_solver_factor[k]);
    }
    return ldexp(r, -power * exponent);
  }
};

/// The solver's time scale of keyframe times `t` (spline/detail/time_scale.hpp), and the
/// times in it (`tau`).
/// @throws rcubic::invalid_argument if t_n - t_0 is not finite, or two times are one in the
///         solver's time (t_i - t_0 rounds to t_{i-1} - t_0: times far closer together than
///         their distance from t_0 resolves).
template <class S>
TimeScale<S> time_scale_of(const char* who, const std::vector<S>& t, std::vector<S>& tau) {
  const S span = t.back() - t.front();
  if (!std::isfinite(span)) {
    throw invalid_argument(std::string(who) + ": " + describe("t_n - t_0", span) +
                           " is not representable in the scalar type");
  }
  const TimeScale<S> scale = TimeScale<S>::of(t.front(), span, t.size() - 1);
  tau.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    tau[i] = scale.to_solver(t[i]);
    if (i > 0 && !(tau[i] > tau[i - 1])) {
      throw invalid_argument(std::string(who) + ": keyframes " + std::to_string(i - 1) + " and " +
                             std::to_string(i) + " are too close together to resolve against " +
                             describe("t_0", t.front()) + " (t_i - t_0 rounds to the same value)");
    }
  }
  return scale;
}

/// The end condition in the solver's time: a clamped velocity times T.
template <class S>
BasicEndCondition<S> in_solver_time(const BasicEndCondition<S>& c, const TimeScale<S>& scale) {
  BasicEndCondition<S> out = c;
  if (c.is_clamped()) out.V = scale.to_solver(c.V, 1);
  return out;
}

}  // namespace rcubic::detail
