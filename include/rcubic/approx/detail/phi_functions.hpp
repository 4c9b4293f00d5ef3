#pragma once
/// @file approx/detail/phi_functions.hpp
/// Phi_k(tau) = tau^k phi_k(-i d tau), k = 0..5: the k-fold integrals of e^{-i d s} from 0.
///
/// phi_k(z) = sum_{j>=0} z^j / (j + k)! are the functions of exponential integrators. The
/// paper's endomorphisms L0, L1, M0, M1, M_B (eqs. 11-15) and the integral I^2(I(q) e~)(B) are
/// combinations of them in which the 1/d^k prefactors have cancelled analytically; e.g.
/// M0 = i Phi_3 and M1 = i Phi_4 (see docs/approximants.md). Evaluating the Phi_k directly
/// removes the catastrophic cancellation of eqs. (11)-(15) for small u = d tau.
///
/// They satisfy Phi_0 = e^{-iu}, Phi_k' = Phi_{k-1}, Phi_k(0) = 0 (k >= 1) and the recurrence
///   Phi_k = tau^k / k! - i d Phi_{k+1}.
/// For |u| >= kSeriesSwitch the recurrence runs forward from Phi_0 (its error grows by about
/// (k+1)/|u| per step, which is < 1 for most steps there); below it, Phi_5 comes from its
/// Taylor series and the recurrence runs downward (error factor about |u|/(k+1) per step).

#include <array>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "../../math/cmath.hpp"
#include "../../math/complex.hpp"
#include "../../math/fast_sincos.hpp"

