#pragma once
/// @file spline/detail/taylor_series.hpp
/// The flow of one Riemannian cubic segment and its exact linearisation, by a Taylor series
/// method: what the multiple shooting of `rcubic/spline.hpp` needs.
///
/// State: V, V', V'' (eq. 3) and the attitude as a unit quaternion q, scalar first, with
/// x' = x hat(V)  <=>  q' = q (0, V) / 2. Both right-hand sides are polynomial in the state, so
/// the Taylor coefficients at a point follow from Cauchy products, exactly and without stage
/// evaluations (Jorba and Zou's method). With V(t0 + s) = sum v_k s^k, q = sum q_k s^k:
///
///   (m+1)(m+2)(m+3) v_{m+3} = sum_{j=0}^{m} (j+1)(j+2) v_{j+2} x v_{m-j}          (eq. 3)
///   2 k q_k = sum_{j=0}^{k-1} q_j (0, v_{k-1-j})
///
/// The variation Y = dV of eq. (3) obeys eq. (4) with n = 1, Y''' + ad(V) Y'' - ad(V'') Y = 0,
/// i.e. Y''' = Y'' x V + V'' x Y; the attitude variation eta, defined by x_eps = x exp(eps
/// hat(eta)), obeys eta' = Y - V x eta (differentiate x_eps^{-1} x_eps' at eps = 0). Their
/// coefficients, for each of the 9 columns of the Jacobian with respect to (V, V', V'') at the
/// segment start, are
///
///   (m+1)(m+2)(m+3) y_{m+3} = sum_j (j+1)(j+2) (y_{j+2} x v_{m-j} + v_{j+2} x y_{m-j})
///   k eta_k = y_{k-1} - sum_{j=0}^{k-1} v_j x eta_{k-1-j}.
///
/// Why a Taylor method (docs/architecture.md): high order at the cost of O(order^2) cross
/// products, a step size and order chosen from the coefficients themselves, and the dense
/// output needed by spline evaluation for free (the step's polynomials are the solution).
/// The attitude polynomial is normalised wherever it is evaluated, so every x returned is in
/// SO(3) to rounding; the truncation error it carries is that of the series (below
/// `kTaylorTolerance`).
///
/// This file: the step workspace, the error measure and the coefficients of one step.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

#include "../../quaternion.hpp"
#include "../../so3.hpp"
#include "../../vec3.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

template <class S>
using Quat = Quaternion<S>;

template <class S>
Quat<S> quat_of(const SO3<S>& r) noexcept {
  return r.unit_quaternion();
}

/// The rotation of q / |q| (q nonzero). The matrix is orthonormal to rounding.
template <class S>
SO3<S> rotation_of(const Quat<S>& q) noexcept {
  return SO3<S>::from_quaternion_unchecked(q);
}

/// The workspace of one step: V(t0 + s) = sum_k v[k] s^k and q(t0 + s) = sum_k q[k] s^k,
/// k = 0..order, for 0 <= s <= length. q[0] is a unit quaternion. `jacobian_order` <= order is
/// where segment_jacobian truncates the variational series.
template <class S>
struct TaylorStep {
  S t0 = 0;
  S length = 0;
  int order = 0;
  int jacobian_order = 0;
  S scale = 0;  ///< the residual's time scale H of term_error_sq (0: the step's own length)
  std::array<Vec3<S>, kTaylorMaxOrder + 1> v;
  std::array<Quat<S>, kTaylorMaxOrder + 1> q;
};

