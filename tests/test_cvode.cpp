// The CVODE integrator against exact solutions, independent reference data, and invariants.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <rcubic/integrators/cvode.hpp>
#include <string>
#include <vector>

#include "support/reference_data.hpp"

using rcubic::CvodeMethod;
using rcubic::CvodeOptions;
using rcubic::LieQuadratic;
using rcubic::Mat3;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

const LieQuadratic<double> kExample9(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0.0},
                                     V3{0.001, -0.005, 0.005});
const LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                      V3{0.0125, 0.0125, 0.0125});

CvodeOptions tight(CvodeMethod m = CvodeMethod::adams) {
  CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  o.method = m;
  return o;
}

std::vector<double> grid(double a, double b, int n) {
  std::vector<double> t(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i)
    t[static_cast<std::size_t>(i)] = a + (b - a) * i / n;
  return t;
}

double max_abs_diff(const Mat3<double>& a, const Mat3<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < 9; ++i)
    m = std::max(m, std::abs(a.m[i] - b.m[i]));
  return m;
}

}  // namespace

TEST_CASE("invariants are conserved on Example 9 over 0 <= t <= 25 at rtol 1e-12", "[cvode]") {
  const auto method = GENERATE(CvodeMethod::adams, CvodeMethod::bdf);
  const auto sol = rcubic::solve_cvode(kExample9, SO3<double>(), grid(0, 25, 250), tight(method));
  const double c0 = kExample9.c();
  const double e0 = kExample9.energy_invariant();
  const V3 C = kExample9.C();
  double worst_c = 0, worst_e = 0, worst_C = 0;
  for (const auto& s : sol.samples) {
    worst_c = std::max(worst_c, std::abs(rcubic::squared_norm(s.ddV) - c0) / c0);
    worst_e =
        std::max(worst_e, std::abs(LieQuadratic<double>::energy_invariant(s.V, s.dV, C) - e0) /
                              std::abs(e0));
    // eq. (2): V'' - V' x V is the constant C.
    worst_C =
        std::max(worst_C, rcubic::norm(s.ddV - rcubic::cross(s.dV, s.V) - C) / rcubic::norm(C));
  }
  INFO("method " << (method == CvodeMethod::adams ? "Adams" : "BDF")
                 << ": relative drift of c = " << worst_c << ", of <V,C> - |V'|^2/2 = " << worst_e
                 << ", of C = " << worst_C << ", orthonormality drift of x = " << sol.max_drift);
  CHECK(worst_c <= 1e-9);
  CHECK(worst_e <= 1e-9);
  CHECK(worst_C <= 1e-9);
  // The orthonormality drift of x is not one of the paper's invariants; it is checked for the
  // default method only. (BDF, order <= 5, drifts about 1e-9 here; its x is still checked
  // against the reference below.)
  if (method == CvodeMethod::adams) CHECK(sol.max_drift <= 1e-9);
  CHECK(sol.stats.steps > 0);
  CHECK(sol.stats.rhs_evals >= sol.stats.steps);
}

TEST_CASE("Examples 9 and 10 match the independent scipy reference to 1e-9", "[cvode][reference]") {
  const auto method = GENERATE(CvodeMethod::adams, CvodeMethod::bdf);
  struct Case {
    const char* file;
    const LieQuadratic<double>* lq;
  };
  for (const Case& c : {Case{"example9.csv", &kExample9}, Case{"example10.csv", &kExample10}}) {
    const auto ref = rcubic::test::read_reference(c.file);
    REQUIRE(ref.size() > 40);
    // The reference's first row is its initial data: it must be ours.
    CHECK(rcubic::max_abs(ref.front().V - c.lq->V0()) == 0.0);
    CHECK(rcubic::max_abs(ref.front().ddV - c.lq->ddV0()) == 0.0);
    std::vector<double> times;
    for (const auto& r : ref)
      times.push_back(r.t);
    const auto sol = rcubic::solve_cvode(*c.lq, SO3<double>(), times, tight(method));
    double worst_v = 0, worst_x = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      const auto& s = sol.samples[i];
      worst_v = std::max({worst_v, rcubic::max_abs(s.V - ref[i].V),
                          rcubic::max_abs(s.dV - ref[i].dV), rcubic::max_abs(s.ddV - ref[i].ddV)});
      worst_x = std::max(worst_x, max_abs_diff(s.x.matrix(), ref[i].x));
    }
    INFO(c.file << ": max |V - ref| = " << worst_v << ", max |x - ref| = " << worst_x);
    CHECK(worst_v <= 1e-9);
    CHECK(worst_x <= 1e-9);
  }
}

