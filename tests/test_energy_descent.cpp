// The energy descent's parts (spline/detail/energy_descent.hpp, linalg/detail/banded_cholesky.hpp),
// each against an independent computation: the banded Cholesky against Eigen's dense solve, the
// Gauss-Newton gradient against central differences of the discrete J, and the discrete J and
// the knot-data fit against a solved spline sampled at M points (both second order in 1/M).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include <rcubic/spline.hpp>

#include "support/random_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

namespace {

using rcubic::SO3;
using rcubic::Vec3;
using rcubic::detail::SampledCurve;
using Problem = rcubic::test::ShootingProblemD;

/// The solved spline `s` sampled at M equal sub-intervals of every interval.
SampledCurve<double> sampled(const rcubic::CubicSpline<>& s, std::size_t M) {
  SampledCurve<double> c;
  c.per_interval = M;
  const auto& t = s.times();
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    for (std::size_t j = 0; j < M; ++j) {
      const double tau = t[k] + (t[k + 1] - t[k]) * static_cast<double>(j) / static_cast<double>(M);
      c.P.push_back(j == 0 ? s.keyframe(k) : s.evaluate(tau).x);
      c.tau.push_back(tau);
    }
  }
  c.P.push_back(s.keyframe(t.size() - 1));
  c.tau.push_back(t.back());
  return c;
}

}  // namespace

TEST_CASE("the banded Cholesky solve equals a dense solve", "[descent]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  const std::size_t n = 40, b = 8;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i > b ? i - b : 0; j < i; ++j)
      A(i, j) = A(j, i) = U(rng);
    A(i, i) = 2.0 * static_cast<double>(b) + 1;  // diagonally dominant: positive definite
  }
  rcubic::detail::BandedSymmetric<double> M(n, b);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i > b ? i - b : 0; j <= i; ++j)
      M.at(i, j) = A(i, j);
  }
  Eigen::VectorXd rhs(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = rhs(static_cast<Eigen::Index>(i)) = U(rng);
  REQUIRE(M.factorise());
  M.solve(x);
  const Eigen::VectorXd dense = A.ldlt().solve(rhs);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(x[i] - dense(static_cast<Eigen::Index>(i))));
  CHECK(worst <= 1e-14);
  // Not positive definite: refused, not a NaN.
  rcubic::detail::BandedSymmetric<double> bad(3, 1);
  bad.at(0, 0) = 1;
  bad.at(1, 0) = 2;
  bad.at(1, 1) = 1;
  bad.at(2, 2) = 1;
  CHECK_FALSE(bad.factorise());
}

TEST_CASE("the periodic descent's Woodbury solve equals a dense solve", "[descent]") {
  // (M + U^T U) x = b with M banded and U the wrap residual's 3 x N Jacobian (blocks at
  // points 1 and last): solve_with_wrap against Eigen's dense LDLT of the whole matrix.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const std::size_t points = 12, n = 3 * points, b = 8, last = points - 2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i > b ? i - b : 0; j < i; ++j)
      A(i, j) = A(j, i) = U(rng);
    A(i, i) = 2.0 * static_cast<double>(b) + 1;
  }
  rcubic::detail::BandedSymmetric<double> M(n, b);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i > b ? i - b : 0; j <= i; ++j)
      M.at(i, j) = A(i, j);
  }
  rcubic::detail::WrapCoupling<double> wrap;
  Eigen::MatrixXd Uw = Eigen::MatrixXd::Zero(3, n);
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t i = 0; i < 3; ++i) {
      Uw(r, 3 + i) = wrap.first(r, i) = 3 * U(rng);
      Uw(r, 3 * last + i) = wrap.last(r, i) = 3 * U(rng);
    }
  }
  Eigen::VectorXd rhs(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = rhs(static_cast<Eigen::Index>(i)) = U(rng);
  REQUIRE(M.factorise());
  rcubic::detail::solve_with_wrap(M, wrap, last, x);
  const Eigen::VectorXd dense = (A + Uw.transpose() * Uw).ldlt().solve(rhs);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(x[i] - dense(static_cast<Eigen::Index>(i))));
  CHECK(worst <= 1e-13);
}

