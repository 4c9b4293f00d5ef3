// Theorem 4 and Lemma 1: x^, its angular velocity, the exact reparameterised-geodesic branch.
#include <catch2/catch.hpp>

#include <cmath>
#include <rcubic/approx.hpp>
#include <rcubic/integrators/cvode.hpp>
#include <vector>

using rcubic::LieQuadratic;
using rcubic::Mat3;
using rcubic::NearlyGeodesic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

double frobenius_distance(const Mat3<double>& a, const Mat3<double>& b) {
  return rcubic::frobenius_norm(a - b);
}

rcubic::CvodeOptions tight() {
  rcubic::CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  return o;
}

const LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                      V3{0.0125, 0.0125, 0.0125});

}  // namespace

TEST_CASE("Lemma 1 with the exact V reproduces the integrated x", "[theorem4][lemma1]") {
  // x(t) = x(t0) y(t0)^T y(t), y = R_phi S(V'', V'''), phi = sqrt(c) int (c - <C, V''>) / |V'''|^2,
  // with V from CVODE and phi by composite Gauss-Legendre quadrature over the CVODE samples.
  struct Data {
    const char* name;
    LieQuadratic<double> lq;
    SO3<double> x0;
  };
  const std::vector<Data> data{{"Example 10", kExample10, SO3<double>()},
                               {"oblique",
                                LieQuadratic<double>(0.7, V3{0.55, -1.33, 0.9},
                                                     V3{0.02, 0.01, -0.03}, V3{-0.01, 0.02, 0.015}),
                                SO3<double>::exp(V3{0.4, -1.1, 0.3})}};
  static const double xg[3] = {-0.774596669241483377035853079956, 0.0,
                               0.774596669241483377035853079956};
  static const double wg[3] = {0.555555555555555555555555555556, 0.888888888888888888888888888889,
                               0.555555555555555555555555555556};
  for (const auto& dset : data) {
    const double t0 = dset.lq.t0();
    const int panels = 400;
    const double T = 10.0, h = T / panels;
    std::vector<double> times;
    for (int p = 0; p < panels; ++p) {
      for (double x : xg)
        times.push_back(t0 + (p + 0.5) * h + 0.5 * h * x);
      times.push_back(t0 + (p + 1) * h);
    }
    const auto sol = rcubic::solve_cvode(dset.lq, dset.x0, times, tight());
    const double c = dset.lq.c();
    const V3 C = dset.lq.C();
    const auto y_at = [&](const rcubic::CubicState<double>& s, double phi) {
      const auto f = rcubic::frame(s.ddV, s.dddV);
      return rcubic::rotation_R(std::cos(phi), std::sin(phi)) * f.matrix();
    };
    const auto f0 = rcubic::frame(dset.lq.ddV0(), dset.lq.dddV0());
    const Mat3<double> offset = dset.x0.matrix() * f0.matrix().transpose();
    double phi = 0, worst = 0;
    for (int p = 0; p < panels; ++p) {
      for (int q = 0; q < 3; ++q) {
        const auto& s = sol.samples[static_cast<std::size_t>(4 * p + q)];
        phi += 0.5 * h * wg[q] * std::sqrt(c) * (c - rcubic::dot(C, s.ddV)) /
               rcubic::squared_norm(s.dddV);
      }
      const auto& end = sol.samples[static_cast<std::size_t>(4 * p + 3)];
      worst = std::max(worst, frobenius_distance(offset * y_at(end, phi), end.x.matrix()));
    }
    INFO(dset.name << ": max ||x_Lemma1 - x_CVODE||_F over 10 time units = " << worst);
    CHECK(worst <= 1e-8);
  }
}

TEST_CASE("x^ starts at x(t0) and is a rotation and matches an independent script on Example 10",
          "[theorem4]") {
  const SO3<double> x0 = SO3<double>::exp(V3{0.2, 0.5, -0.3});
  const NearlyGeodesic<double> ng(kExample10, x0, V3{1, 0, 0});
  // x^(t0) = x0 y^(t0)^T y^(t0): two 3x3 products of orthonormal matrices, each entry within
  // about 3 eps, so the Frobenius distance is within 2 * 3 * 3 eps = 18 eps.
  CHECK(frobenius_distance(ng.x(0.0).matrix(), x0.matrix()) <= 18 * 2.22e-16);
  CHECK(ng.phi(0.0) == 0.0);
  for (double t : {0.5, 3.0, 9.0}) {
    CHECK(SO3<double>::orthonormality_error(ng.x(t).matrix()) <= 1e-14);
  }
  // x(t) = x(t0) exp(...) structure: x^ with x0 is x0 times x^ with the identity.
  const NearlyGeodesic<double> ni(kExample10, SO3<double>(), V3{1, 0, 0});
  CHECK(frobenius_distance(ng.x(2.5).matrix(), (x0 * ni.x(2.5)).matrix()) <= 1e-14);
  // Frobenius errors at t = 1, 4, 6 (delta 0.05), printed by tests/data/theorem4_example10.py:
  // x^ from the Y1, Y2 ODEs, the corrected frame and the printed phi^, x from scipy's DOP853.
  const std::vector<double> times{1.0, 4.0, 6.0};
  const auto sol = rcubic::solve_cvode(kExample10, SO3<double>(), times, tight());
  const double expected[3] = {2.70e-3, 3.69e-2, 2.40e-1};  // tests/data/theorem4_example10.py
  for (std::size_t i = 0; i < 3; ++i) {
    const double err = frobenius_distance(ni.x(times[i]).matrix(), sol.samples[i].x.matrix());
    INFO("t = " << times[i] << ": ||x - x^||_F = " << err);
    CHECK(err == Approx(expected[i]).epsilon(0.01));
  }
}

