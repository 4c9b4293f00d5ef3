#pragma once
/// @file math/cmath.hpp
/// sqrt, sin, cos, atan2 that are usable in constant expressions.
///
/// When constant-evaluated (`std::is_constant_evaluated()`) these use the portable series
/// below, computed in long double; otherwise they call the `std::` functions, so run-time
/// results and speed are exactly those of the C library. g++ would fold `std::sin` at compile
/// time as an extension, but clang++ does not, hence this layer.
///
/// Accuracy when constant-evaluated: a few ulps of double for |x| up to about 1e6 (sin, cos),
/// which is what the `static_assert` tests need. At run time sqrt, sin, cos and atan2 are
/// glibc's, except `sincos` for double, which is fast_sincos (about 1 ulp).

#include <cmath>
#include <limits>
#include <type_traits>

#include "fast_sincos.hpp"

namespace rcubic::detail {

template <class S>
constexpr S abs(S x) noexcept {
  return x < S(0) ? -x : x;
}

/// True for finite x; usable in constant expressions (no NaN arithmetic there), std::isfinite
/// (a mask and a compare) at run time.
template <class S>
constexpr bool isfinite(S x) noexcept {
  if (std::is_constant_evaluated()) {
    return x == x && x <= std::numeric_limits<S>::max() && x >= -std::numeric_limits<S>::max();
  }
  return std::isfinite(x);
}

namespace ce {  // constant-evaluation kernels, long double throughout

inline constexpr long double pi_l = 3.141592653589793238462643383279502884L;
// pi/2 split in two so that k * pio2_hi is exact for the |k| this layer is used with.
inline constexpr long double pio2_hi = 1.5707963267341256141662597656250L;  // 33 bits
inline constexpr long double pio2_lo = 6.0771005065061926014751442098584e-11L;

constexpr long double sqrt(long double x) noexcept {
  // sqrt(+-0) = +-0, sqrt(inf) = inf, sqrt(NaN) = NaN, and NaN for x < 0 as std::sqrt (this
  // returned x itself for x < 0: clang-tidy bugprone-branch-clone found `x == 0 ? x : x`).
  if (x == 0.0L || x > std::numeric_limits<long double>::max() || x != x) return x;
  if (x < 0.0L) return std::numeric_limits<long double>::quiet_NaN();
  // Scale into [0.25, 4) by powers of 4, so that Newton converges in a few steps.
  long double scale = 1.0L;
  while (x >= 4.0L) {
    x *= 0.25L;
    scale *= 2.0L;
  }
  while (x < 0.25L) {
    x *= 4.0L;
    scale *= 0.5L;
  }
  long double r = 1.0L;
  for (int i = 0; i < 8; ++i)
    r = 0.5L * (r + x / r);
  return r * scale;
}

/// sin and cos of r with |r| <= pi/4 by their Taylor series.
constexpr void sincos_reduced(long double r, long double& s, long double& c) noexcept {
  const long double r2 = r * r;
  long double term_s = r, term_c = 1.0L;
  s = r;
  c = 1.0L;
  for (int n = 1; n < 14; ++n) {
    term_s *= -r2 / static_cast<long double>((2 * n) * (2 * n + 1));
    term_c *= -r2 / static_cast<long double>((2 * n - 1) * (2 * n));
    s += term_s;
    c += term_c;
  }
}

constexpr void sincos(long double x, long double& s, long double& c) noexcept {
  // Reduce x = k pi/2 + r with |r| <= pi/4 (Cody-Waite with a two-part pi/2).
  const long double kf = x / (pi_l / 2.0L);
  long long k = static_cast<long long>(kf + (kf >= 0.0L ? 0.5L : -0.5L));
  const long double r =
      (x - static_cast<long double>(k) * pio2_hi) - static_cast<long double>(k) * pio2_lo;
  long double sr = 0.0L, cr = 0.0L;
  sincos_reduced(r, sr, cr);
  switch (((k % 4) + 4) % 4) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

/// atan(z) for 0 <= z <= 1.
constexpr long double atan_unit(long double z) noexcept {
  // atan(z) = pi/4 + atan((z - 1)/(z + 1)) moves z into |z| <= tan(pi/8).
  long double offset = 0.0L;
  if (z > 0.41421356237309504880L) {
    offset = pi_l / 4.0L;
    z = (z - 1.0L) / (z + 1.0L);
  }
  const long double z2 = z * z;
  long double term = z, sum = z;
  for (int n = 1; n < 40; ++n) {
    term *= -z2;
    sum += term / static_cast<long double>(2 * n + 1);
  }
  return offset + sum;
}

constexpr long double atan2(long double y, long double x) noexcept {
  if (x == 0.0L && y == 0.0L) return 0.0L;
  const long double ay = y < 0 ? -y : y, ax = x < 0 ? -x : x;
  long double a = ay <= ax ? atan_unit(ay / ax) : pi_l / 2.0L - atan_unit(ax / ay);
  if (x < 0.0L) a = pi_l - a;
  return y < 0.0L ? -a : a;
}

}  // namespace ce

template <class S>
constexpr S sqrt(S x) noexcept {
  if (std::is_constant_evaluated()) return static_cast<S>(ce::sqrt(static_cast<long double>(x)));
  return std::sqrt(x);
}

template <class S>
constexpr S sin(S x) noexcept {
  if (std::is_constant_evaluated()) {
    long double s = 0.0L, c = 0.0L;
    ce::sincos(static_cast<long double>(x), s, c);
    return static_cast<S>(s);
  }
  return std::sin(x);
}

template <class S>
constexpr S cos(S x) noexcept {
  if (std::is_constant_evaluated()) {
    long double s = 0.0L, c = 0.0L;
    ce::sincos(static_cast<long double>(x), s, c);
    return static_cast<S>(c);
  }
  return std::cos(x);
}

/// Both sin(x) and cos(x). For double at run time this is fast_sincos (about 1 ulp, see
/// fast_sincos.hpp); float and long double call std::sin and std::cos. Always inlined: as a
/// call, s and c go through memory on the closed forms' critical path.
template <class S>
[[gnu::always_inline]] constexpr void sincos(S x, S& s, S& c) noexcept {
  if (std::is_constant_evaluated()) {
    long double sl = 0.0L, cl = 0.0L;
    ce::sincos(static_cast<long double>(x), sl, cl);
    s = static_cast<S>(sl);
    c = static_cast<S>(cl);
    return;
  }
  if constexpr (std::is_same_v<S, double>) {
    fast_sincos(x, s, c);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

template <class S>
constexpr S atan2(S y, S x) noexcept {
  if (std::is_constant_evaluated()) {
    return static_cast<S>(ce::atan2(static_cast<long double>(y), static_cast<long double>(x)));
  }
  return std::atan2(y, x);
}

/// pi in the precision of S.
template <class S>
inline constexpr S pi = static_cast<S>(ce::pi_l);

}  // namespace rcubic::detail
