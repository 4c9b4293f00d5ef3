#pragma once
/// @file spline/detail/energy_descent.hpp
/// The spline solver's last globaliser: a direct minimisation of a discretised J, polished by
/// Newton (include/rcubic/spline/README.md, "Globalisation").
///
/// Where the continuation in the keyframe angles folds (continuation.hpp), the branch
/// continued from the flat spline does not reach the data, but J still has critical points
/// through them: a minimiser of J over C^2 curves through the keyframes is one. This finds a
/// local minimiser of a discrete J and hands it to Newton's method as a start:
///
///  - the curve is sampled at M equal sub-intervals of every interval, P_m at times tau_m
///    (m = 0..N, N = nM, P_{kM} = R_k fixed), starting from the C^2 rotation-vector spline of the
///    principal chords (initial_guess.hpp), so the descent starts on the branch rcubic documents;
///  - w_m = log(P_m^T P_{m+1}) / delta_m is the body angular velocity at the sub-interval's
///    midpoint to second order, and the discrete J is
///      J_M = sum_{m=1}^{N-1} |w_m - w_{m-1}|^2 / ((delta_{m-1} + delta_m) / 2),
///    the midpoint rule for int |V'|^2 (V' of the body velocity is the covariant acceleration
///    for the bi-invariant metric); natural ends add nothing (V' = 0 there is the natural
///    boundary condition of the minimisation), a clamped end V_0 adds |w_0 - V_0|^2 / (delta_0
///    / 2), and the same at t_n;
///  - J_M is minimised over the free P_m by Levenberg-Marquardt in right perturbations
///    P_m exp(eps_m): d w_m = J_r^{-1}(theta_m) (eps_{m+1} - Q_m^T eps_m) / delta_m with
///    Q_m = P_m^T P_{m+1} = exp(theta_m) (so3_jacobians.hpp), so each residual couples three
///    neighbouring points and the normal equations are banded (linalg/detail/banded_cholesky.hpp,
///    O(N));
///  - the knot data of segment k (V, V', V'' at t_k+) are the value and derivatives at t_k of
///    the quartic through its first five w_m (at the midpoints (j + 1/2) delta, j = 0..4).
///
/// The minimiser is a second-order approximation of a critical spline (J_M close to J at
/// M = 32 on the hard families; docs/benchmarks.md), close enough for Newton to converge from on
/// most sets tested (36 of the 40 hard sets at M = 32; the others spin fast within an interval and
/// need M = 64 or 128); where Newton does not converge within kPolishIterations, or lands on a
/// spline whose J differs from J_M by more than kPolishEnergyGap (another critical point, farther
/// away), the curve is refined (M doubled by geodesic midpoints) and descended again, up to
/// kDescentFinestSamples.
///
/// Periodic ends: the wrap t_n -> t_0 (R_n = R_0) adds the residual of w_0 - w_{N-1}, which
/// couples points 1 and N - 1 across the band; the normal equations are the banded ones plus
/// that rank-3 term, solved by the Woodbury identity (solve_with_wrap). The start is the
/// rotation-vector spline with natural ends through the same keyframes (its system is open).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "../../error.hpp"
#include "../../linalg/detail/banded_cholesky.hpp"
#include "../../mat3.hpp"
#include "../../so3.hpp"
#include "../../so3_jacobians.hpp"
#include "../../vec3.hpp"
#include "damped_newton.hpp"
#include "initial_guess.hpp"
#include "newton_system.hpp"
#include "piecewise_cubic.hpp"
#include "problem.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// A curve sampled at M equal sub-intervals of every interval of `pb`.
template <class S>
struct SampledCurve {
  std::vector<SO3<S>> P;  ///< N + 1 attitudes, P[k M] = R_k
  std::vector<S> tau;     ///< their times
  std::size_t per_interval = 0;

