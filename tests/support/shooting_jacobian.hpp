#pragma once
// The spline solver's shooting residual and its Jacobian by central differences, independent
// of the solver's analytic Jacobian and Newton system: used to check where the continuation
// stops (tests/test_convergence.cpp) and by tools/fold_diagnosis.cpp. Also the tests' shared
// shooting-problem helpers (the problem of a keyframe set, a spline's knot data, Newton from
// given knot data, their difference).

#include <Eigen/Dense>
#include <algorithm>
#include <span>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::test {

using ShootingProblemD = rcubic::detail::ShootingProblem<double>;
using KnotDataD = rcubic::detail::KnotData<double>;

/// The shooting problem of `keys` with the given ends.
inline ShootingProblemD shooting_problem(const std::vector<rcubic::Keyframe>& keys,
                                         const rcubic::EndCondition& start,
                                         const rcubic::EndCondition& end) {
  std::vector<double> t;
  std::vector<rcubic::SO3<double>> R;
  for (const auto& k : keys) {
    t.push_back(k.t);
    R.push_back(k.R);
  }
  return ShootingProblemD(t, R, start, end);
}

/// The natural-ends shooting problem of `keys`.
inline ShootingProblemD natural_problem(const std::vector<rcubic::Keyframe>& keys) {
  return shooting_problem(keys, rcubic::EndCondition::natural(), rcubic::EndCondition::natural());
}

/// The spline's knot data (V, V', V'' at each knot).
inline std::vector<KnotDataD> knot_data(const rcubic::CubicSpline<>& s) {
  std::vector<KnotDataD> z(s.segments());
  for (std::size_t k = 0; k < z.size(); ++k) {
    const auto lq = s.segment_data(k);
    z[k] = KnotDataD{lq.V0(), lq.dV0(), lq.ddV0()};
  }
  return z;
}

/// Newton's method (damped_newton) from `z` to the tolerance 1e-12; returns the knot data.
inline std::vector<KnotDataD> solve_from(const ShootingProblemD& pb, std::vector<KnotDataD> z) {
  rcubic::detail::StepStore<double> dense;
  rcubic::detail::NewtonSystem<double> system;
  double residual = 0;
  rcubic::SplineOptions opt;
  opt.residual_tolerance = 1e-12;
  rcubic::detail::damped_newton("test", pb, z, opt, dense, system, residual);
  return z;
}

/// The largest difference of V, V' or V'' between two sets of knot data (unscaled).
inline double max_difference(const std::vector<KnotDataD>& a, const std::vector<KnotDataD>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d = std::max({d, rcubic::max_abs(a[k].V - b[k].V), rcubic::max_abs(a[k].dV - b[k].dV),
                  rcubic::max_abs(a[k].ddV - b[k].ddV)});
  }
  return d;
}

/// The 9n scaled residuals in the solver's order (start V', then per segment the rotation
/// residual and the V and V' jumps, then the end V'), natural ends.
inline Eigen::VectorXd shooting_residual(const ShootingProblemD& pb,
                                         const std::vector<KnotDataD>& z) {
  rcubic::detail::Shot<double> shot;
  rcubic::detail::NewtonSystem<double>* none = nullptr;
  rcubic::detail::shoot(pb, std::span<const KnotDataD>(z), shot, none);
  const std::size_t n = pb.segments();
  Eigen::VectorXd r(static_cast<Eigen::Index>(9 * n));
  Eigen::Index i = 0;
  auto put = [&](const rcubic::Vec3<double>& v) {
    for (int c = 0; c < 3; ++c)
      r(i++) = v[c];
  };
  put(z[0].dV * (pb.h[0] * pb.h[0]));
  for (std::size_t k = 0; k < n; ++k) {
    put(shot.rho[k]);
    if (k + 1 < n) {
      const double hb = pb.hbar[k + 1];
      put((shot.ends[k].V - z[k + 1].V) * hb);
      put((shot.ends[k].dV - z[k + 1].dV) * (hb * hb));
    }
  }
  put(shot.ends[n - 1].dV * (pb.h[n - 1] * pb.h[n - 1]));
  return r;
}

/// Unknown i (9 per knot: V, V', V'') of z, scaled to radians by the segment's length h
/// (V h, V' h^2, V'' h^3), moved by `by` in those units.
inline void move_unknown(const ShootingProblemD& pb, std::vector<KnotDataD>& z, Eigen::Index i,
                         double by) {
  const std::size_t k = static_cast<std::size_t>(i / 9);
  const int c = static_cast<int>(i % 9);
  const double h = pb.h[k], scale = c < 3 ? h : c < 6 ? h * h : h * h * h;
  rcubic::Vec3<double>& v = c < 3 ? z[k].V : c < 6 ? z[k].dV : z[k].ddV;
  v[c % 3] += by / scale;
}

/// The 9n x 9n Jacobian of shooting_residual in the scaled unknowns, central differences.
inline Eigen::MatrixXd shooting_jacobian(const ShootingProblemD& pb,
                                         const std::vector<KnotDataD>& z) {
  const Eigen::Index N = static_cast<Eigen::Index>(9 * pb.segments());
  Eigen::MatrixXd J(N, N);
  constexpr double eps = 1e-6;
  for (Eigen::Index i = 0; i < N; ++i) {
    auto plus = z, minus = z;
    move_unknown(pb, plus, i, eps);
    move_unknown(pb, minus, i, -eps);
    J.col(i) = (shooting_residual(pb, plus) - shooting_residual(pb, minus)) / (2 * eps);
  }
  return J;
}

/// The keyframes deformed toward the flat limit as the continuation does
/// (include/rcubic/spline/README.md, "Globalisation"): R_0(s) = R_0, R_{k+1}(s) = R_k(s) exp(s
/// theta_k).
inline std::vector<rcubic::Keyframe> deformed_keyframes(const std::vector<rcubic::Keyframe>& keys,
                                                        double s) {
  std::vector<rcubic::Keyframe> out{keys[0]};
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const auto theta = (keys[k].R.inverse() * keys[k + 1].R).log();
    out.push_back({keys[k + 1].t, out.back().R * rcubic::SO3<double>::exp(s * theta)});
  }
  return out;
}

}  // namespace rcubic::test
