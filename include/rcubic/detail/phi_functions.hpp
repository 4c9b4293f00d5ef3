#pragma once
/// @file detail/phi_functions.hpp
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
#include <limits>

#include "cmath.hpp"
#include "complex.hpp"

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

/// The table Phi_0..Phi_5 at tau for frequency d (any signs; u = d tau).
template <class S>
constexpr PhiTable<S> phi_table(S tau, S d) noexcept {
  PhiTable<S> t;
  const S u = d * tau;
  // One sincos of u/2 gives e^{-iu} and Phi_1 = tau phi_1(-iu) = e^{-iu/2} 2 sin(u/2) / d
  // without the cancellation of e^{-iu} - 1 near u = 2 pi n.
  S sh{}, ch{};
  sincos(u / S(2), sh, ch);
  t.cos_u = (ch - sh) * (ch + sh);
  t.sin_u = S(2) * sh * ch;
  t.P[0] = Complex<S>{t.cos_u, -t.sin_u};  // e^{-iu}
  // tau^k / k!
  std::array<S, kPhiMax + 1> pow_fact{};
  pow_fact[0] = S(1);
  for (int k = 1; k <= kPhiMax; ++k)
    pow_fact[k] = pow_fact[k - 1] * tau / S(k);

  if (abs(u) >= kPhiSeriesSwitch<S>) {
    // Phi_{k+1} = i (Phi_k - tau^k / k!) / d
    const S inv_d = S(1) / d;
    t.P[1] = (S(2) * sh * inv_d) * Complex<S>{ch, -sh};
    for (int k = 1; k < kPhiMax; ++k) {
      const Complex<S> diff = t.P[k] - Complex<S>{pow_fact[k], S(0)};
      t.P[k + 1] = inv_d * times_i(diff);
    }
    return t;
  }
  // phi_5(-iu) = sum_j (-iu)^j / (j+5)!: the even j give the real part, the odd j the
  // imaginary part; both are polynomials in w = u^2, summed by Horner from the small end.
  constexpr int n = phi_series_terms<S>();
  const S w = u * u;
  S re = 0, im = 0;
  for (int j = n + (n % 2); j >= 0; j -= 2) {
    // coefficient of (-iu)^j / (j+5)! with j even: (-1)^{j/2} u^j / (j+5)!
    S c = S(1);
    for (int m = 1; m <= j + kPhiMax; ++m)
      c /= S(m);
    re = re * (-w) + c;
  }
  for (int j = n + 1 - (n % 2); j >= 1; j -= 2) {
    S c = S(1);
    for (int m = 1; m <= j + kPhiMax; ++m)
      c /= S(m);
    im = im * (-w) + c;  // (-iu)^j for odd j = -i (-1)^{(j-1)/2} u^j
  }
  im = -u * im;
  t.P[kPhiMax] = pow_fact[kPhiMax] * S(120) * Complex<S>{re, im};  // tau^5 phi_5
  // Phi_k = tau^k / k! - i d Phi_{k+1}, downward to k = 1; Phi_0 stays the exact e^{-iu}.
  for (int k = kPhiMax - 1; k >= 1; --k) {
    t.P[k] = Complex<S>{pow_fact[k], S(0)} - d * times_i(t.P[k + 1]);
  }
  return t;
}

}  // namespace rcubic::detail