namespace rcubic::detail {

inline constexpr int kPhiMax = 5;

template <class S>
struct PhiTable {
  std::array<Complex<S>, kPhiMax + 1> P{};  ///< P[k] = Phi_k(tau)
  S cos_u{};                                ///< cos(u), u = d tau
  S sin_u{};                                ///< sin(u)
};

/// |u| below which Phi_5 is summed as a series (then the recurrence runs downward).
template <class S>
inline constexpr S kPhiSeriesSwitch = S(2);

/// Number of series terms that make the truncation error of phi_5(-iu) at |u| = switch
/// smaller than eps * phi_5(0) / 4.
template <class S>
constexpr int phi_series_terms() noexcept {
  const long double u = static_cast<long double>(kPhiSeriesSwitch<S>);
  long double term = 1.0L / 120.0L;  // 1/5!
  const long double target = static_cast<long double>(std::numeric_limits<S>::epsilon()) / 480.0L;
  int j = 0;
  while (term > target) {
    ++j;
    term *= u / static_cast<long double>(j + kPhiMax);
  }
  return j + 1;
}

/// Taylor coefficients of phi_5(z) = sum_j z^j / (j+5)!, split by parity of j and computed at
/// compile time: even[m] = 1/(2m+5)!, odd[m] = 1/(2m+6)!.
template <class S>
struct PhiSeriesCoefficients {
  static constexpr int n_even = (phi_series_terms<S>() + 2) / 2;
  static constexpr int n_odd = (phi_series_terms<S>() + 1) / 2;
  std::array<S, n_even> even{};
  std::array<S, n_odd> odd{};
};

template <class S>
constexpr PhiSeriesCoefficients<S> make_phi_series_coefficients() noexcept {
  PhiSeriesCoefficients<S> c;
  long double f = 1.0L / 120.0L;  // 1/5!
  for (int j = 0; j < 2 * (c.n_even + c.n_odd); ++j) {
    if (j % 2 == 0 && j / 2 < c.n_even) c.even[static_cast<std::size_t>(j / 2)] = static_cast<S>(f);
    if (j % 2 == 1 && j / 2 < c.n_odd) c.odd[static_cast<std::size_t>(j / 2)] = static_cast<S>(f);
    f /= static_cast<long double>(j + 6);
  }
  return c;
}

template <class S>
inline constexpr PhiSeriesCoefficients<S> kPhiSeriesCoefficients =
    make_phi_series_coefficients<S>();

/// c[0] + c[1] w + ... + c[N-1] w^{N-1} as P0(w^2) + w P1(w^2): two independent Horner chains
/// of half the length, which halves the latency of the dependent multiply-adds.
template <class S, std::size_t N>
constexpr S polynomial(const std::array<S, N>& c, S w) noexcept {
  const S w2 = w * w;
  constexpr std::size_t last_even = (N - 1) / 2 * 2, last_odd = N >= 2 ? (N - 2) / 2 * 2 + 1 : 0;
  S even = c[last_even];
#pragma GCC unroll 16  // straight-line code, so that the batch lane loops vectorise
  for (std::size_t j = last_even; j >= 2; j -= 2)
    even = even * w2 + c[j - 2];
  if constexpr (N < 2) return even;
  S odd = c[last_odd];
#pragma GCC unroll 16  // straight-line code, so that the batch lane loops vectorise
  for (std::size_t j = last_odd; j >= 3; j -= 2)
    odd = odd * w2 + c[j - 2];
  return even + w * odd;
}

/// How phi_table evaluates: `scalar` branches on |u| and uses detail::sincos (constexpr);
/// `lanes` computes both branches and selects, with (for double) the branch-free
/// sincos_kernel (valid for |u/2| < kFastSincosLimit), so that the batch loops over lanes,
/// which call it, stay straight-line code that GCC vectorises.
enum class PhiMode { scalar, lanes };

/// Phi_1..Phi_5 by the forward recurrence Phi_{k+1} = i (Phi_k - tau^k / k!) / d from
/// Phi_1 = e^{-iu/2} 2 sin(u/2) / d (sh, ch: sin and cos of u/2).
template <class S>
[[gnu::always_inline]] constexpr void phi_forward(PhiTable<S>& t,
                                                  const std::array<S, kPhiMax + 1>& pow_fact, S sh,
                                                  S ch, S d) noexcept {
  const S inv_d = S(1) / d;
  t.P[1] = (S(2) * sh * inv_d) * Complex<S>{ch, -sh};
#pragma GCC unroll 8
  for (int k = 1; k < kPhiMax; ++k) {
    const Complex<S> diff = t.P[k] - Complex<S>{pow_fact[k], S(0)};
    t.P[k + 1] = inv_d * times_i(diff);
  }
}

/// Phi_5 from its Taylor series, then Phi_4..Phi_1 by the downward recurrence
/// Phi_k = tau^k / k! - i d Phi_{k+1}.
template <class S>
[[gnu::always_inline]] constexpr void phi_series(PhiTable<S>& t,
                                                 const std::array<S, kPhiMax + 1>& pow_fact, S u,
                                                 S d) noexcept {
  // phi_5(-iu) = sum_j (-iu)^j / (j+5)!: the even j give the real part, the odd j the
  // imaginary part; both are polynomials in w = -u^2 (two Horner chains each, see polynomial).
  constexpr const auto& c = kPhiSeriesCoefficients<S>;
  const S w = -(u * u);
  const S re = polynomial(c.even, w);
  const S im = -u * polynomial(c.odd, w);  // (-iu)^{2m+1} = -i u (-u^2)^m
  // tau^5 phi_5 = 5! (tau^5/5!) phi_5. (cppcheck 2.10 takes pow_fact for std::array<S, 5>.)
  // cppcheck-suppress containerOutOfBounds
  t.P[kPhiMax] = pow_fact[kPhiMax] * S(120) * Complex<S>{re, im};
#pragma GCC unroll 8
  for (int k = kPhiMax - 1; k >= 1; --k) {
    t.P[k] = Complex<S>{pow_fact[k], S(0)} - d * times_i(t.P[k + 1]);
  }
}

/// The table Phi_0..Phi_5 at tau for frequency d (any signs; u = d tau). The one definition of
/// the table for the single evaluation (Mode = scalar) and the batch lanes (Mode = lanes).
template <class S, PhiMode Mode = PhiMode::scalar>
[[gnu::always_inline]] constexpr PhiTable<S> phi_table(S tau, S d) noexcept {
  PhiTable<S> t;
  const S u = d * tau;
  // One sincos of u/2 gives e^{-iu} and Phi_1 = tau phi_1(-iu) = e^{-iu/2} 2 sin(u/2) / d
  // without the cancellation of e^{-iu} - 1 near u = 2 pi n.
  S sh{}, ch{};
  if constexpr (Mode == PhiMode::lanes && std::is_same_v<S, double>) {
    sincos_kernel(u / S(2), sh, ch);
  } else {  // (the batch functions use the lanes only for double)
    sincos(u / S(2), sh, ch);
  }
  t.cos_u = (ch - sh) * (ch + sh);
  t.sin_u = S(2) * sh * ch;
  t.P[0] = Complex<S>{t.cos_u, -t.sin_u};  // e^{-iu}
  // tau^k / k!
  constexpr std::array<S, kPhiMax + 1> inv{S(1),        S(1),        S(1) / S(2),
                                           S(1) / S(3), S(1) / S(4), S(1) / S(5)};
  std::array<S, kPhiMax + 1> pow_fact{};
  pow_fact[0] = S(1);
  // cppcheck 2.10 takes both arrays for std::array<S, 5> (it drops the + 1 of kPhiMax + 1) and
  // reports k = kPhiMax as out of bounds; the size is 6, as the static_assert checks.
  static_assert(pow_fact.size() == kPhiMax + 1 && inv.size() == kPhiMax + 1);
#pragma GCC unroll 8
  for (int k = 1; k <= kPhiMax; ++k)
    // cppcheck-suppress containerOutOfBounds
    pow_fact[k] = pow_fact[k - 1] * tau * inv[k];

  const bool forward = abs(u) >= kPhiSeriesSwitch<S>;
  if constexpr (Mode == PhiMode::scalar) {
    if (forward) {
      phi_forward(t, pow_fact, sh, ch, d);
    } else {
      phi_series(t, pow_fact, u, d);  // Phi_0 stays the exact e^{-iu}
    }
  } else {
    // Both branches, selected per component (a select on the struct would be a branch).
    PhiTable<S> f = t, s = t;
    phi_forward(f, pow_fact, sh, ch, d);
    phi_series(s, pow_fact, u, d);
#pragma GCC unroll 8
    for (std::size_t k = 1; k <= kPhiMax; ++k) {
      t.P[k].re = forward ? f.P[k].re : s.P[k].re;
      t.P[k].im = forward ? f.P[k].im : s.P[k].im;
    }
  }
  return t;
}

}  // namespace rcubic::detail