TEST_CASE("the angular velocity of x^ is the derivative of x^", "[theorem4]") {
  const LieQuadratic<double> lq(0.7, V3{0.55, -1.33, 0.9}, V3{0.02, 0.01, -0.03},
                                V3{-0.01, 0.02, 0.015});
  const NearlyGeodesic<double> ng(lq, SO3<double>::exp(V3{1, 2, 0.5}), V3{0.51, -1.36, 0.85});
  for (double t : {0.71, 1.5, 2.9, 5.0}) {
    // Central difference of the body angular velocity: vee(log(x(t-h)^T x(t+h))) / (2h).
    const double h = 1e-4;
    const V3 fd = (ng.x(t - h).inverse() * ng.x(t + h)).log() / (2 * h);
    const V3 w = ng.x_angular_velocity(t);
    INFO("t = " << t << ": |Omega^ - finite difference| = " << rcubic::norm(w - fd));
    CHECK(rcubic::norm(w - fd) <= 1e-8 * rcubic::norm(w));
  }
}

TEST_CASE("a cubically reparameterised geodesic is returned exactly", "[theorem4][exact]") {
  const V3 a{0.48, -0.6, 0.64};
  const double t0 = -1.0;
  const LieQuadratic<double> lq(t0, 0.9 * a, -0.2 * a, 0.06 * a);
  const SO3<double> x0 = SO3<double>::exp(V3{0.1, 0.2, 0.3});
  // D need not be parallel to the data: x^ is exact regardless (V^1, V^2 are approximants).
  for (const V3& D : {V3{0.9 * a}, V3{1.0, 0.0, 0.0}}) {
    const NearlyGeodesic<double> ng(lq, x0, D);
    CHECK(ng.is_reparameterised_geodesic());
    for (double tau : {0.5, 2.0, 7.0}) {
      const double Q = 0.9 * tau - 0.1 * tau * tau + 0.01 * tau * tau * tau;
      const SO3<double> exact = x0 * SO3<double>::exp(Q * a);
      CHECK(frobenius_distance(ng.x(t0 + tau).matrix(), exact.matrix()) <= 1e-14);
      CHECK(rcubic::norm(ng.x_angular_velocity(t0 + tau) -
                         (0.9 - 0.2 * tau + 0.03 * tau * tau) * a) <= 1e-15);
      CHECK(ng.error_estimate(t0 + tau).attitude == 0.0);
    }
  }
  // V^1 = V^2 = V exactly when D is parallel to the data too.
  const NearlyGeodesic<double> par(lq, x0, 0.9 * a);
  CHECK(rcubic::norm(par.V2(t0 + 3.0) - (0.9 - 0.6 + 0.27) * a) <= 1e-15);
}

TEST_CASE("the frame of Definition 3 is undefined for parallel vectors", "[theorem4][errors]") {
  CHECK_THROWS_AS(rcubic::frame(V3{1, 2, 3}, V3{2, 4, 6}), rcubic::undefined_frame);
  CHECK_THROWS_AS(rcubic::frame(V3{0, 0, 0}, V3{1, 0, 0}), rcubic::undefined_frame);
  CHECK_THROWS_AS(rcubic::frame(V3{1, 0, 0}, V3{0, 0, 0}), rcubic::undefined_frame);
  CHECK_FALSE(rcubic::try_frame(V3{1, 2, 3}, V3{2, 4, 6 + 1e-12}).has_value());
  const auto f = rcubic::frame(V3{0, 0, 2}, V3{3, 0, 1});
  CHECK(f.matrix() == Mat3<double>::identity());  // W3 = e3, W1 = e1, W2 = e2
  CHECK(f.n == 3.0);
  CHECK(f.x1_norm == 2.0);
}
