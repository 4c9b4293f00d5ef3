// Regressions of the geometric integrator (rcubic/integrators/geometric.hpp) found by
// tests/fuzz/fuzz_geometric.
#include <catch2/catch.hpp>

#include <rcubic/integrators/geometric.hpp>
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

// fuzz_geometric (seed 1, after the merge with main): one fixed step of h = 1.1e-174 from
// finite data with |V| = 8e283 gave finite V, V', V'' but V''' = V'' x V = inf in the sample.
// The fixed driver checked the state after every step, not the V''' its samples report.
TEST_CASE("regression: solve_geometric_fixed rejects a step whose V''' overflows",
          "[regression][geometric]") {
  const rcubic::LieQuadratic<double> lq(
      -1.3469447967140751e-284, V3{1.005, 8.0298913057933272e+283, 1.6787900354190665e+174},
      V3{-8.125, 0, 2.2250738585072014e-308},
      V3{2.2250738585072014e-308, 2.2250738585072014e-308, 7.8248595266147437e-317});
  const auto x0 = rcubic::SO3<double>::exp(V3{0, 0, 0.25});
  const std::vector<double> times{1.1371428596115548e-174};
  rcubic::GeometricFixedOptions<double> opt;
  opt.max_steps_between_outputs = 2000;
  try {
    (void)rcubic::solve_geometric_fixed(lq, x0, times, opt);
    FAIL("no exception");
  } catch (const rcubic::integration_error& e) {
    CHECK(e.failure() == rcubic::IntegrationFailure::non_finite_state);
  }
}
