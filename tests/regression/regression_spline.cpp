// Regressions of the splines (rcubic/spline.hpp) found by tests/fuzz/fuzz_rcubic_spline.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <rcubic/spline.hpp>
#include <vector>

// Keyframes at t = 5 and t = 1e19 (a half turn): Newton converged, but J, summed from the
// step polynomials in powers of the 1e19-long step, was 0 * inf = NaN and the tool printed
// energy=-nan. Now the solve throws invalid_argument instead of returning a NaN energy.
TEST_CASE("regression: a spline whose energy is not representable throws instead of J = NaN",
          "[regression][spline]") {
  const std::vector<double> t{5.0, 1e19};
  const std::vector<std::array<double, 4>> q{{1, 0, 0, 0}, {0, 1, 0, 0}};
  const auto keys = rcubic::keyframes_from_quaternions(t, q);
  CHECK_THROWS_AS(
      rcubic::CubicSpline(keys, rcubic::EndCondition::natural(), rcubic::EndCondition::natural()),
      rcubic::invalid_argument);
}