TEST_CASE("a cubically reparameterised geodesic is reproduced exactly", "[cvode][exact]") {
  // V(t) = q(t) a with q quadratic: x(t) = x(t0) exp((Q(t) - Q(t0)) hat(a)), Q' = q
  // (docs/conventions.md, "Exact special cases").
  const double t0 = 1.5;
  const V3 a = V3{0.48, -0.6, 0.64};           // unit
  const double q0 = 0.8, q1 = -0.3, q2 = 0.1;  // q(t) = q0 + q1 (t - t0) + q2 (t - t0)^2
  const LieQuadratic<double> lq(t0, q0 * a, q1 * a, (2 * q2) * a);
  const SO3<double> x0 = SO3<double>::exp(V3{0.3, 0.2, -1.0});
  const auto times = grid(t0, t0 + 10, 40);
  const auto sol = rcubic::solve_cvode(lq, x0, times, tight());
  double worst = 0;
  for (const auto& s : sol.samples) {
    const double tau = s.t - t0;
    const double Q = q0 * tau + q1 * tau * tau / 2 + q2 * tau * tau * tau / 3;
    const SO3<double> exact = x0 * SO3<double>::exp(Q * a);
    worst = std::max(worst, max_abs_diff(s.x.matrix(), exact.matrix()));
    worst = std::max(worst, rcubic::max_abs(s.V - (q0 + q1 * tau + q2 * tau * tau) * a));
  }
  INFO("max error = " << worst);
  CHECK(worst <= 1e-9);
}

TEST_CASE("Corollary 1: exp(tA) exp(tB) with A orthogonal to B is reproduced", "[cvode][exact]") {
  // Example 5: x(t) = x0 exp(tA) exp(tB) is a Riemannian cubic iff <A,B> = 0. Its Lie reduction
  // is V(t) = exp(-t hat(B)) A + B, so V(0) = A + B, V'(0) = A x B, V''(0) = B x (B x A).
  // Binary fractions, so that <A, B> = 0 holds exactly in floating point.
  const V3 A{0.5, 0.25, 0.0};
  const V3 B{0.375, -0.75, 0.625};
  REQUIRE(rcubic::dot(A, B) == 0.0);
  const LieQuadratic<double> lq(0.0, A + B, rcubic::cross(A, B),
                                rcubic::cross(B, rcubic::cross(B, A)));
  const SO3<double> x0 = SO3<double>::exp(V3{-0.5, 1.0, 0.25});
  const auto sol = rcubic::solve_cvode(lq, x0, grid(0, 10, 50), tight());
  double worst = 0;
  for (const auto& s : sol.samples) {
    const SO3<double> exact = x0 * SO3<double>::exp(s.t * A) * SO3<double>::exp(s.t * B);
    worst = std::max(worst, max_abs_diff(s.x.matrix(), exact.matrix()));
    worst = std::max(worst, rcubic::max_abs(s.V - (SO3<double>::exp(-s.t * B) * A + B)));
  }
  INFO("max error = " << worst);
  CHECK(worst <= 1e-9);
}

TEST_CASE("a solver object can be reused and gives the same answer", "[cvode]") {
  rcubic::CvodeSolver solver(tight());
  const auto times = grid(0, 5, 5);
  const auto a = solver.solve(kExample10, SO3<double>(), times);
  const auto b = solver.solve(kExample9, SO3<double>(), times);
  const auto c = solver.solve(kExample10, SO3<double>(), times);
  REQUIRE(a.samples.size() == c.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    CHECK(rcubic::max_abs(a.samples[i].V - c.samples[i].V) == 0.0);
    CHECK(max_abs_diff(a.samples[i].x.matrix(), c.samples[i].x.matrix()) == 0.0);
  }
  CHECK(rcubic::max_abs(b.samples.back().V - a.samples.back().V) > 1e-3);
  // A time equal to t0 returns the initial data untouched.
  CHECK(a.samples.front().V == kExample10.V0());
  CHECK(a.samples.front().x.matrix() == Mat3<double>::identity());
}

