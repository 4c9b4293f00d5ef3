#pragma once
/// @file spline/detail/knot_correction.hpp
/// The correction that makes an evaluated spline meet its keyframes and its knot data to
/// rounding.
///
/// Newton's method leaves the integrated end state (x~, V~, V~') of segment i at t_{i+1} off the
/// keyframe R_{i+1} and the next segment's start data (V_{i+1}, V'_{i+1}) by the solver's
/// residual. The evaluated curve on [t_i, t_{i+1}] is the integrated one (x~, V~, V~', V~'')
/// corrected by a rotation vector delta(t) whose value and first three derivatives vanish at
/// t_i, so that the curve's x, V, V', V'' there are keyframe i and the knot data exactly:
///
///   x   = x~ exp(hat(delta)),
///   V   = V~ + V~ x delta + delta',
///   V'  = V~' + V~' x delta + V~ x delta' + delta'',
///   V'' = V~'' + V~'' x delta + 2 V~' x delta' + V~ x delta'' + delta''',
///
/// the body angular velocity of x~ exp(hat(delta)) and its derivatives to first order in delta
/// (the terms left out are O(|delta| (|delta| + |delta'| + |delta''|)), below rounding for the
/// residuals of the default tolerance). delta(t) = u^4 (A + u (B + u C)), u = t - t_i, is the
/// sextic whose value and first two derivatives at t_{i+1} make (x, V, V') there equal the
/// targets. It is of the size of the residual (rotation mismatch E0 = log(x~^T R_{i+1}), and
/// h (V mismatch), h^2 (V' mismatch) in radians), so the evaluated curve differs from the
/// integrated cubic by no more than the residual allows; V'' jumps at t_{i+1} by up to
/// 120 |E0| / h^3 more than the cubics' own jump. exp(hat(delta)) is taken as the normalised
/// quaternion (1, delta / 2), which is exact to O(|delta|^3).
///
/// The correction is added to the polynomials of the segment's Taylor steps once, at
/// construction (fold_knot_correction): the corrected curve is again the dense output, its V'
/// and V'' are the derivatives of its V (the formulas above), and evaluation costs what it did.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "../../so3.hpp"
#include "../../vec3.hpp"
#include "segment_flow.hpp"

