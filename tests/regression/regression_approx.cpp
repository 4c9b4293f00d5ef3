// Regressions of NearlyGeodesic (rcubic/approx.hpp) found by tests/fuzz/fuzz_approx. Each case
// returned a NaN, an inf or an out-of-range value before its fix ("No NaN ever leaves the
// library silently", docs/architecture.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/approx.hpp>

using rcubic::LieQuadratic;
using rcubic::NearlyGeodesic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

const LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                      V3{0.0125, 0.0125, 0.0125});

bool finite_jet(const rcubic::Vec3Jet<double, 5>& j) {
  for (const auto& v : j.d) {
    if (!rcubic::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

// Y1_jet and Y2_jet skipped the overflow check of V1_jet and V2_jet: at t = 1e300 they returned
// inf/NaN (and error_estimate(t).velocity = |Y2(t)|/2 with them).
TEST_CASE("regression: Y1_jet and Y2_jet throw invalid_argument where they overflow",
          "[regression][approx]") {
  const NearlyGeodesic<double> ng(kExample10, SO3<double>());
  CHECK(finite_jet(ng.Y1_jet(10.0)));
  CHECK(finite_jet(ng.Y2_jet(10.0)));
  for (double t : {1e300, -1e300, 1e160}) {
    CAPTURE(t);
    CHECK_THROWS_AS(ng.Y1_jet(t), rcubic::invalid_argument);
    CHECK_THROWS_AS(ng.Y2_jet(t), rcubic::invalid_argument);
    CHECK_THROWS_AS(ng.V2_jet(t), rcubic::invalid_argument);  // already did
  }
}

// beta() = |B| squared a finite B: with d = 1e-80 and |V''(t0)_perp| = 1, B = 1e160 is finite
// but beta() returned inf. Construction already rejected a non-finite B as "d too small".
TEST_CASE("regression: a B whose square overflows is rejected as d too small",
          "[regression][approx]") {
  const LieQuadratic<double> lq(0.0, V3{1e-80, 0, 0}, V3{0, 0, 0}, V3{0, 1, 0});
  CHECK_THROWS_AS(NearlyGeodesic<double>(lq, SO3<double>()), rcubic::degenerate_input);
  const LieQuadratic<double> fine(0.0, V3{1e-60, 0, 0}, V3{0, 0, 0}, V3{0, 1, 0});
  const NearlyGeodesic<double> ng(fine, SO3<double>());
  CHECK(ng.beta() == Approx(1e120));
}

// With |V''(t0)_perp| = 1e-170 its square underflows to 0, so Theorem 4 treated beta as 0
// (gamma, rho, x threw degenerate_input) while beta() = |B| = 1e-170 / d^2 reported 1e-150. A
// perpendicular part whose square underflows is now flushed to zero: beta() = 0 and B() = 0,
// consistently.
TEST_CASE("regression: beta() is 0 exactly when Theorem 4 reports beta = 0",
          "[regression][approx]") {
  const LieQuadratic<double> lq(0.0, V3{1e-10, 0, 0}, V3{0, 1e-12, 0}, V3{2e-11, 1e-170, 0});
  const NearlyGeodesic<double> ng(lq, SO3<double>());
  CHECK_THROWS_AS(ng.gamma(), rcubic::degenerate_input);
  CHECK_THROWS_AS(ng.x(1.0), rcubic::degenerate_input);
  CHECK(ng.beta() == 0);
  CHECK(rcubic::norm(ng.B()) == 0);
  CHECK(rcubic::isfinite(ng.V2(1.0)));
}

// gamma() is documented in [0, 2 pi), but atan2 slightly below 0 plus 2 pi rounds to 2 pi.
TEST_CASE("regression: gamma() < 2 pi when atan2 is a tiny negative angle",
          "[regression][approx]") {
  // D = e1: F1 = e2, F2 = e3, B = -V''_perp / d^2 = (1, -1e-20) in the basis F1, F2.
  const LieQuadratic<double> lq(0.0, V3{1, 0, 0}, V3{0, 0.1, 0}, V3{0, -1, 1e-20});
  const NearlyGeodesic<double> ng(lq, SO3<double>());
  const double g = ng.gamma();
  CHECK(g >= 0);
  CHECK(g < 2 * 3.141592653589793);
  CHECK(std::abs(std::remainder(g, 2 * 3.141592653589793)) <= 1e-15);
}

// phi() returned NaN when its scale sqrt(c) / (d |y2|^2) overflowed (d = 1e-20, |y2| = 1e-155),
// and rho() = -2 c2 / (d^2 beta) returned -inf for c2 = 5e299, beta = 1e-100 (such data is now
// rejected at construction; c2 = 5e153, beta = 1e-160 still overflows rho). Both now throw:
// phi invalid_argument (the approximant overflows, as x does), rho degenerate_input (beta is
// too small for rho to exist in double).
TEST_CASE("regression: phi() and rho() throw instead of returning NaN or inf",
          "[regression][approx]") {
  const LieQuadratic<double> tiny_d(0.0, V3{1e-20, 0, 0}, V3{0, 0, 1e-30}, V3{0, 1e-155, 0});
  const NearlyGeodesic<double> a(tiny_d, SO3<double>());
  CHECK_THROWS_AS(a.phi(1.0), rcubic::invalid_argument);
  CHECK_FALSE(a.try_x(1.0).has_value());

  const LieQuadratic<double> big_c2(0.0, V3{1, 0, 0}, V3{0, 0.1, 0}, V3{1e154, 1e-160, 0});
  const NearlyGeodesic<double> b(big_c2, SO3<double>());
  CHECK_THROWS_AS(b.rho(), rcubic::degenerate_input);
  const LieQuadratic<double> ok(0.0, V3{1, 0, 0}, V3{0, 0.1, 0}, V3{0.02, 0.01, 0});
  CHECK(NearlyGeodesic<double>(ok, SO3<double>()).rho() == Approx(-2.0));
}

// The exact branch for a cubically reparameterised geodesic (V, V', V'' parallel) had no
// overflow check: x_angular_velocity(1e200) returned inf and x(1e200) NaN.
TEST_CASE("regression: the geodesic branch of x and x_angular_velocity throws on overflow",
          "[regression][approx]") {
  const LieQuadratic<double> geodesic(0.0, V3{0, 0, 1}, V3{0, 0, 0.1}, V3{0, 0, 0.01});
  const NearlyGeodesic<double> ng(geodesic, SO3<double>());
  REQUIRE(ng.is_reparameterised_geodesic());
  CHECK(rcubic::isfinite(ng.x(10.0).matrix()));
  CHECK_THROWS_AS(ng.x(1e200), rcubic::invalid_argument);
  CHECK_FALSE(ng.try_x(1e200).has_value());
  CHECK_THROWS_AS(ng.x_angular_velocity(1e200), rcubic::invalid_argument);
}

// fuzz_approx: data with components near 1e308 (finite, so LieQuadratic accepts it) gave
// A0() = inf (y0 - B and its lift to E^3 overflow), error_estimate(t).velocity = inf
// (|V''(t0)| = 1.8e159) and attitude = inf (|V'(t0)| = 3.9e231). Every constant of the
// approximants squares the data, so data whose squares overflow is now rejected at
// construction with invalid_argument, as CvodeSolver::solve does.
TEST_CASE("regression: NearlyGeodesic rejects data whose squares overflow",
          "[regression][approx]") {
  const LieQuadratic<double> a0_overflow(0.0, V3{-3e-206, -1.7976931348623157e308, -3e-206},
                                         V3{1.7976931348623157e308, 3.6e30, 8.75},
                                         V3{8.75, 8.75, 8.75});
  CHECK_THROWS_AS(NearlyGeodesic<double>(a0_overflow, SO3<double>(), V3{8.75, 8.75, 8.75}),
                  rcubic::invalid_argument);
  const LieQuadratic<double> big_ddV(8.8e-280, V3{0, 1.0000000000003411, 1.44e-276},
                                     V3{1.26e-321, 1, 0}, V3{7.97e-320, 1.76e159, 3.58e30});
  CHECK_THROWS_AS(NearlyGeodesic<double>(big_ddV, SO3<double>()), rcubic::invalid_argument);
  const LieQuadratic<double> big_dV(0.0, V3{2e-320, 1.8e-307, -13}, V3{7.2e-308, -3.9e231, 0},
                                    V3{1, 0, 0});
  CHECK_THROWS_AS(NearlyGeodesic<double>(big_dV, SO3<double>()), rcubic::invalid_argument);
  // Below the limit the data is accepted and every parameter is finite.
  const LieQuadratic<double> large(0.0, V3{1e150, 0, 0}, V3{0, 1e150, 0}, V3{0, 0, 1e150});
  const NearlyGeodesic<double> ng(large, SO3<double>());
  CHECK(rcubic::isfinite(ng.A0()));
  CHECK(rcubic::isfinite(ng.A1()));
  CHECK(rcubic::isfinite(ng.B()));
}

// fuzz_approx (seed 1, after the merge with main): |V| = 5.8e-50 and |V''_perp| = 1.4e-150,
// so the phi^ scale sqrt(c) / (d |y2|^2) overflows at construction. x(t) and phi(t) threw,
// but error_estimate(t0).attitude was NaN (zero quadrature weights times an infinite phi^').
TEST_CASE("regression: error_estimate throws where the phi scale overflows",
          "[regression][approx]") {
  const LieQuadratic<double> lq(0.0, V3{-5.8025197784589778e-50, 1e-150, 1e-150},
                                V3{0, 0, 0.099999964237213135},
                                V3{-5.8025168836547905e-50, 1e-150, 1e-150});
  const auto x0 = SO3<double>::exp(V3{1e-150, 1e-150, 0.5});
  const NearlyGeodesic<double> ng(lq, x0);
  CHECK(rcubic::isfinite(ng.V2(0.0)));
  CHECK_THROWS_AS(ng.x(0.0), rcubic::invalid_argument);
  for (double t : {0.0, 1e-3, 1.0}) {
    CAPTURE(t);
    CHECK_THROWS_AS(ng.error_estimate(t), rcubic::invalid_argument);
  }
}

// fuzz_approx (seed 1): V''(t0) = (-2e-85, 9.6e113, 1.5e-47) about D = (6.75, 6.75, 6.75) gives
// a finite Y2(t) whose norm overflows at t = 1e-3 already: error_estimate(t).velocity = inf.
TEST_CASE("regression: error_estimate throws where the norm of Y2 overflows",
          "[regression][approx]") {
  const LieQuadratic<double> lq(
      0.0, V3{3.4732827106519577e-310, 8.9011298367257462e-306, -6.7968610898380287e-320},
      V3{6.3659873728958169e-313, 0, 0},
      V3{-2.1716258580568247e-85, 9.5999145507812504e+113, 1.5197906159128558e-47});
  const NearlyGeodesic<double> ng(lq, SO3<double>::exp(V3{6.75, 6.75, 0.5}), V3{6.75, 6.75, 6.75});
  CHECK(ng.error_estimate(0.0).velocity == 0.0);
  for (double t : {1e-3, 1.0, 6.75}) {
    CAPTURE(t);
    CHECK_THROWS_AS(ng.error_estimate(t), rcubic::invalid_argument);
  }
}
