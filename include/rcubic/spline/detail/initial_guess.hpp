#pragma once
/// @file spline/detail/initial_guess.hpp
/// The spline solver's initial guess: the knot data of the C^2 rotation-vector spline, which is
/// within O(angle^2) relative of the Riemannian cubic spline (its J within 5e-5 at 0.5 rad per
/// interval), against first order for the flat start (`flat_initial_guess`, flat_model.hpp).
///
/// On [t_k, t_{k+1}], x(t) = R_k exp(Theta_k(s)), s = t - t_k, with Theta_k the cubic in the
/// rotation vector with Theta_k(0) = 0, Theta_k(h_k) = theta_k = log(R_k^T R_{k+1}) (the
/// principal chord, the same as the flat start's, so the start is on the branch the solver
/// documents), Theta_k'(0) = w_k and Theta_k'(h_k) = u_k = J_r^{-1}(theta_k) w_{k+1}, w_j the
/// body angular velocity at knot j. With
///   V = J_r(Theta) Theta',  V' = J_r(Theta) Theta'' + N(Theta, Theta'),
///   N(T, T') = (d/dt J_r(T)) T' = (T.T') (k1 T x T' + k2 T x (T x T')) + k3 T' x (T x T'),
/// k1 = -a'(th)/th, k2 = b'(th)/th, k3 = b for J_r = I - a hat(T) + b hat(T)^2 (so3_jacobians.hpp),
/// V' continuous at interior knots reads
///   (2/h_{j-1}) J_r(theta_{j-1}) w_{j-1} + 4 (1/h_{j-1} + 1/h_j) w_j + (2/h_j) J_r^{-1}(theta_j)
///   w_{j+1}
///     = 6 theta_{j-1}/h_{j-1}^2 + 6 theta_j/h_j^2 - N(theta_{j-1}, u_{j-1}),
/// with natural ends V'(t_0) = 0: (4 w_0 + 2 u_0)/h_0 = 6 theta_0/h_0^2, V'(t_n) = 0:
/// (2/h) J_r(theta) w_{n-1} + 4 w_n / h = 6 theta/h^2 - N(theta, u), and clamped ends w = V.
/// N depends on the unknowns: the block tridiagonal system is solved with N from the previous
/// iterate, from N = 0 (each pass is O(n) 3 x 3 work; the iteration contracts by O(angle^2)).
///
/// The knot data of segment k follow from Theta_k = w_k s + c2 s^2 + c3 s^3 at s = 0, where
/// J_r = I - hat(Theta)/2 + O(Theta^2):  V = w_k, V' = 2 c2, V'' = 6 c3 - w_k x c2.

#include <cmath>
#include <cstddef>
#include <vector>

#include "../../mat3.hpp"
#include "../../so3_jacobians.hpp"
#include "../../vec3.hpp"
#include "flat_model.hpp"
#include "newton_system.hpp"
#include "problem.hpp"
#include "shot.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// N(T, T') = (d/dt J_r(T)) T' (the header comment), with the series of k1, k2, k3 in
/// x = |T|^2 below |T| = 0.5, where the closed forms lose up to eps / |T|^5.
template <class S>
Vec3<S> right_jacobian_rate_term(const Vec3<S>& T, const Vec3<S>& dT) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S x = squared_norm(T);
  S k1 = 0, k2 = 0, k3 = 0;
  if (x < S(0.25)) {
    // k3 = sum_m (-1)^m x^m / (2m+3)!, k1 = sum_i 2 (i+1) t_i and k2 = -sum_i 2 (i+1) t_i / (2i+5)
    // with t_i = (-1)^i x^i / (2i+4)!: each term from the last (a running factorial); 12
    // terms leave below 1e-24.
    S t3 = S(1) / 6, t = S(1) / 24;  // the m = 0 and i = 0 terms
    for (int i = 0; i < 12; ++i) {
      const S twice = S(2 * (i + 1));
      k3 += t3;
      k1 += twice * t;
      k2 -= twice * t / S(2 * i + 5);
      t3 *= -x / S((2 * i + 4) * (2 * i + 5));
      t *= -x / S((2 * i + 5) * (2 * i + 6));
    }
  } else {
    const S th = sqrt(x), c = cos(th), s = sin(th);
    k1 = (2 * (1 - c) - th * s) / (x * x);
    k2 = (-2 * th + 3 * s - th * c) / (x * x * th);
    k3 = (th - s) / (x * th);
  }
  const Vec3<S> cp = cross(T, dT);
  return dot(T, dT) * (k1 * cp + k2 * cross(T, cp)) + k3 * cross(dT, cp);
}