TEST_CASE("the descent's gradient matches central differences of the discrete J", "[descent]") {
  // Natural, clamped and periodic ends, on a sampled random walk (not a minimiser, so the
  // gradient is not small): dJ_M/dh of P_m exp(h e) at h = 0 is 2 (J^T r) . e.
  const auto keys = rcubic::test::random_walk(6, 0.8, 3);
  std::vector<double> t;
  std::vector<SO3<double>> R;
  for (const auto& k : keys) {
    t.push_back(k.t);
    R.push_back(k.R);
  }
  for (const int ends : {0, 1, 2}) {  // natural, clamped, periodic (last keyframe = first)
    const auto end = ends == 1   ? rcubic::EndCondition::clamped({0.4, -0.3, 0.2})
                     : ends == 2 ? rcubic::EndCondition::periodic()
                                 : rcubic::EndCondition::natural();
    std::vector<SO3<double>> keyframes = R;
    if (ends == 2) keyframes.back() = keyframes.front();
    const Problem pb(t, keyframes, end, end);
    const SampledCurve<double> c = rcubic::detail::sampled_rotvec_spline(pb, 8);
    rcubic::detail::BandedSymmetric<double> H(3 * c.P.size(), 8);
    std::vector<double> g(3 * c.P.size(), 0.0);
    rcubic::detail::WrapCoupling<double> wrap;
    rcubic::detail::discrete_energy(pb, c, &H, &g, &wrap);
    double worst = 0, scale = 0;
    // 40 sub-intervals: points 1 and 39 are next to the ends (and to the wrap)
    for (const std::size_t m : {1u, 7u, 9u, 20u, 38u, 39u}) {
      for (std::size_t a = 0; a < 3; ++a) {
        Vec3<double> e{};
        e[a] = 1;
        const double h = 1e-6;
        SampledCurve<double> plus = c, minus = c;
        plus.P[m] = c.P[m] * SO3<double>::exp(h * e);
        minus.P[m] = c.P[m] * SO3<double>::exp(-h * e);
        const double fd = (rcubic::detail::discrete_energy(pb, plus) -
                           rcubic::detail::discrete_energy(pb, minus)) /
                          (2 * h);
        worst = std::max(worst, std::abs(fd - 2 * g[3 * m + a]));
        scale = std::max(scale, std::abs(fd));
      }
    }
    INFO("ends " << ends << ": largest |dJ/de| " << scale << ", largest gradient error " << worst);
    CHECK(scale > 1e-3);
    CHECK(worst <= 1e-6 * scale);
  }
}

TEST_CASE(
    "the discrete J and the knot-data fit converge at second order or faster on a solved spline",
    "[descent]") {
  // The spline's own samples: J_M -> J at second order (the midpoint rule; 4 times smaller
  // when M doubles, measured 3.97) and knot_data_of -> the spline's knot data at least as fast
  // (measured 6.9: the fit's higher-order terms are not yet negligible at M = 32).
  const auto keys = rcubic::test::random_walk(8, 1.0, 5);
  const rcubic::CubicSpline s(keys, rcubic::EndCondition::natural(),
                              rcubic::EndCondition::natural());
  const Problem pb = rcubic::test::natural_problem(keys);
  const auto exact = rcubic::test::knot_data(s);
  double energy_error[2], knot_error[2];
  for (int level = 0; level < 2; ++level) {
    const SampledCurve<double> c = sampled(s, level == 0 ? 32 : 64);
    energy_error[level] =
        std::abs(rcubic::detail::discrete_energy(pb, c) - s.energy()) / s.energy();
    knot_error[level] =
        rcubic::detail::scaled_distance(pb, rcubic::detail::knot_data_of(pb, c), exact);
  }
  INFO("J_M relative error " << energy_error[0] << " (M = 32), " << energy_error[1]
                             << " (M = 64); knot data " << knot_error[0] << ", " << knot_error[1]
                             << " rad");
  CHECK(energy_error[0] / energy_error[1] >= 3);
  CHECK(energy_error[0] / energy_error[1] <= 5);
  CHECK(knot_error[0] / knot_error[1] >= 3);
  CHECK(knot_error[1] <= 1e-3);
}
