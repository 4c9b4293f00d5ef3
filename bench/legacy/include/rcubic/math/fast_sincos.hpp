#pragma once
/// @file math/fast_sincos.hpp
/// A branch-light sincos for double, for the closed forms' hot paths (issue 4).
///
/// glibc's sincos is correctly rounded but costs about 100 instructions with its argument
/// checks; the approximants need about 1 ulp. This kernel reduces x = k pi/2 + r with a
/// three-part Cody-Waite pi/2 (exact for |k| < 2^20), kept as a double-double r + rl, and
/// evaluates the minimax polynomials of
/// fdlibm's __kernel_sin / __kernel_cos on |r| <= pi/4 (error below 1 ulp there), then picks
/// the quadrant arithmetically. |x| >= kFastSincosLimit falls back to std::sin/std::cos.
/// Measured against long-double sin/cos on 2.1e6 points (tests/test_cmath.cpp): below 1 ulp.

#include <cmath>

namespace rcubic::detail {

/// Beyond this |x| the three-part reduction is no longer exact; std:: takes over.
inline constexpr double kFastSincosLimit = 1.0e5;

/// The kernel of fast_sincos without the range check: valid for |x| < kFastSincosLimit, and
/// branch-free, so loops over it vectorise (the batch evaluators use it).
[[gnu::always_inline]] inline void sincos_kernel(double x, double& s, double& c) noexcept {
  constexpr double two_over_pi = 6.36619772367581382433e-01;
  constexpr double pio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double pio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double pio2_3 = 2.02226624879595063154e-21;  // the rest
  // Round to nearest by the 1.5 * 2^52 trick (|x 2/pi| < 2^51 here): one add and one subtract,
  // where std::nearbyint is a library call without SSE4.1.
  constexpr double round_magic = 6755399441055744.0;
  const double k = (x * two_over_pi + round_magic) - round_magic;
  // r = r + rl as a double-double: t is exact; Fast2Sum recovers the rounding of t - k pio2_2.
  const double t = x - k * pio2_1;
  const double w2 = k * pio2_2;
  const double r = t - w2;
  const double rl = ((t - r) - w2) - k * pio2_3;
  const double z = r * r;
  // fdlibm __kernel_sin: sin r = r + r^3 (S1 + z (S2 + ... + z S6))
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double ps = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  // sin(r + rl) = sin r + rl cos r to first order in rl (|rl| <= ulp(r))
  const double sin_r = r + (r * z * (S1 + z * ps) + rl * (1.0 - 0.5 * z));
  // fdlibm __kernel_cos: cos r = 1 - z/2 + z^2 (C1 + z (C2 + ... + z C6)), with the 1 - z/2
  // split so that its rounding error is recovered.
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double pc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cos_r = w + ((((1.0 - w) - hz) + z * pc) - r * rl);
  // Quadrant q = k mod 4 from k's bits, as exact arithmetic blends (no branches, no selects,
  // so that loops over the kernel vectorise): floor(k/2) = round((k - 1/2)/2) for integer k.
  // (s, c) = (sin r, cos r), (cos r, -sin r), (-sin r, -cos r), (-cos r, sin r).
  const double half = ((k - 0.5) * 0.5 + round_magic) - round_magic;        // floor(k/2)
  const double quarter = ((half - 0.5) * 0.5 + round_magic) - round_magic;  // floor(k/4)
  const double odd = k - 2.0 * half;                                        // q & 1, 0 or 1
  const double second = half - 2.0 * quarter;                               // (q >> 1) & 1
  const double a = odd * cos_r + (1.0 - odd) * sin_r;
  const double b = (1.0 - odd) * cos_r + odd * sin_r;
  const double flip_c = odd + second - 2.0 * odd * second;  // odd xor second
  s = (1.0 - 2.0 * second) * a;
  c = (1.0 - 2.0 * flip_c) * b;
}

/// sin and cos of x (double). Not constexpr (see cmath.hpp for the constant-evaluated path).
[[gnu::always_inline]] inline void fast_sincos(double x, double& s, double& c) noexcept {
  if (!(std::abs(x) < kFastSincosLimit)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  sincos_kernel(x, s, c);
}

}  // namespace rcubic::detail
