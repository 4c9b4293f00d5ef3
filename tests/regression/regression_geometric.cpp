// Regressions of the geometric integrator (rcubic/geometric.hpp) found by
// tests/fuzz/fuzz_geometric.
#include <catch2/catch.hpp>

#include <rcubic/geometric.hpp>
#include <vector>

using V3 = rcubic::Vec3<double>;

// solve_geometric_fixed returned V''' = V'' x V = inf in the sample of an output time equal to
// t0 (no step is taken there, so the non-finite-state check never ran), for finite data whose
// product overflows. The adaptive driver already checked f(y0); now both report
// integration_error(non_finite_state) at t0.
TEST_CASE("regression: solve_geometric_fixed rejects initial data whose V''' overflows",
          "[regression][geometric]") {
  const rcubic::LieQuadratic<double> lq(0.0, V3{1.3e241, 14.25, 14.25}, V3{14.25, -1, 0},
                                        V3{14.25, 1e150, 14.25});
  const std::vector<double> at_t0{0.0}, later{0.0, 1.0};
  for (const auto& times : {at_t0, later}) {
    try {
      (void)rcubic::solve_geometric_fixed(lq, rcubic::SO3<double>(), times);
      FAIL("no exception");
    } catch (const rcubic::integration_error& e) {
      CHECK(e.failure() == rcubic::IntegrationFailure::non_finite_state);
      CHECK(e.t_reached() == 0.0);
    }
    CHECK_THROWS_AS(rcubic::solve_geometric_adaptive(lq, rcubic::SO3<double>(), times),
                    rcubic::integration_error);
  }
}