/// The square of the error measure of term k over a step of length s, given s^k:
/// max(k |v_k| s^{k-1} H^2, |q_k| s^k), H = st.scale (the step's own length s if 0). The
/// first is term k's error in V', k v_k s^{k-1}, in the units of the spline's residual, which
/// scales V' mismatches by the square of the knot's time scale (the V term, |v_k| s^k H, is
/// never larger, as s <= H); the second is the attitude term, in radians. In the exact pass
/// (FlowAccuracy::exact) shoot passes H = max(h, hbar) for a segment of length h ending at a
/// knot of time scale hbar; the looser passes take H = s. (Squares, so that choosing a step
/// takes no square roots.) It bounds each step's error, not their sum over a segment's steps:
/// how close the exact residual is to the true one is measured (tests/test_spline.cpp and
/// BM_spline_exact_residual, against long double), not proved.
///
/// Why H: with H = s, max(k |v_k| s^{k+1}, |q_k| s^k) as before, a segment of length h cut
/// into steps of s carried (h/s)^2 times the tolerance into the residual, and over its steps.
/// On the hard irregular walks (speed ratio 10, segments of up to hundreds of steps) the
/// double exact pass with H = s understates the true residual (a long double re-integration
/// of the knot data) by more than the default tolerance; with H the two agree to about the
/// rounding floor (BM_spline_exact_residual, docs/benchmarks.md). The looser passes keep
/// H = s: they only steer Newton, whose stopping test is the exact pass, and H there costs
/// build time without changing the iteration (docs/benchmarks.md).
///
/// `weight` is H^2 / s (exactly s without a scale; term_weight), the same for every k of a step.
template <class S>
S term_error_sq(const TaylorStep<S>& st, int k, S weight, S s_to_k) noexcept {
  const auto uk = static_cast<std::size_t>(k);
  const Quat<S>& q = st.q[uk];
  const S ks = static_cast<S>(k) * weight;  // k H^2 / s
  const S ev = ks * ks * squared_norm(st.v[uk]);
  const S eq = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return s_to_k * s_to_k * std::max(ev, eq);
}

/// term_error_sq's H^2 / s for steps of length s.
template <class S>
S term_weight(const TaylorStep<S>& st, S s) noexcept {
  return st.scale > 0 ? st.scale * (st.scale / s) : s;
}

/// The lowest order >= kTaylorMinOrder, and <= st.order, whose last two terms are below tol
/// over st.length (st.order if there is none).
template <class S>
int order_for(const TaylorStep<S>& st, S tol) noexcept {
  const S s = st.length, tol2 = tol * tol;
  S sk = 1;  // s^(k-1)
  for (int k = 1; k < kTaylorMinOrder; ++k)
    sk *= s;
  const S weight = term_weight(st, s);
  S prev = term_error_sq(st, kTaylorMinOrder - 1, weight, sk);
  for (int k = kTaylorMinOrder; k <= st.order; ++k) {
    sk *= s;
    const S err = term_error_sq(st, k, weight, sk);
    if (prev <= tol2 && err <= tol2) return k;
    prev = err;
  }
  return st.order;
}

