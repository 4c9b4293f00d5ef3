#pragma once
/// @file approx/detail/approx_batch.hpp
/// Batch evaluation of V^2 and x^ (NearlyGeodesic::V2_batch, x_batch): blocks of kLanes times
/// are evaluated in loops over lanes whose bodies are straight-line code on scalars, so that
/// the compiler vectorises across t (with -O3 -march=native: AVX2 / AVX-512 here). The
/// formulas are exactly those of approx.hpp (docs/approximants.md); the two Phi branches
/// (series below |u| = 2, forward recurrence above) are both computed and selected per lane,
/// and sincos is the branch-free kernel of fast_sincos.hpp. x_batch vectorises only with
/// -fno-math-errno (GCC 12 keeps std::sqrt scalar while it may have to set errno; rcubic never
/// reads errno); without it the results are the same, just not vectorised. Lanes with a non-finite
/// t, outside the kernel's range, or with an undefined frame are flagged and recomputed by the
/// scalar path, which returns the same value or throws the documented error.

#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "../../math/fast_sincos.hpp"
#include "phi_functions.hpp"

namespace rcubic::detail {

/// Phi_0..Phi_K at tau (one lane): the scalar phi_table without its branch.
template <int K>
[[gnu::always_inline]] inline void phi_lane(double tau, double d, std::array<double, 6>& re,
                                            std::array<double, 6>& im) noexcept {
  const double u = d * tau;
  double sh = 0, ch = 0;
  sincos_kernel(0.5 * u, sh, ch);
  re[0] = (ch - sh) * (ch + sh);
  im[0] = -(2.0 * sh * ch);
  std::array<double, 6> pf{};  // tau^k / k!
  pf[0] = 1.0;
  pf[1] = tau;
  pf[2] = pf[1] * tau * 0.5;
  pf[3] = pf[2] * tau * (1.0 / 3.0);
  pf[4] = pf[3] * tau * 0.25;
  pf[5] = pf[4] * tau * 0.2;
  // forward: Phi_1 = e^{-iu/2} 2 sin(u/2) / d, Phi_{k+1} = i (Phi_k - tau^k/k!) / d.
  // Everything below is written out (no loops, no short-circuit conditions): any remaining
  // control flow would stop the caller's lane loop from vectorising.
  const double inv_d = 1.0 / d;
  std::array<double, 6> fre{}, fim{};
  fre[1] = (2.0 * sh * inv_d) * ch;
  fim[1] = -((2.0 * sh * inv_d) * sh);
  fre[2] = inv_d * (-fim[1]);
  fim[2] = inv_d * (fre[1] - pf[1]);
  fre[3] = inv_d * (-fim[2]);
  fim[3] = inv_d * (fre[2] - pf[2]);
  if constexpr (K == 5) {
    fre[4] = inv_d * (-fim[3]);
    fim[4] = inv_d * (fre[3] - pf[3]);
    fre[5] = inv_d * (-fim[4]);
    fim[5] = inv_d * (fre[4] - pf[4]);
  }
  // series for phi_5, then downward: Phi_k = tau^k/k! - i d Phi_{k+1}
  constexpr const auto& c = kPhiSeriesCoefficients<double>;
  const double w = -(u * u);
  std::array<double, 6> sre{}, sim{};
  sre[5] = pf[5] * 120.0 * polynomial(c.even, w);
  sim[5] = pf[5] * 120.0 * (-u * polynomial(c.odd, w));
  sre[4] = pf[4] - d * (-sim[5]);
  sim[4] = -(d * sre[5]);
  sre[3] = pf[3] - d * (-sim[4]);
  sim[3] = -(d * sre[4]);
  sre[2] = pf[2] - d * (-sim[3]);
  sim[2] = -(d * sre[3]);
  sre[1] = pf[1] - d * (-sim[2]);
  sim[1] = -(d * sre[2]);
  const bool forward = std::abs(u) >= kPhiSeriesSwitch<double>;
  re[1] = forward ? fre[1] : sre[1];
  im[1] = forward ? fim[1] : sim[1];
  re[2] = forward ? fre[2] : sre[2];
  im[2] = forward ? fim[2] : sim[2];
  re[3] = forward ? fre[3] : sre[3];
  im[3] = forward ? fim[3] : sim[3];
  if constexpr (K == 5) {
    re[4] = forward ? fre[4] : sre[4];
    im[4] = forward ? fim[4] : sim[4];
    re[5] = forward ? fre[5] : sre[5];
    im[5] = forward ? fim[5] : sim[5];
  }
}

}  // namespace rcubic::detail

