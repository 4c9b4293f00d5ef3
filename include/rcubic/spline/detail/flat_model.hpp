#pragma once
/// @file spline/detail/flat_model.hpp
/// The flat model of the shooting problem (the Euclidean limit of each segment's flow): its
/// Newton step, and the flat initial guess it gives from zero knot data.

#include <cstddef>
#include <span>
#include <vector>

#include "../../linalg/detail/cyclic_blocks.hpp"
#include "eigen_glue.hpp"
#include "problem.hpp"

namespace rcubic::detail {

/// The flat model of the shooting problem: each segment's flow replaced by that of the
/// Euclidean limit (V a quadratic in time, the attitude change its integral; no rotation
/// coupling), so that its Jacobian is M(h) (x) I_3 with M constant. One Newton step of that
/// model on the residual of knot data z (rho_k, e_k = V_k(t_{k+1}) - V_{k+1}, the V' jump f_j
/// = V'_{j-1}(t_j) - V'_j, the end conditions) is, with a_j the change of V_j (at t_n: of the
/// last segment's end velocity, e_{n-1} = 0 for open ends), the classical tridiagonal system
///   (2/h_{j-1}) a_{j-1} + 4 (1/h_{j-1} + 1/h_j) a_j + (2/h_j) a_{j+1}
///     = -f_j + 4 e_{j-1}/h_{j-1} - 6 rho_{j-1}/h_{j-1}^2 + 2 e_j/h_j - 6 rho_j/h_j^2,
/// natural ends (4 a_0 + 2 a_1)/h_0 = V'_0 + 2 e_0/h_0 - 6 rho_0/h_0^2 and
/// (2 a_{n-1} + 4 a_n)/h = -V'_{n-1}(t_n) - 6 rho_{n-1}/h^2, clamped ends a_0 = w0 - V_0 and
/// a_n = w1 - V_{n-1}(t_n); periodic ends the interior rows at every knot j = 0..n-1 across
/// the wrap (a_n = a_0, a cyclic system). Each segment's V', V'' then change by
///   b_k = -(4 a_k + 2 a_{k+1})/h + 2 e_k/h - 6 rho_k/h^2,
///   c_k = 12 rho_k/h^3 + 6 (a_k + a_{k+1} - e_k)/h^2,
/// the solution of h a + h^2 b/2 + h^3 c/6 = -rho_k (attitude) and a + h b + h^2 c/2 =
/// a_{k+1} - e_k (velocity). The system is diagonally dominant by a factor of 2 (no pivoting).
///
/// Two uses. The flat initial guess is this step from z = 0, whose residual is rho_k = -theta_k,
/// theta_k = log(R_k^T R_{k+1}) the principal chord (the right-hand sides become the classical
/// 6 theta/h^2 terms): the C^2 cubic spline of the flat limit in each knot's body coordinates,
/// exact for keyframes on one geodesic traversed at constant speed and first-order accurate
/// in the angle otherwise. And the refinement of the rotation-vector start (initial_guess.hpp):
/// one model step on its integrated residual contracts it by about 4 (0.5 rad walks).
/// `rho`, `V_end`, `dV_end`: per segment, the rotation residual and V, V' at its end.
template <class S>
void flat_model_step(const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                     std::span<const Vec3<S>> rho, std::span<const Vec3<S>> V_end,
                     std::span<const Vec3<S>> dV_end) {
  const std::size_t n = pb.segments();
  const bool periodic = pb.periodic();
  auto next = [&](std::size_t k) { return k + 1 < n ? k + 1 : 0; };
  std::vector<Vec3<S>> e(n);  // V jumps at the segment ends (0 at an open t_n)
  for (std::size_t k = 0; k < n; ++k)
    e[k] = k + 1 < n || periodic ? V_end[k] - z[next(k)].V : Vec3<S>{};
  // Rows l a_{j-1} + d a_j + u a_{j+1} = r_j: the interior row of knot j between segments
  // `left` and `right`.
  auto interior = [&](std::size_t left, std::size_t right, std::size_t j, S& l, S& d, S& u) {
    const S hl = pb.h[left], hr = pb.h[right];
    l = 2 / hl;
    d = 4 * (1 / hl + 1 / hr);
    u = 2 / hr;
    return Vec3<S>(z[j].dV - dV_end[left]) + (4 / hl) * e[left] - (6 / (hl * hl)) * rho[left] +
           (2 / hr) * e[right] - (6 / (hr * hr)) * rho[right];
  };
  std::vector<Vec3<S>> a(n + 1);
  if (periodic) {
    using Block = typename CyclicBlockTridiagonal<S>::Block;
    std::vector<Block> L(n), D(n), U(n);
    std::vector<typename CyclicBlockTridiagonal<S>::Vector> r(n);
    for (std::size_t j = 0; j < n; ++j) {
      S l, d, u;
      r[j] = to_e(interior(j == 0 ? n - 1 : j - 1, j, j, l, d, u));
      L[j] = Block::Identity() * l;
      D[j] = Block::Identity() * d;
      U[j] = Block::Identity() * u;
    }
    CyclicBlockTridiagonal<S> cyclic;
    cyclic.factorise(L, D, U);  // diagonally dominant: never singular
    cyclic.solve(r);
    for (std::size_t j = 0; j < n; ++j)
      a[j] = from_e(r[j]);
    a[n] = a[0];
  } else {
    // Thomas algorithm on l_j a_{j-1} + d_j a_j + u_j a_{j+1} = r_j.
    std::vector<S> l(n + 1, 0), d(n + 1, 0), u(n + 1, 0);
    std::vector<Vec3<S>> r(n + 1);
    if (pb.start.is_clamped()) {
      d[0] = 1;
      r[0] = pb.start.V - z[0].V;
    } else {
      const S h = pb.h[0];
      d[0] = 4 / h;
      u[0] = 2 / h;
      r[0] = z[0].dV + (2 / h) * e[0] - (6 / (h * h)) * rho[0];
    }
    for (std::size_t j = 1; j < n; ++j)
      r[j] = interior(j - 1, j, j, l[j], d[j], u[j]);
    if (pb.end.is_clamped()) {
      d[n] = 1;
      r[n] = pb.end.V - V_end[n - 1];
    } else {
      const S h = pb.h[n - 1];
      l[n] = 2 / h;
      d[n] = 4 / h;
      r[n] = -dV_end[n - 1] - (6 / (h * h)) * rho[n - 1];
    }
    for (std::size_t j = 1; j <= n; ++j) {
      const S m = l[j] / d[j - 1];
      d[j] -= m * u[j - 1];
      r[j] -= m * r[j - 1];
    }
    a[n] = r[n] / d[n];
    for (std::size_t j = n; j-- > 0;)
      a[j] = (r[j] - u[j] * a[j + 1]) / d[j];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const S h = pb.h[k];
    z[k].V += a[k];
    z[k].dV += (S(2) * e[k] - S(4) * a[k] - S(2) * a[k + 1]) / h - (6 / (h * h)) * rho[k];
    z[k].ddV += (12 / (h * h * h)) * rho[k] + (6 / (h * h)) * (a[k] + a[k + 1] - e[k]);
  }
}

/// The flat spline's knot data: flat_model_step from z = 0 (above).
template <class S>
std::vector<KnotData<S>> flat_initial_guess(const ShootingProblem<S>& pb) {
  const std::size_t n = pb.segments();
  std::vector<Vec3<S>> minus_theta(n), zero(n);
  for (std::size_t k = 0; k < n; ++k)
    minus_theta[k] = -pb.theta[k];
  std::vector<KnotData<S>> z(n);
  flat_model_step<S>(pb, z, minus_theta, zero, zero);
  return z;
}

}  // namespace rcubic::detail