/// Coefficients at the data (V, V', V'', q0) up to the order the step needs, and the step's
/// length (<= max_length): the step stops at the first order whose last two terms are below
/// kTaylorTolerance over max_length; otherwise it takes kTaylorMaxOrder and the length at
/// which the last two terms reach the tolerance.
/// @return false if a coefficient is not finite.
template <class S>
bool taylor_coefficients(const Vec3<S>& V, const Vec3<S>& dV, const Vec3<S>& ddV, const Quat<S>& q0,
                         S max_length, TaylorStep<S>& out,
                         std::type_identity_t<S> tol = kTaylorTolerance<S>) noexcept {
  auto& v = out.v;
  auto& q = out.q;
  v[0] = V;
  v[1] = dV;
  v[2] = S(0.5) * ddV;
  q[0] = q0;
  // The attitude's Cauchy product in structure-of-arrays form, two terms at a time (see
  // below): qc[c][j] is component c (w, x, y, z) of q_j, and vr[c][kTaylorMaxOrder - 1 - i]
  // component c of v_i (reversed, so that v_{k-1-j} runs forward with j). The slots past the last
  // computed term are zero, so a pair may read one term past the sum's end.
  constexpr std::size_t kP = kTaylorMaxOrder;
  std::array<std::array<S, kP + 2>, 4> qc{};
  std::array<std::array<S, kP + 2>, 3> vr{};
  qc[0][0] = q0.w;
  qc[1][0] = q0.x;
  qc[2][0] = q0.y;
  qc[3][0] = q0.z;
  auto reverse_v = [&](std::size_t i) {
    for (std::size_t c = 0; c < 3; ++c)
      vr[c][kP - 1 - i] = v[i][c];
  };
  reverse_v(0);
  reverse_v(1);
  reverse_v(2);
  out.length = max_length;
  S prev_err = 0;
  const S weight = term_weight(out, max_length);
  S Lk = 1;  // max_length^k
  for (int k = 1; k <= kTaylorMaxOrder; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (k >= 3) {
      // eq. (3), m = k - 3: sum_{a+b=m+2, a>=2} a (a-1) v_a x v_b. The terms (a, b) and
      // (b, a) pair up (v_b x v_a = -v_a x v_b), so it is the sum over a > b of
      // (a (a-1) - b (b-1)) v_a x v_b: half the cross products.
      const int m = k - 3;
      Vec3<S> acc{};
      for (int a = m + 2; 2 * a > m + 2; --a) {
        const int b = m + 2 - a;
        acc += static_cast<S>(a * (a - 1) - b * (b - 1)) *
               cross(v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)]);
      }
      v[uk] = acc / static_cast<S>((m + 1) * (m + 2) * (m + 3));
      if (uk < kP) reverse_v(uk);
    }
    // 2 k q_k = sum_{j<k} q_j (0, v_{k-1-j}), with q_j = (w, x, y, z) and v = (a, b, c):
    // q (0, v) = (-(x a + y b + z c), w a + y c - z b, w b + z a - x c, w c + x b - y a).
    // Two partial sums (even and odd j) in the lanes of an Eigen 2-array, so that the
    // products are SIMD on SSE2 already (the attitude is the larger part of the recursion: k
    // products at order k against about k/2 cross products for eq. 3).
    using Pair = Eigen::Array<S, 2, 1>;
    using PairAt = Eigen::Map<const Pair>;
    const S* u0 = vr[0].data() + (kP - uk);  // u0[j] = component 0 of v_{k-1-j}
    const S* u1 = vr[1].data() + (kP - uk);
    const S* u2 = vr[2].data() + (kP - uk);
    Pair aw = Pair::Zero(), ax = Pair::Zero(), ay = Pair::Zero(), az = Pair::Zero();
    for (std::size_t j = 0; j < uk; j += 2) {
      const Pair w = PairAt(&qc[0][j]), x = PairAt(&qc[1][j]), y = PairAt(&qc[2][j]),
                 z = PairAt(&qc[3][j]);
      const Pair a = PairAt(u0 + j), b = PairAt(u1 + j), c = PairAt(u2 + j);
      aw -= x * a + y * b + z * c;
      ax += w * a + (y * c - z * b);
      ay += w * b + (z * a - x * c);
      az += w * c + (x * b - y * a);
    }
    const S f = S(1) / (S(2) * k);
    q[uk] =
        Quat<S>{(aw[0] + aw[1]) * f, (ax[0] + ax[1]) * f, (ay[0] + ay[1]) * f, (az[0] + az[1]) * f};
    qc[0][uk] = q[uk].w;
    qc[1][uk] = q[uk].x;
    qc[2][uk] = q[uk].y;
    qc[3][uk] = q[uk].z;
    if (!isfinite(v[uk]) || !std::isfinite(q[uk].w + q[uk].x + q[uk].y + q[uk].z)) return false;
    out.order = k;
    Lk *= max_length;
    const S err = term_error_sq(out, k, weight, Lk);
    if (k >= kTaylorMinOrder && err <= tol * tol && prev_err <= tol * tol) return true;
    prev_err = err;
  }
  const int p = kTaylorMaxOrder;
  S s = max_length;
  for (int k = p - 1; k <= p; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    // term_error_sq's V' term k |v_k| H^2 s^(k-1) (H = s without a scale) = tol, solved for s.
    const bool scaled = out.scale > 0;
    const S nv = static_cast<S>(k) * norm(v[uk]) * (scaled ? out.scale * out.scale : S(1));
    if (nv > 0) s = std::min(s, std::pow(tol / nv, S(1) / (scaled ? k - 1 : k + 1)));
    const S nq = q[uk].norm();
    if (nq > 0) s = std::min(s, std::pow(tol / nq, S(1) / k));
  }
  out.length = s;
  return s > 0 && std::isfinite(s);
}

}  // namespace rcubic::detail