/// a^{-1} by the adjugate (a nonsingular; the blocks here are diagonally dominant).
template <class S>
Mat3<S> inverse_of(const Mat3<S>& a) noexcept {
  const Vec3<S> r0 = a.row(0), r1 = a.row(1), r2 = a.row(2);
  const S inv_det = S(1) / dot(r0, cross(r1, r2));
  Mat3<S> out = Mat3<S>::from_columns(cross(r1, r2), cross(r2, r0), cross(r0, r1));
  out *= inv_det;
  return out;
}

/// The knot data of the C^2 rotation-vector spline through pb's keyframes (header comment),
/// its nonlinear term N iterated `passes` times from N = 0 (1 solves the system with N = 0).
/// Natural and clamped ends.
template <class S>
std::vector<KnotData<S>> rotvec_initial_guess(const ShootingProblem<S>& pb, int passes = 2) {
  const std::size_t n = pb.segments();
  const std::vector<Vec3<S>>& theta = pb.theta;
  std::vector<Mat3<S>> Jr(n), Jr_inv(n);
  for (std::size_t k = 0; k < n; ++k) {
    Jr[k] = right_jacobian(theta[k]);
    Jr_inv[k] = inverse_right_jacobian(theta[k]);
  }
  const Mat3<S> I = Mat3<S>::identity();
  std::vector<Vec3<S>> w(n + 1), N(n), rhs(n + 1);
  std::vector<Mat3<S>> D(n + 1), X(n + 1);  // block LU: D'_j and X_j = D'_j^{-1} U_j
  // Block rows L_j w_{j-1} + D_j w_j + U_j w_{j+1} = r_j; the matrices do not depend on N, so
  // they are factorised once and each pass is one forward and one back substitution.
  auto L = [&](std::size_t j) {
    return j == n && pb.end.is_clamped() ? Mat3<S>{} : (S(2) / pb.h[j - 1]) * Jr[j - 1];
  };
  for (std::size_t j = 0; j <= n; ++j) {
    Mat3<S> d{}, u{};
    if ((j == 0 && pb.start.is_clamped()) || (j == n && pb.end.is_clamped())) {
      d = I;
    } else {
      const S a = j > 0 ? S(4) / pb.h[j - 1] : S(0), b = j < n ? S(4) / pb.h[j] : S(0);
      d = (a + b) * I;
      if (j < n) u = (S(2) / pb.h[j]) * Jr_inv[j];
    }
    if (j > 0) d -= L(j) * X[j - 1];
    D[j] = inverse_of(d);
    X[j] = D[j] * u;
  }
  for (int pass = 0; pass < passes; ++pass) {
    for (std::size_t j = 0; j <= n; ++j) {
      Vec3<S> r{};
      if (j == 0 && pb.start.is_clamped()) {
        r = pb.start.V;
      } else if (j == n && pb.end.is_clamped()) {
        r = pb.end.V;
      } else {
        if (j > 0) r += (S(6) / (pb.h[j - 1] * pb.h[j - 1])) * theta[j - 1] - N[j - 1];
        if (j < n) r += (S(6) / (pb.h[j] * pb.h[j])) * theta[j];
      }
      if (j > 0) r -= L(j) * rhs[j - 1];
      rhs[j] = D[j] * r;
    }
    w[n] = rhs[n];
    for (std::size_t j = n; j-- > 0;)
      w[j] = rhs[j] - X[j] * w[j + 1];
    for (std::size_t k = 0; k < n; ++k)
      N[k] = right_jacobian_rate_term(theta[k], Jr_inv[k] * w[k + 1]);
  }
  std::vector<KnotData<S>> z(n);
  for (std::size_t k = 0; k < n; ++k) {
    const S h = pb.h[k];
    const Vec3<S> u = Jr_inv[k] * w[k + 1];
    const Vec3<S> c2 = (S(3) * theta[k] - S(2) * h * w[k] - h * u) / (h * h);
    const Vec3<S> c3 = (S(-2) * theta[k] + h * w[k] + h * u) / (h * h * h);
    z[k] = KnotData<S>{w[k], S(2) * c2, S(6) * c3 - cross(w[k], c2)};
  }
  return z;
}

