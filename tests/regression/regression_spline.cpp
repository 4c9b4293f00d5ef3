// Regressions of the splines (rcubic/spline.hpp) found by tests/fuzz/fuzz_rcubic_spline.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <rcubic/spline.hpp>
#include <vector>

// Keyframes at t = 5 and t = 1e19 (a half turn about x): Newton converged, but J, summed from
// the step polynomials in powers of the 1e19-long step, was 0 * inf = NaN and the tool printed
// energy=-nan. The solve then threw invalid_argument (J not representable). J is now summed
// without powers of the step length (step_energy, Horner's rule), and it is representable:
// the natural spline through two keyframes is the geodesic at constant speed, J = 0 (|V'| is
// at rounding level against the scale pi / h^2 ~ 3e-38 of a bent cubic, J ~ 1e-57), which
// passes through the quarter turn at the midpoint.
TEST_CASE("regression: a spline over a 1e19-long interval has a finite energy and not J = NaN",
          "[regression][spline]") {
  const std::vector<double> t{5.0, 1e19};
  const std::vector<std::array<double, 4>> q{{1, 0, 0, 0}, {0, 1, 0, 0}};
  const auto keys = rcubic::keyframes_from_quaternions(t, q);
  const rcubic::CubicSpline s(keys, rcubic::EndCondition::natural(),
                              rcubic::EndCondition::natural());
  CHECK(std::isfinite(s.energy()));
  CHECK(s.energy() >= 0);
  CHECK(s.energy() <= 1e-70);
  const auto mid = s.evaluate(0.5 * (t[0] + t[1]));
  const auto qm = mid.x.unit_quaternion();
  const double half = std::sqrt(0.5);  // exp of a quarter turn about x: (cos pi/4, sin pi/4, 0, 0)
  CHECK(std::abs(std::abs(qm.w) - half) <= 1e-12);
  CHECK(std::abs(std::abs(qm.x) - half) <= 1e-12);
  CHECK(std::abs(qm.y) + std::abs(qm.z) <= 1e-12);
  const double speed = M_PI / (t[1] - t[0]);
  CHECK(std::abs(std::abs(mid.V[0]) - speed) <= 1e-12 * speed);
}