  [[nodiscard]] std::size_t intervals() const noexcept { return P.size() - 1; }
  [[nodiscard]] bool fixed(std::size_t m) const noexcept { return m % per_interval == 0; }
  /// The largest sub-interval rotation |log(P_m^T P_{m+1})|.
  [[nodiscard]] S largest_angle() const {
    using std::sqrt;
    S worst = 0;
    for (std::size_t m = 0; m < intervals(); ++m)
      worst = std::max(worst, sqrt(squared_norm((P[m].inverse() * P[m + 1]).log())));
    return worst;
  }
  /// w_m (the header comment) and Q_m = P_m^T P_{m+1}.
  [[nodiscard]] Vec3<S> velocity(std::size_t m, SO3<S>* Q = nullptr) const {
    const SO3<S> q = P[m].inverse() * P[m + 1];
    if (Q != nullptr) *Q = q;
    return q.log() / (tau[m + 1] - tau[m]);
  }
};

/// The C^2 rotation-vector spline of `pb` sampled at M sub-intervals per interval: on interval
/// k, R_k exp(Theta_k(s)) with Theta_k(s) = w s + c2 s^2 + c3 s^3 recovered from its knot data
/// (rotvec_initial_guess maps w, c2, c3 to V = w, V' = 2 c2, V'' = 6 c3 - w x c2).
template <class S>
SampledCurve<S> sampled_rotvec_spline(const ShootingProblem<S>& pb, std::size_t M) {
  const std::vector<KnotData<S>> z = rotvec_initial_guess(pb);
  SampledCurve<S> c;
  c.per_interval = M;
  const std::size_t n = pb.segments();
  c.P.reserve(n * M + 1);
  c.tau.reserve(n * M + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3<S> w = z[k].V, c2 = S(0.5) * z[k].dV, c3 = (z[k].ddV + cross(w, c2)) / S(6);
    for (std::size_t j = 0; j < M; ++j) {
      const S s = pb.h[k] * static_cast<S>(j) / static_cast<S>(M);
      c.P.push_back(j == 0 ? pb.R[k]
                           : pb.R[k] * SO3<S>::exp(s * w + (s * s) * c2 + (s * s * s) * c3));
      c.tau.push_back(pb.t[k] + s);
    }
  }
  c.P.push_back(pb.R[n]);
  c.tau.push_back(pb.t[n]);
  return c;
}

/// The same curve with every sub-interval halved at its geodesic midpoint (M doubled).
template <class S>
SampledCurve<S> refined(const SampledCurve<S>& c) {
  SampledCurve<S> r;
  r.per_interval = 2 * c.per_interval;
  r.P.reserve(2 * c.P.size());
  r.tau.reserve(2 * c.P.size());
  for (std::size_t m = 0; m < c.intervals(); ++m) {
    r.P.push_back(c.P[m]);
    r.tau.push_back(c.tau[m]);
    r.P.push_back(c.P[m] * SO3<S>::exp(S(0.5) * (c.P[m].inverse() * c.P[m + 1]).log()));
    r.tau.push_back(S(0.5) * (c.tau[m] + c.tau[m + 1]));
  }
  r.P.push_back(c.P.back());
  r.tau.push_back(c.tau.back());
  return r;
}

/// Periodic ends: the wrap residual r = weight (w_0 - w_{N-1}) couples points 1 and N - 1,
/// outside the band; its Jacobian blocks there (weight B_0 and -weight A_{N-1}) are kept out
/// of H and added back in the solve by the Woodbury identity (descend).
template <class S>
struct WrapCoupling {
  Mat3<S> first, last;
};