/// One step of the flat model (flat_model_step, flat_model.hpp) on the residual of z integrated
/// at kRefineFlowTolerance: it contracts the rotation-vector start's residual by about 4 on
/// 0.5 rad walks (0.055 to 0.013), so that the chord iteration from there contracts faster
/// and needs one step fewer (docs/benchmarks.md). The model ignores the rotation coupling, so
/// it is no Newton step. It is taken only where the residual is at most kRefineMaxResidual and
/// above 3 times the pass's flow tolerance, so that a start already at the solution
/// (keyframes on one geodesic at constant speed, whose residual is only the truncation
/// error) stays exact. (The truncation error of that residual was 0.007-2 times the flow
/// tolerance on the benchmarks' 0.1-1 rad walks, the smaller the smaller the angles.) z is
/// left alone if the pass fails. `threads` as for shoot (SplineOptions::threads).
template <class S>
void refine_initial_guess(const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                          int threads = 1) {
  Shot<S> shot;
  FlowAccuracy<S> accuracy;
  accuracy.taylor = kRefineFlowTolerance<S>;
  shoot(pb, std::span<const KnotData<S>>(z), shot, static_cast<NewtonSystem<S>*>(nullptr), nullptr,
        accuracy, threads);
  if (!shot.ok || !(shot.max_residual > S(3) * kRefineFlowTolerance<S>) ||
      !(shot.max_residual <= kRefineMaxResidual<S>))
    return;
  const std::size_t n = pb.segments();
  std::vector<Vec3<S>> V_end(n), dV_end(n);
  for (std::size_t k = 0; k < n; ++k) {
    V_end[k] = shot.ends[k].V;
    dV_end[k] = shot.ends[k].dV;
  }
  flat_model_step<S>(pb, z, shot.rho, V_end, dV_end);
}

/// The start of the direct solve: the rotation-vector spline if every chord is at most
/// kRotvecStartMaxAngle, else the flat spline. Why the bound: both starts use the principal
/// chords, and up to 1 rad per interval Newton from either lands on the same spline on every
/// set tested (tests/test_spline_warm_start.cpp), but on one of the 1.5 rad hard families
/// (irregular_walk(1.5, 3, 4)) Newton from the rotation-vector start converged to another
/// critical point of J than from the flat start; the flat start keeps the branch documented
/// in spline.hpp (continued from the flat spline) where the chords are large. Periodic ends
/// take the flat start too: rotvec_initial_guess solves the open (natural or clamped) system, and
/// only flat_initial_guess has the cyclic one.
template <class S>
std::vector<KnotData<S>> initial_guess(const ShootingProblem<S>& pb, int threads = 1) {
  using std::sqrt;
  if (pb.periodic()) return flat_initial_guess(pb);
  for (std::size_t k = 0; k < pb.segments(); ++k) {
    if (!(sqrt(squared_norm(pb.theta[k])) <= S(kRotvecStartMaxAngle)))
      return flat_initial_guess(pb);
  }
  std::vector<KnotData<S>> z = rotvec_initial_guess(pb);
  refine_initial_guess(pb, z, threads);
  return z;
}

}  // namespace rcubic::detail