namespace rcubic::detail {

/// The batch kernels of NearlyGeodesic<double> (a friend: they read its constants).
template <class S>
struct NearlyGeodesicBatch {
  using NG = NearlyGeodesic<S>;
  using C = Complex<S>;

  /// V^2 at tau for one lane (Theorem 3), as in NearlyGeodesic::jet<2, 1>.
  [[gnu::always_inline]] static inline Vec3<S> v2_lane(const NG& g, S tau) noexcept {
    std::array<S, 6> re{}, im{};
    phi_lane<5>(tau, g.d_, re, im);
    const auto P = [&](int k) {
      return C{re[static_cast<std::size_t>(k)], im[static_cast<std::size_t>(k)]};
    };
    const S q = g.c0_ + tau * (g.c1_ + tau * g.c2_);
    const S dq = g.c1_ + S(2) * g.c2_ * tau;
    const S Q0 = tau * (g.c0_ + tau * (g.c1_half_ + tau * g.c2_third_));
    const C y0ty1 = g.y0_ + tau * g.y1_;
    const C z = y0ty1 + P(2) * g.y2_;
    // f2 = f2^{(3-3)}, v2 = v2^{(2-2)} (approx.hpp, f2 and v2 with m = 3 and m = 2)
    const C a = y0ty1 * conj(P(3)) - S(3) * (g.y1_ * conj(P(4)));
    const S f2 =
        S(2) * (conj(g.y2_) * a).im - S(2) * g.y2_norm2_ * (tau * P(4).im - S(4) * P(5).im);
    const C poly = g.y0_ * P(3) + g.y1_ * P(4) + g.y2_ * (tau * P(4) - S(4) * P(5));
    const C sum =
        Q0 * P(2) - (S(2) * q) * P(3) + (S(3) * dq) * P(4) - (S(4) * (S(2) * g.c2_)) * P(5);
    const C v2 = S(4) * g.c2_ * times_i(poly) - S(2) * times_i(g.y2_ * sum);
    const S f = q + S(0.5) * f2;
    const C v = z + S(0.5) * v2;
    return g.D_ + (f * g.F0_ + (v.re * g.F1_ + v.im * g.F2_));
  }

  /// Stage 1 of x^ for one lane: X1 = V^2'' and X2 = V^2''' at tau (as accelerations<false> in
  /// approx.hpp), and phi^. The stages are separate loops over lanes: each is then simple enough
  /// for the vectoriser (one fused loop is not).
  [[gnu::always_inline]] static inline void x_stage1(const NG& g, S tau, Vec3<S>& X1, Vec3<S>& X2,
                                                     S& ph) noexcept {
    std::array<S, 6> re{}, im{};
    phi_lane<3>(tau, g.d_, re, im);
    const C P0{re[0], im[0]}, P1{re[1], im[1]}, P2{re[2], im[2]}, P3{re[3], im[3]};
    const S q = g.c0_ + tau * (g.c1_ + tau * g.c2_);
    const S Q0 = tau * (g.c0_ + tau * (g.c1_half_ + tau * g.c2_third_));
    const C Ey2 = P0 * g.y2_;
    const C y0ty1 = g.y0_ + tau * g.y1_;
    const C z = y0ty1 + P2 * g.y2_;
    // Y2'' = (f2(1), v2(0)), Y2''' = (R_F0, R_perp - i d v2'')
    const C a = y0ty1 * conj(P1) - (g.y1_ * conj(P2));
    const S f2pp = S(2) * (conj(g.y2_) * a).im - S(2) * g.y2_norm2_ * (tau * P2.im - S(2) * P3.im);
    const C poly = g.y0_ * P1 + g.y1_ * P2 + g.y2_ * (tau * P2 - S(2) * P3);
    const C v2pp = S(4) * g.c2_ * times_i(poly) - S(2) * times_i(g.y2_ * (Q0 * P0));
    const C R_perp = S(4) * g.c2_ * times_i(z) - S(2) * q * times_i(Ey2);
    const C v2ppp = R_perp - g.d_ * times_i(v2pp);
    const S R_F0 = S(2) * (conj(Ey2) * z).im;
    const S f1 = S(2) * g.c2_ + S(0.5) * f2pp;
    const C v1 = Ey2 + S(0.5) * v2pp;
    const S f2 = S(0.5) * R_F0;
    const C v2 = (-g.d_) * times_i(Ey2) + S(0.5) * v2ppp;
    X1 = f1 * g.F0_ + (v1.re * g.F1_ + v1.im * g.F2_);
    X2 = f2 * g.F0_ + (v2.re * g.F1_ + v2.im * g.F2_);
    ph = g.phi_scale_ * (-g.y2_norm2_ * P2.im + (g.phi_k_ * P1).re);
  }

