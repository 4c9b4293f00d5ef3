// Convergence orders of Theorems 2, 3 and 4 from least-squares slopes of log(error) against
// log(delta), errors against CVODE at rtol 1e-12; and the error indicator on the same ladder.
#include <catch2/catch.hpp>

#include <cmath>
#include <rcubic/approx.hpp>
#include <rcubic/cvode.hpp>
#include <vector>

using rcubic::LieQuadratic;
using rcubic::NearlyGeodesic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

const std::vector<double> kDeltas{0.1, 0.05, 0.025, 0.0125, 0.00625};

struct Family {
  const char* name;
  double t0;
  SO3<double> x0;
  V3 D;
  V3 a, b, c;  // V(t0) = D + delta a, V'(t0) = delta b, V''(t0) = delta c
  double span;
};

std::vector<Family> families() {
  return {
      // Example 10, eq. (17): V(0) = (1,0,0) + delta (0,1,0), V'(0) = delta (0,0,1)/2,
      // V''(0) = delta (1,1,1)/4, x(0) = I, D = (1,0,0).
      {"Example 10", 0.0, SO3<double>(), V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 0.5},
       V3{0.25, 0.25, 0.25}, 6.0},
      // Our own: t0 != 0, x(t0) != I, D off the axes.
      {"oblique", 0.7, SO3<double>::exp(V3{0.4, -1.1, 0.3}), 1.7 * V3{0.3, -0.8, 0.5},
       V3{0.3, 0.5, -0.2}, V3{0.2, -0.4, 0.3}, V3{-0.3, 0.2, 0.4}, 6.0},
  };
}

struct Errors {
  double v1 = 0, v2 = 0, x = 0;
};

/// CVODE at rtol 1e-12 from the family's data at this delta: the true cubic at `times`.
rcubic::CvodeSolution true_cubic(const LieQuadratic<double>& lq, const Family& f,
                                 const std::vector<double>& times) {
  rcubic::CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  return rcubic::solve_cvode(lq, f.x0, times, o);
}

Errors errors(const Family& f, double delta) {
  const LieQuadratic<double> lq(f.t0, f.D + delta * f.a, delta * f.b, delta * f.c);
  const NearlyGeodesic<double> ng(lq, f.x0, f.D);
  std::vector<double> times;
  for (int i = 1; i <= 60; ++i)
    times.push_back(f.t0 + f.span * i / 60.0);
  const auto sol = true_cubic(lq, f, times);
  Errors e;
  for (const auto& s : sol.samples) {
    e.v1 = std::max(e.v1, rcubic::norm(s.V - ng.V1(s.t)));
    e.v2 = std::max(e.v2, rcubic::norm(s.V - ng.V2(s.t)));
    e.x = std::max(e.x, rcubic::frobenius_norm(s.x.matrix() - ng.x(s.t).matrix()));
  }
  return e;
}

/// Least-squares slope of log(err) against log(delta).
double slope(const std::vector<double>& err) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(err.size());
  for (std::size_t i = 0; i < err.size(); ++i) {
    const double x = std::log(kDeltas[i]), y = std::log(err[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST_CASE("observed orders: V^1 ~ delta^2 and V^2 ~ delta^3 and x^ ~ delta^2",
          "[approx][convergence]") {
  for (const Family& f : families()) {
    std::vector<double> e1, e2, ex;
    for (double delta : kDeltas) {
      const Errors e = errors(f, delta);
      e1.push_back(e.v1);
      e2.push_back(e.v2);
      ex.push_back(e.x);
      UNSCOPED_INFO(f.name << " delta = " << delta << ": max|V - V^1| = " << e.v1
                           << ", max|V - V^2| = " << e.v2 << ", max||x - x^||_F = " << e.x);
    }
    const double s1 = slope(e1), s2 = slope(e2), sx = slope(ex);
    INFO(f.name << ": slopes V^1 " << s1 << ", V^2 " << s2 << ", x^ " << sx);
    CHECK(std::abs(s1 - 2) <= 0.2);
    CHECK(std::abs(s2 - 3) <= 0.3);
    CHECK(std::abs(sx - 2) <= 0.2);
  }
}

TEST_CASE("error_estimate tracks the true error within a factor of 10", "[approx][estimate]") {
  for (const Family& f : families()) {
    for (double delta : kDeltas) {
      const LieQuadratic<double> lq(f.t0, f.D + delta * f.a, delta * f.b, delta * f.c);
      const NearlyGeodesic<double> ng(lq, f.x0, f.D);
      const std::vector<double> times{f.t0 + 0.5, f.t0 + 1.0, f.t0 + 2.5, f.t0 + 4.0, f.t0 + 6.0};
      const auto sol = true_cubic(lq, f, times);
      for (const auto& s : sol.samples) {
        const auto est = ng.error_estimate(s.t);
        const double true_v1 = rcubic::norm(s.V - ng.V1(s.t));
        const double true_v2 = rcubic::norm(s.V - ng.V2(s.t));
        const double true_x = rcubic::frobenius_norm(s.x.matrix() - ng.x(s.t).matrix());
        INFO(f.name << " delta = " << delta << " t = " << s.t << ": velocity estimate "
                    << est.velocity << " vs |V - V^1| " << true_v1 << " (|V - V^2| " << true_v2
                    << "); attitude estimate " << est.attitude << " vs " << true_x);
        CHECK(est.velocity / true_v1 <= 10.0);
        CHECK(est.velocity / true_v1 >= 0.1);
        CHECK(est.velocity >= true_v2);  // conservative for V^2
        CHECK(est.attitude / true_x <= 10.0);
        CHECK(est.attitude / true_x >= 0.1);
      }
    }
  }
}

TEST_CASE("the V^2 error estimate tracks |V - V^2| within a factor of 10", "[approx][estimate]") {
  // velocity2 = |Y3|/6 (the next term of the expansion) against the true |V - V^2| from CVODE
  // at rtol 1e-12, on both delta ladders. CVODE's own error (about 1e-12 |V|) stays below the
  // smallest |V - V^2| here (about 1e-9 at delta = 0.00625, t = t0 + 0.5).
  for (const Family& f : families()) {
    double lo = 1e300, hi = 0;
    for (double delta : kDeltas) {
      const LieQuadratic<double> lq(f.t0, f.D + delta * f.a, delta * f.b, delta * f.c);
      const NearlyGeodesic<double> ng(lq, f.x0, f.D);
      const std::vector<double> times{f.t0 + 0.5, f.t0 + 1.0, f.t0 + 2.5, f.t0 + 4.0, f.t0 + 6.0};
      const auto sol = true_cubic(lq, f, times);
      for (const auto& s : sol.samples) {
        const double est = ng.error_estimate(s.t).velocity2;
        const double true_v2 = rcubic::norm(s.V - ng.V2(s.t));
        const double ratio = est / true_v2;
        lo = std::min(lo, ratio);
        hi = std::max(hi, ratio);
        INFO(f.name << " delta = " << delta << " t = " << s.t << ": V^2 estimate " << est
                    << " vs |V - V^2| " << true_v2);
        CHECK(ratio <= 10.0);
        CHECK(ratio >= 0.1);
      }
    }
    WARN(f.name << ": velocity2 / |V - V^2| in [" << lo << ", " << hi << "]");
  }
}