/// The residuals r of J_M = sum |r|^2 (the header comment) and, with `H` and `g`, the
/// Gauss-Newton matrix J^T J (lower band) and gradient J^T r in the perturbations of all
/// points (fixed points get no entries); periodic ends add the wrap residual to g and its
/// blocks to `wrap`, not to H. Returns J_M.
template <class S>
S discrete_energy(const ShootingProblem<S>& pb, const SampledCurve<S>& c,
                  BandedSymmetric<S>* H = nullptr, std::vector<S>* g = nullptr,
                  WrapCoupling<S>* wrap = nullptr) {
  using std::sqrt;
  const std::size_t N = c.intervals();
  std::vector<Vec3<S>> w(N);
  // d w_m / d eps_m and d w_m / d eps_{m+1} (zero when H is not wanted)
  std::vector<Mat3<S>> A(N), B(N);
  for (std::size_t m = 0; m < N; ++m) {
    SO3<S> Q;
    w[m] = c.velocity(m, &Q);
    if (H != nullptr) {
      const S inv_delta = S(1) / (c.tau[m + 1] - c.tau[m]);
      const Mat3<S> Jinv = inverse_right_jacobian(w[m] / inv_delta);
      B[m] = inv_delta * Jinv;
      A[m] = (-inv_delta) * (Jinv * Q.matrix().transpose());
    }
  }
  S energy = 0;
  // One residual r = weight (w_after - w_before), with the derivative blocks on up to three
  // points (point index, block), in increasing point order (H keeps the lower triangle);
  // an end's clamped velocity has none.
  auto add = [&](const Vec3<S>& r, S weight, std::array<std::size_t, 3> point,
                 std::array<Mat3<S>, 3> block, std::size_t count) {
    energy += squared_norm(r);
    if (H == nullptr) return;
    for (std::size_t p = 0; p < count; ++p) {
      if (c.fixed(point[p])) continue;
      const Mat3<S> Jp = weight * block[p];
      const Vec3<S> gp = Jp.transpose() * r;
      for (std::size_t i = 0; i < 3; ++i)
        (*g)[3 * point[p] + i] += gp[i];
      for (std::size_t q = 0; q <= p; ++q) {
        if (c.fixed(point[q])) continue;
        const Mat3<S> Hpq = Jp.transpose() * (weight * block[q]);  // point[q] <= point[p]
        for (std::size_t i = 0; i < 3; ++i) {
          for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t I = 3 * point[p] + i, Jc = 3 * point[q] + j;
            if (I >= Jc) H->at(I, Jc) += Hpq(i, j);
          }
        }
      }
    }
  };
  for (std::size_t m = 1; m < N; ++m) {
    const S weight = S(1) / sqrt(S(0.5) * (c.tau[m + 1] - c.tau[m - 1]));
    add(weight * (w[m] - w[m - 1]), weight, {m - 1, m, m + 1},
        {S(-1) * A[m - 1], A[m] - B[m - 1], B[m]}, 3);
  }
  if (pb.start.is_clamped()) {
    const S weight = S(1) / sqrt(S(0.5) * (c.tau[1] - c.tau[0]));
    add(weight * (w[0] - pb.start.V), weight, {1, 0, 0}, {B[0], Mat3<S>{}, Mat3<S>{}}, 1);
  }
  if (pb.end.is_clamped()) {
    const S weight = S(1) / sqrt(S(0.5) * (c.tau[N] - c.tau[N - 1]));
    add(weight * (pb.end.V - w[N - 1]), weight, {N - 1, 0, 0},
        {S(-1) * A[N - 1], Mat3<S>{}, Mat3<S>{}}, 1);
  }
  if (pb.periodic()) {  // the wrap t_n -> t_0 is a knot like the others (R_n = R_0)
    const S weight = S(1) / sqrt(S(0.5) * (c.tau[1] - c.tau[0] + c.tau[N] - c.tau[N - 1]));
    const Vec3<S> r = weight * (w[0] - w[N - 1]);
    energy += squared_norm(r);
    if (H != nullptr) {
      const WrapCoupling<S> blocks{weight * B[0], (-weight) * A[N - 1]};
      const Vec3<S> g_first = blocks.first.transpose() * r, g_last = blocks.last.transpose() * r;
      for (std::size_t i = 0; i < 3; ++i) {
        (*g)[3 + i] += g_first[i];
        (*g)[3 * (N - 1) + i] += g_last[i];
      }
      *wrap = blocks;
    }
  }
  return energy;
}

