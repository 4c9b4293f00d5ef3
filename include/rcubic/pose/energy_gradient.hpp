#pragma once
/// @file pose/energy_gradient.hpp
/// The exact gradient of a pose spline's J = J_att + J_pos / rho^2 with respect to the
/// interior knot times t_1..t_{n-1} (the keyframes, t_0, t_n and the end conditions fixed).
///
/// Position part. On segment k the Euclidean cubic has p'''' = 0, so
///   H_k = 2 p'.p''' - |p''|^2
/// is constant there (H' = 2 p''.p''' + 2 p'.p'''' - 2 p''.p''' = 0). The spline is critical
/// for J_pos among C^2 curves through the points with the same ends, so moving t_i changes J_pos
/// only through the end points of segments i-1 and i, and
///   dJ_pos/dt_i = H_{i-1} - H_i = 2 p'(t_i) . (p'''_{i-1} - p'''_i)
/// (p' and p'' are continuous at t_i, so the |p''|^2 terms cancel): the same jump of the
/// Hamiltonian-like quantity as the attitude's (planning/knot_times.hpp, with V = p', C = p''').
/// In moments p'''_k = (M_{k+1} - M_k) / h_k. tests/test_pose.cpp checks it against central
/// differences of rebuilt splines.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "../error.hpp"
#include "../planning/knot_times.hpp"
#include "../validate.hpp"
#include "euclidean_spline.hpp"
#include "pose_spline.hpp"

namespace rcubic {

/// dJ_pos/dt_i for the interior knots i = 1..n-1 (entry i-1). Empty for one segment.
template <class S>
std::vector<S> position_energy_gradient(const EuclideanCubicSpline<S>& s) {
  const std::size_t n = s.segments();
  std::vector<S> g;
  if (n < 2) return g;
  g.reserve(n - 1);
  const auto t = s.times();
  auto jerk = [&](std::size_t k) { return (s.moment(k + 1) - s.moment(k)) / (t[k + 1] - t[k]); };
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3<S> velocity = s.evaluate_in(i, t[i]).dp;
    g.push_back(2 * dot(velocity, jerk(i - 1) - jerk(i)));
  }
  return g;
}

namespace detail {

/// max_k |H_k| of the position part, H_k = 2 p'.p''' - |p''|^2 (file comment), at each
/// segment's start (it is constant on the segment).
template <class S>
S position_energy_invariant_scale(const EuclideanCubicSpline<S>& s) {
  S H = 0;
  const auto t = s.times();
  for (std::size_t k = 0; k < s.segments(); ++k) {
    const LinearState<S> l = s.evaluate_in(k, t[k]);
    H = std::max(H, std::abs(2 * dot(l.dp, l.dddp) - dot(l.ddp, l.ddp)));
  }
  return H;
}

/// The scale of a pose's gradient: the larger of the attitude's max_k |H_k| and the
/// position's divided by rho^2, each weighted as in J (KnotTimeValue, knot_time_search.hpp).
template <class S>
S pose_energy_invariant_scale(const PoseSpline<S>& spline, std::type_identity_t<S> length_scale) {
  return std::max(
      energy_invariant_scale(spline.attitude()),
      position_energy_invariant_scale(spline.position()) / (length_scale * length_scale));
}

}  // namespace detail

/// dJ/dt_i of J = J_att + J_pos / rho^2 (rho the length scale, finite and > 0), i = 1..n-1:
/// the attitude's energy_gradient plus the position's divided by rho^2.
/// @throws rcubic::invalid_argument for a bad rho.
template <class S>
std::vector<S> energy_gradient(const PoseSpline<S>& spline, std::type_identity_t<S> length_scale) {
  detail::require_positive("energy_gradient", "length scale rho (must be finite and > 0)",
                           length_scale);
  std::vector<S> g = energy_gradient(spline.attitude());
  const std::vector<S> gp = position_energy_gradient(spline.position());
  for (std::size_t i = 0; i < g.size(); ++i)
    g[i] += gp[i] / (length_scale * length_scale);
  return g;
}

/// max_i |dJ/dt_i| / max(max_k |H_k^att|, max_k |H_k^pos| / rho^2) for J = J_att + J_pos / rho^2:
/// the pose's gradient relative to the quantities whose jumps it is (scale-free; 0 for one
/// segment or a pose at rest).
/// @throws rcubic::invalid_argument for a bad rho.
template <class S>
S relative_energy_gradient(const PoseSpline<S>& spline, std::type_identity_t<S> length_scale) {
  const std::vector<S> g = energy_gradient(spline, length_scale);
  return detail::relative_gradient_of(g, detail::pose_energy_invariant_scale(spline, length_scale));
}

}  // namespace rcubic