  /// Stage 2: the frame S(X1, X2) (frame.hpp, try_frame), R_phi S and x(t0) y^(t0)^T R_phi S
  /// as 9 row-major entries; ok = false when the lane must be redone by the scalar path.
  [[gnu::always_inline]] static inline void x_stage2(const NG& g, const Vec3<S>& X1,
                                                     const Vec3<S>& X2, S ph, std::array<S, 9>& out,
                                                     bool& ok) noexcept {
    // std::sqrt vectorises only where it need not set errno: compile with -fno-math-errno.
    const S n1sq = squared_norm(X1), n2sq = squared_norm(X2);
    const S n1 = std::sqrt(n1sq);
    const Vec3<S> W3 = (S(1) / n1) * X1;
    const Vec3<S> N1 = X2 - dot(X2, W3) * W3;
    // Always two Gram-Schmidt passes (try_frame takes the second only within 30 degrees): a
    // branch here would stop the vectoriser, and sending those lanes to the scalar path would
    // make batches of such data scalar.
    const Vec3<S> N = N1 - dot(N1, W3) * W3;
    const S nsq = squared_norm(N);
    constexpr S tol = frame_tolerance<S>();
    constexpr S lo = frame_min_square<S>(), hi = frame_max_square<S>();
    const S n = std::sqrt(nsq);
    const Vec3<S> W1 = (S(1) / n) * N;
    const Vec3<S> W2 = cross(W3, W1);
    S s = 0, c = 0;
    sincos_kernel(ph, s, c);
    // products of 0/1 doubles, not && (control flow) or & on bools (clang warns). Lanes that
    // try_frame scales (squares outside the normal range) or rejects go to the scalar path.
    ok = S(n1sq >= lo) * S(n1sq <= hi) * S(n2sq >= lo) * S(n2sq <= hi) * S(nsq > tol * tol * n2sq) *
             S(std::abs(ph) < kFastSincosLimit) !=
         S(0);
    const Vec3<S> r1 = c * W1 + s * W2;
    const Vec3<S> r2 = c * W2 - s * W1;
    // x(t0) y^(t0)^T times R_phi S, written out: loops here would stop the lane loop from
    // vectorising ("loop nest containing two or more consecutive inner loops").
    const auto& xo = g.x_offset_.matrix().m;
    out[0] = xo[0] * r1[0] + xo[1] * r2[0] + xo[2] * W3[0];
    out[1] = xo[0] * r1[1] + xo[1] * r2[1] + xo[2] * W3[1];
    out[2] = xo[0] * r1[2] + xo[1] * r2[2] + xo[2] * W3[2];
    out[3] = xo[3] * r1[0] + xo[4] * r2[0] + xo[5] * W3[0];
    out[4] = xo[3] * r1[1] + xo[4] * r2[1] + xo[5] * W3[1];
    out[5] = xo[3] * r1[2] + xo[4] * r2[2] + xo[5] * W3[2];
    out[6] = xo[6] * r1[0] + xo[7] * r2[0] + xo[8] * W3[0];
    out[7] = xo[6] * r1[1] + xo[7] * r2[1] + xo[8] * W3[1];
    out[8] = xo[6] * r1[2] + xo[7] * r2[2] + xo[8] * W3[2];
  }
};

}  // namespace rcubic::detail