/// Solves (M + U^T U) x = x_in in place, with M factorised and U the 3 x unknowns Jacobian
/// of the wrap residual (blocks `wrap.first` at point 1 and `wrap.last` at point N - 1):
/// x = y - Z (I + U Z)^{-1} U y with y = M^{-1} x_in and Z = M^{-1} U^T (three more solves).
template <class S>
void solve_with_wrap(const BandedSymmetric<S>& M, const WrapCoupling<S>& wrap, std::size_t last,
                     std::vector<S>& x) {
  auto apply_U = [&](const std::vector<S>& v) {  // U v
    const Vec3<S> a{v[3], v[4], v[5]}, b{v[3 * last], v[3 * last + 1], v[3 * last + 2]};
    return wrap.first * a + wrap.last * b;
  };
  M.solve(x);
  std::array<std::vector<S>, 3> Z;
  Mat3<S> capacitance = Mat3<S>::identity();  // I + U Z
  for (std::size_t col = 0; col < 3; ++col) {
    Z[col].assign(x.size(), S(0));
    for (std::size_t i = 0; i < 3; ++i) {
      Z[col][3 + i] = wrap.first(col, i);
      Z[col][3 * last + i] = wrap.last(col, i);
    }
    M.solve(Z[col]);
    const Vec3<S> uz = apply_U(Z[col]);
    for (std::size_t row = 0; row < 3; ++row)
      capacitance(row, col) += uz[row];
  }
  const Vec3<S> coefficients = inverse_of(capacitance) * apply_U(x);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] -= Z[0][i] * coefficients[0] + Z[1][i] * coefficients[1] + Z[2][i] * coefficients[2];
}

/// Levenberg-Marquardt on J_M from `c` (the header comment), in place, at most
/// `max_iterations` iterations. Returns J_M at the end;
/// infinity if no step could be taken at all (a singular or non-finite system).
template <class S>
S descend(const ShootingProblem<S>& pb, SampledCurve<S>& c, int max_iterations) {
  const std::size_t unknowns = 3 * c.P.size();
  S mu = S(1e-3);
  S energy = discrete_energy(pb, c);
  if (!std::isfinite(energy)) return std::numeric_limits<S>::infinity();
  S angle_bound = std::max(S(kDescentMaxAngle), c.largest_angle());
  bool solved_once = false;  // some trial step was computed
  for (int it = 0; it < max_iterations; ++it) {
    BandedSymmetric<S> H(unknowns, kDescentBandwidth);
    std::vector<S> g(unknowns, S(0));
    WrapCoupling<S> wrap;
    discrete_energy(pb, c, &H, &g, &wrap);
    // The damping's floor is relative to H's scale (which goes as time^-3), so that the
    // descent is the same in any time unit.
    S scale = 0;
    for (std::size_t i = 0; i < unknowns; ++i)
      scale = std::max(scale, H.at(i, i));
    const S floor = std::max(S(1e-12) * scale, std::numeric_limits<S>::min());
    bool accepted = false;
    S largest_move = 0;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      BandedSymmetric<S> M = H;
      std::vector<S> step(unknowns);
      for (std::size_t i = 0; i < unknowns; ++i) {
        const bool pinned = c.fixed(i / 3);
        M.at(i, i) = pinned ? S(1) : M.at(i, i) * (S(1) + mu) + floor;
        step[i] = pinned ? S(0) : -g[i];
      }
      if (!M.factorise()) {
        mu *= S(10);
        continue;
      }
      solved_once = true;
      if (pb.periodic()) {
        solve_with_wrap(M, wrap, c.intervals() - 1, step);
      } else {
        M.solve(step);
      }
      SampledCurve<S> trial = c;
      largest_move = 0;
      for (std::size_t m = 0; m < c.P.size(); ++m) {
        if (c.fixed(m)) continue;
        const Vec3<S> eps{step[3 * m], step[3 * m + 1], step[3 * m + 2]};
        largest_move = std::max(largest_move, max_abs(eps));
        trial.P[m] = c.P[m] * SO3<S>::exp(eps);
      }
      const S trial_energy = discrete_energy(pb, trial);
      if (trial_energy < energy && trial.largest_angle() <= angle_bound) {  // false for NaN
        c = std::move(trial);
        energy = trial_energy;
        mu = std::max(mu / S(3), S(1e-9));
        accepted = true;
      } else {
        mu *= S(4);
      }
    }
    // No step lowers J_M: a minimiser as far as the arithmetic resolves (or, if no system
    // could be factorised at all, no descent).
    if (!accepted) return solved_once ? energy : std::numeric_limits<S>::infinity();
    if (largest_move <= S(kDescentStepTolerance)) break;
    angle_bound = std::max(S(kDescentMaxAngle), c.largest_angle());
  }
  return energy;
}