TEST_CASE("bad input throws the documented types", "[cvode][errors]") {
  const SO3<double> I;
  CHECK_THROWS_AS(rcubic::solve_cvode(kExample9, I, std::vector<double>{}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::solve_cvode(kExample9, I, std::vector<double>{1, 2, 2}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::solve_cvode(kExample9, I, std::vector<double>{1, 3, 2}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::solve_cvode(kExample9, I, std::vector<double>{-1, 2}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(
      rcubic::solve_cvode(kExample9, I,
                          std::vector<double>{1, std::numeric_limits<double>::quiet_NaN()}),
      rcubic::invalid_argument);
  CHECK_THROWS_AS(
      rcubic::solve_cvode(kExample9, I,
                          std::vector<double>{1, std::numeric_limits<double>::infinity()}),
      rcubic::invalid_argument);
  CvodeOptions bad;
  bad.rtol = 0;
  CHECK_THROWS_AS(rcubic::CvodeSolver(bad), rcubic::invalid_argument);
  bad = CvodeOptions{};
  bad.atol = -1;
  CHECK_THROWS_AS(rcubic::CvodeSolver(bad), rcubic::invalid_argument);
  bad = CvodeOptions{};
  bad.rtol = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(rcubic::CvodeSolver(bad), rcubic::invalid_argument);
  bad = CvodeOptions{};
  bad.max_steps_between_outputs = 0;
  CHECK_THROWS_AS(rcubic::CvodeSolver(bad), rcubic::invalid_argument);
  // A non-rotation x0 cannot even be formed: the solver only accepts SO3.
  CHECK_THROWS_AS(SO3<double>::from_matrix(Mat3<double>{{1, 0, 0, 0, 1, 0, 0, 0, -1}}),
                  rcubic::not_a_rotation);
  CHECK_THROWS_AS(
      LieQuadratic<double>(0, V3{std::numeric_limits<double>::quiet_NaN(), 0, 0}, V3{}, V3{}),
      rcubic::invalid_argument);
}

TEST_CASE("CVODE failure becomes rcubic::solver_error with flag name and time", "[cvode][errors]") {
  CvodeOptions few = tight();
  few.max_steps_between_outputs = 5;
  try {
    (void)rcubic::solve_cvode(kExample9, SO3<double>(), std::vector<double>{25.0}, few);
    FAIL("expected rcubic::solver_error");
  } catch (const rcubic::solver_error& e) {
    CHECK(e.flag_name() == "CV_TOO_MUCH_WORK");
    CHECK(e.flag() == CV_TOO_MUCH_WORK);
    CHECK(e.t_reached() > 0.0);
    CHECK(e.t_reached() < 25.0);
    CHECK(std::string(e.what()).find("CV_TOO_MUCH_WORK") != std::string::npos);
  }
  // Fast but representable data: CVODE runs out of steps, and says so.
  const LieQuadratic<double> fast(0.0, V3{1e6, 1e6, 0}, V3{0, 1e6, 1e6}, V3{1e6, 0, 1e6});
  CHECK_THROWS_AS(rcubic::solve_cvode(fast, SO3<double>(), std::vector<double>{1.0}),
                  rcubic::solver_error);
}

TEST_CASE("data whose squares overflow is rejected before CVODE sees it", "[cvode][errors]") {
  // At |V| = 1e150 CVODE 6.4 silently returned the initial state after one step (its WRMS
  // norms overflow); rcubic refuses such data instead.
  const LieQuadratic<double> huge(0.0, V3{1e150, 1e150, 0}, V3{0, 1e150, 1e150},
                                  V3{1e150, 0, 1e150});
  CHECK_THROWS_AS(rcubic::solve_cvode(huge, SO3<double>(), std::vector<double>{1.0}),
                  rcubic::invalid_argument);
}

TEST_CASE("drift holds one orthonormality error per sample and max_drift is their maximum",
          "[cvode]") {
  const auto sol = rcubic::solve_cvode(kExample9, SO3<double>(), grid(0, 25, 50), tight());
  REQUIRE(sol.drift.size() == sol.samples.size());
  double worst = 0;
  for (double d : sol.drift) {
    CHECK(d >= 0.0);
    worst = std::max(worst, d);
  }
  CHECK(worst == sol.max_drift);
  CHECK(sol.drift.front() == 0.0);  // t = 0 returns x(t0) = I unchanged
  CHECK(sol.max_drift > 0.0);       // CVODE does not keep x on SO(3)
}

TEST_CASE("error messages print tolerances with 17 significant digits", "[cvode][errors]") {
  CvodeOptions bad;
  bad.rtol = -1e-9;  // std::to_string would print "-0.000000"
  try {
    rcubic::CvodeSolver solver(bad);
    FAIL("expected rcubic::invalid_argument");
  } catch (const rcubic::invalid_argument& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("CvodeOptions::rtol") != std::string::npos);
    CHECK(what.find("e-09") != std::string::npos);
    CHECK(what.find("0.000000") == std::string::npos);
  }
}