namespace rcubic::detail {

/// delta(t) = u^4 (A + u (B + u C)) on one segment, u = t - t0.
template <class S>
struct KnotCorrection {
  S t0 = 0;
  Vec3<S> A{}, B{}, C{};
};

/// log(q^* r) for unit-or-not q and unit r: the body rotation vector from q's rotation to
/// r's, through the shorter way (q and -q are the same rotation).
template <class S>
Vec3<S> relative_rotation_vector(const Quat<S>& q, const Quat<S>& r) noexcept {
  const Quat<S> a = q.normalised();
  // a^* r = (a.w r.w + u.v, a.w v - r.w u - u x v) with a = (a.w, u), r = (r.w, v).
  const Vec3<S> u{a.x, a.y, a.z}, v{r.x, r.y, r.z};
  S w = a.w * r.w + dot(u, v);
  Vec3<S> e = a.w * v - r.w * u - cross(u, v);
  if (w < 0) {
    w = -w;
    e = -e;
  }
  const S n = norm(e);
  return n > 0 ? (S(2) * std::atan2(n, w) / n) * e : Vec3<S>{};
}

/// The correction on [t0, t0 + h] that takes the integrated end state `end` (at t0 + h) to the
/// attitude of the unit quaternion `R` (the next segment's start quaternion, so that the two
/// meet where both are evaluated) and the rates V, dV (the next knot's, or the end
/// condition's: pass end.V or end.dV for a rate that is free there).
template <class S>
KnotCorrection<S> fit_knot_correction(S t0, S h, const FlowPoint<S>& end, const Quat<S>& R,
                                      const Vec3<S>& V, const Vec3<S>& dV) {
  // The end values of delta, h delta' and h^2 delta'' (first-order formulas of the file comment).
  const Vec3<S> E0 = relative_rotation_vector(end.q, R);
  const Vec3<S> E1 = h * (V - end.V - cross(end.V, E0));
  const Vec3<S> E2 = h * h * (dV - end.dV - cross(end.dV, E0)) - h * cross(end.V, E1);
  // p(s) = s^4 (a + s (b + s c)) with p(1) = E0, p'(1) = E1, p''(1) = E2 (s = u / h).
  const Vec3<S> a = S(15) * E0 - S(5) * E1 + S(0.5) * E2;
  const Vec3<S> b = S(-24) * E0 + S(9) * E1 - E2;
  const Vec3<S> c = S(10) * E0 - S(4) * E1 + S(0.5) * E2;
  const S h2 = h * h, h4 = h2 * h2;
  return KnotCorrection<S>{t0, a / h4, b / (h4 * h), c / (h4 * h2)};
}

/// The lowest order a corrected step needs: delta's degree.
inline constexpr std::uint32_t kKnotCorrectionOrder = 6;

/// Adds the correction k to the polynomials of the step `rec` (coefficients c[0..order], order
/// >= kKnotCorrectionOrder), in place: with delta(t0 + w) = sum_m D_m w^m (m <= 6) about the
/// step's start, V gains V~ x delta + delta' and q gains q~ (0, delta / 2) (x~ exp(hat(delta))
/// to first order; normalised where evaluated), both truncated at the step's order.
///
/// Of the products v_j x D_m and q_j (0, D_m / 2) only the leading j are formed, as many as
/// rounding can see. Over the step (0 <= w <= L) the terms left out for one m are bounded in
/// the max norm by 2 T_j d_m for V (|a x b| <= 2 |a| |b| componentwise) and by 3/2 Q_j d_m for q
/// (each component of q (0, d) is a sum of three products), where d_m = |D_m| L^m and T_j, Q_j
/// are the suffix sums of the series' terms, T_j = sum_{i >= j} |v_i| L^i, Q_j likewise with
/// |q_i|. Stopping each m at the first j with 2 T_j d_m <= eps / 56 V_scale (V_scale the
/// largest |v_i| L^i) and 3/2 Q_j d_m <= eps / 56 therefore leaves out, summed over the seven
/// m, at most eps / 8 of V's scale and eps / 8 absolute of the unit quaternion: below half an
/// ulp of either. The correction is of the size of the solver's residual, so only the first
/// few j pass, and an m with d_m = 0 (m < 4 on a segment's first step) forms none. Only the
/// coefficients the correction reaches are written.
template <class S>
void fold_knot_correction(const KnotCorrection<S>& k, const StepRecord<S>& rec,
                          Coef<S>* c) noexcept {
  constexpr std::size_t kTerms = kKnotCorrectionOrder + 1;
  const S u = rec.t0 - k.t0, L = rec.length;
  // D_m = sum_{n >= m} binom(n, m) P_n u^(n - m) for delta = P_4 u^4 + P_5 u^5 + P_6 u^6.
  const S u2 = u * u;
  std::array<Vec3<S>, kTerms> D;
  D[0] = (u2 * u2) * (k.A + u * (k.B + u * k.C));
  D[1] = (u2 * u) * (S(4) * k.A + u * (S(5) * k.B + S(6) * u * k.C));
  D[2] = u2 * (S(6) * k.A + u * (S(10) * k.B + S(15) * u * k.C));
  D[3] = u * (S(4) * k.A + u * (S(10) * k.B + S(20) * u * k.C));
  D[4] = k.A + u * (S(5) * k.B + S(15) * u * k.C);
  D[5] = k.B + S(6) * u * k.C;
  D[6] = k.C;
  const std::size_t p = rec.order;
  // Suffix sums T_j, Q_j (tail_v, tail_q) and V's scale.
  std::array<S, kTaylorMaxOrder + 2> tail_v, tail_q;
  S scale_v = 0;
  {
    std::array<S, kTaylorMaxOrder + 1> Lj;
    Lj[0] = 1;
    for (std::size_t j = 1; j <= p; ++j)
      Lj[j] = Lj[j - 1] * L;
    tail_v[p + 1] = 0;
    tail_q[p + 1] = 0;
    for (std::size_t j = p + 1; j-- > 0;) {
      const Quat<S>& q = c[j].q;
      const S mq =
          std::max(std::max(std::abs(q.w), std::abs(q.x)), std::max(std::abs(q.y), std::abs(q.z)));
      const S tv = max_abs(c[j].v) * Lj[j];
      scale_v = std::max(scale_v, tv);
      tail_v[j] = tail_v[j + 1] + tv;
      tail_q[j] = tail_q[j + 1] + mq * Lj[j];
    }
  }
  constexpr S kBudget = std::numeric_limits<S>::epsilon() / S(8 * kTerms);
  const S floor_v = kBudget * scale_v / S(2), floor_q = kBudget / S(1.5);
  std::array<Vec3<S>, kTaylorMaxOrder + 1> dv{};
  std::array<Quat<S>, kTaylorMaxOrder + 1> dq;
  dq.fill(Quat<S>{0, 0, 0, 0});
  for (std::size_t n = 0; n < kKnotCorrectionOrder; ++n)
    dv[n] = static_cast<S>(n + 1) * D[n + 1];  // delta'
  std::size_t top = kKnotCorrectionOrder;      // the coefficients the correction reaches
  S Lm = 1;
  for (std::size_t m = 0; m < kTerms; ++m, Lm *= L) {
    const S dm = max_abs(D[m]) * Lm;
    const Vec3<S> half = S(0.5) * D[m];
    std::size_t j = 0;
    for (; j + m <= p; ++j) {
      const bool need_v = tail_v[j] * dm > floor_v, need_q = tail_q[j] * dm > floor_q;
      if (!need_v && !need_q) break;
      if (need_v) dv[j + m] += cross(c[j].v, D[m]);
      if (need_q) {
        const Quat<S> r = c[j].q.times_pure(half);
        Quat<S>& d = dq[j + m];
        d = Quat<S>{d.w + r.w, d.x + r.x, d.y + r.y, d.z + r.z};
      }
    }
    top = std::max(top, j + m);
  }
  for (std::size_t n = 0; n < top; ++n) {
    c[n].v += dv[n];
    c[n].q =
        Quat<S>{c[n].q.w + dq[n].w, c[n].q.x + dq[n].x, c[n].q.y + dq[n].y, c[n].q.z + dq[n].z};
  }
}

}  // namespace rcubic::detail