/// The knot data of a descended curve (the header comment): for each interval, V, V', V'' at
/// its start from the quartic through its first five sub-interval velocities.
template <class S>
std::vector<KnotData<S>> knot_data_of(const ShootingProblem<S>& pb, const SampledCurve<S>& c) {
  // Lagrange weights at x = 0 for the value and first two derivatives, nodes x_j = j + 1/2
  // (in units of the sub-interval): the coefficients of L_j(x) = prod_{i != j} (x - x_i) /
  // (x_j - x_i) in x^0, x^1 and x^2 (times 1 and 2).
  constexpr std::size_t kNodes = 5;
  std::array<std::array<S, 3>, kNodes> weight{};
  for (std::size_t j = 0; j < kNodes; ++j) {
    std::array<S, kNodes> poly{};  // coefficients of prod (x - x_i), lowest first
    poly[0] = 1;
    S denominator = 1;
    std::size_t degree = 0;
    const S xj = static_cast<S>(j) + S(0.5);
    for (std::size_t i = 0; i < kNodes; ++i) {
      if (i == j) continue;
      const S xi = static_cast<S>(i) + S(0.5);
      denominator *= xj - xi;
      ++degree;
      for (std::size_t d = degree; d-- > 0;)
        poly[d + 1] += poly[d], poly[d] *= -xi;
    }
    weight[j] = {poly[0] / denominator, poly[1] / denominator, S(2) * poly[2] / denominator};
  }
  const std::size_t M = c.per_interval;
  std::vector<KnotData<S>> z(pb.segments());
  for (std::size_t k = 0; k < z.size(); ++k) {
    const S delta = pb.h[k] / static_cast<S>(M);
    Vec3<S> V{}, dV{}, ddV{};
    for (std::size_t j = 0; j < kNodes; ++j) {
      const Vec3<S> w = c.velocity(k * M + j);
      V += weight[j][0] * w;
      dV += (weight[j][1] / delta) * w;
      ddV += (weight[j][2] / (delta * delta)) * w;
    }
    z[k] = KnotData<S>{V, dV, ddV};
  }
  return z;
}

/// Solves `pb` from descents of J_M, M = kDescentFirstSamples doubling to
/// kDescentFinestSamples (the header comment): at each level Newton's method (damped_newton, at
/// most kPolishIterations steps) from the descended curve's knot data; the first spline whose J is
/// within kPolishEnergyGap of J_M is the result. `z`, `dense` and `residual` as damped_newton's;
/// `newton_steps` accumulates every step taken and `best_residual` receives the smallest residual a
/// polish reached (for the error). Returns false if no level gives a spline.
template <class S>
bool solve_by_descent(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                      const SplineOptions& opt, StepStore<S>& dense, S& residual, int& newton_steps,
                      S& best_residual) {
  using std::abs;
  best_residual = std::numeric_limits<S>::infinity();
  SampledCurve<S> curve = sampled_rotvec_spline(pb, kDescentFirstSamples);
  for (int budget = kDescentIterations;; budget = kRefinedDescentIterations) {
    const S discrete = descend(pb, curve, budget);
    if (!std::isfinite(discrete)) return false;
    std::vector<KnotData<S>> start = knot_data_of(pb, curve);
    NewtonSystem<S> system;
    StepStore<S> store;
    S r = 0;
    SplineOptions polish = opt;
    polish.max_iterations = kPolishIterations;
    try {
      newton_steps +=
          damped_newton(who, pb, start, polish, store, system, r, nullptr, NewtonBudget::cap);
      best_residual = std::min(best_residual, r);
      if (abs(stored_energy(store) - discrete) <= S(kPolishEnergyGap) * discrete) {
        z = std::move(start);
        dense = std::move(store);
        residual = r;
        return true;
      }
    } catch (const convergence_error& e) {
      newton_steps += e.iterations();
      best_residual = std::min(best_residual, static_cast<S>(e.residual()));
    }
    if (curve.per_interval >= kDescentFinestSamples) return false;
    curve = refined(curve);
  }
}

}  // namespace rcubic::detail
