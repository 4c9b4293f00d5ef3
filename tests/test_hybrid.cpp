// The hybrid evaluator honours its stated accuracy (against CVODE at rtol 1e-12 or 1e-13), on
// Example 9 over [0, 25], on the Example 10 delta ladder and on nearly geodesic data, and its
// cost rule weighs the closed forms against the integrator's own steps: it integrates where a
// horizon's scan costs more (nearly geodesic data at strict accuracies, dense outputs at
// delta = 0.05), and with the closed forms free it answers from them within the accuracy.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/integrators/hybrid.hpp>
#include <vector>

#include "support/cubic_checks.hpp"

using rcubic::LieQuadratic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

struct Worst {
  double x = 0, V = 0;
};

Worst compare(const LieQuadratic<double>& lq, const SO3<double>& x0,
              const std::vector<double>& times, const rcubic::HybridSolution<double>& got,
              double rtol = 1e-12) {
  rcubic::CvodeOptions o;
  o.rtol = rtol;
  o.atol = rtol / 1000;
  o.max_steps_between_outputs = 1000000;
  const auto ref = rcubic::solve_cvode(lq, x0, times, o);
  const auto d = rcubic::test::max_distance(got.samples, ref.samples);
  return Worst{d.x, d.V};
}

std::vector<double> grid(double a, double b, int n) {
  std::vector<double> t;
  for (int i = 0; i <= n; ++i)
    t.push_back(a + (b - a) * i / n);
  return t;
}

/// Example 10's family at a small delta: nearly geodesic, so the closed forms are trusted far.
LieQuadratic<double> nearly_geodesic(double delta) {
  return LieQuadratic<double>(0.0, V3{1, delta, 0}, V3{0, 0, delta / 2},
                              V3{delta / 4, delta / 4, delta / 4});
}

/// Options whose cost rule takes the closed forms wherever they are trusted (building and
/// answering from them free), so that their answers are tested on any data.
rcubic::HybridOptions<double> closed_forms_free(double accuracy) {
  rcubic::HybridOptions<double> o;
  o.accuracy = accuracy;
  o.costs = rcubic::HybridCosts{
      .construction = 0, .horizon_panel = 0, .closed_form_answer = 0, .integrator_output = 0};
  return o;
}

}  // namespace

TEST_CASE("hybrid: Example 9 over 0 to 25 within the stated accuracy", "[hybrid]") {
  const LieQuadratic<double> ex9(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0},
                                 V3{0.001, -0.005, 0.005});
  const auto times = grid(0, 25, 250);
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    rcubic::HybridOptions<double> opt;
    opt.accuracy = tol;
    const auto sol = rcubic::solve_hybrid(ex9, SO3<double>(), times, opt);
    const Worst w = compare(ex9, SO3<double>(), times, sol);
    INFO("tol " << tol << ": max attitude error " << w.x << ", max velocity error " << w.V
                << "; closed-form answers " << sol.stats.closed_form_answers
                << ", integrator answers " << sol.stats.integrator_answers << ", steps "
                << sol.stats.integrator_steps);
    CHECK(w.x <= tol);
    CHECK(w.V <= tol);
  }
}

TEST_CASE("hybrid: the cost rule weighs the closed forms against the integrator's own steps",
          "[hybrid][cost]") {
  // Nearly geodesic data at strict accuracies: the horizon covers [0, 2] (delta 1e-6) or part
  // of it (delta 1e-5), but its scan costs 6 steps per sixteenth of a radian, and the
  // integrator alone crosses [0.1, 2] in 60 to 190 steps: the rule integrates, with the
  // integrator's own steps (give or take the restarts). With the closed forms free the same
  // outputs come from them (all of them at delta 1e-6). The reference is CVODE at rtol 1e-13
  // (its own error is about 3e-13 here).
  const SO3<double> x0 = SO3<double>::exp(V3{0.3, -0.2, 0.5});
  const auto times = grid(0.1, 2, 19);
  for (const double delta : {1e-5, 1e-6}) {
    for (const double tol : {1e-10, 1e-11}) {
      rcubic::HybridOptions<double> opt;
      opt.accuracy = tol;
      const auto sol = rcubic::solve_hybrid(nearly_geodesic(delta), x0, times, opt);
      rcubic::GeometricAdaptiveOptions<double> alone_options;
      alone_options.rtol = tol / 100;  // the hybrid's integrator
      alone_options.atol = tol / 1e4;
      const auto alone =
          rcubic::solve_geometric_adaptive(nearly_geodesic(delta), x0, times, alone_options);
      const auto free_run =
          rcubic::solve_hybrid(nearly_geodesic(delta), x0, times, closed_forms_free(tol));
      const Worst w = compare(nearly_geodesic(delta), x0, times, sol, 1e-13);
      const Worst wf = compare(nearly_geodesic(delta), x0, times, free_run, 1e-13);
      INFO("delta " << delta << " tol " << tol << ": max attitude error " << w.x << ", velocity "
                    << w.V << "; closed-form answers " << sol.stats.closed_form_answers
                    << ", integrator steps " << sol.stats.integrator_steps << " (alone "
                    << alone.stats.steps << "); closed forms free: errors " << wf.x << ", " << wf.V
                    << ", answers " << free_run.stats.closed_form_answers << ", steps "
                    << free_run.stats.integrator_steps);
      CHECK(w.x <= tol);
      CHECK(w.V <= tol);
      CHECK(sol.stats.closed_form_answers == 0);
      CHECK(static_cast<double>(sol.stats.integrator_steps) <=
            1.05 * static_cast<double>(alone.stats.steps) + 2);
      CHECK(wf.x <= tol);
      CHECK(wf.V <= tol);
      CHECK(free_run.stats.closed_form_answers > 0);
      if (delta == 1e-6) CHECK(free_run.stats.integrator_steps == 0);
    }
  }
  // Dense outputs at delta = 0.05: each closed-form answer costs about an integrator step, and
  // its horizon's scan more. At most one horizon is scanned (where all outputs would be saved
  // if it reached the end: its answers are the outputs within it), and the integrator answers
  // the rest.
  const LieQuadratic<double> readme(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                    V3{0.0125, 0.0125, 0.0125});
  const rcubic::NearlyGeodesic<double> first(readme, SO3<double>());
  const auto dense = grid(0, 10, 1000);
  for (const double tol : {1e-4, 1e-6, 1e-8}) {
    rcubic::HybridOptions<double> opt;
    opt.accuracy = tol;
    const auto sol = rcubic::solve_hybrid(readme, SO3<double>(), dense, opt);
    const double horizon = first.trusted_horizon(tol / 2, 10.0);
    const auto within =
        std::count_if(dense.begin(), dense.end(), [&](double t) { return t <= horizon; });
    INFO("tol " << tol << ": closed-form answers " << sol.stats.closed_form_answers << ", anchors "
                << sol.stats.anchors << ", first horizon " << horizon);
    CHECK(sol.stats.anchors <= 1);
    CHECK(sol.stats.closed_form_answers <= within);
    CHECK(sol.stats.integrator_answers >= static_cast<long>(dense.size()) - within);
  }
}

TEST_CASE("hybrid: the Example 10 delta ladder within the stated accuracy", "[hybrid]") {
  const auto times = grid(0, 10, 200);
  for (double delta : {0.1, 0.05, 0.025, 0.0125, 0.00625}) {
    const LieQuadratic<double> lq(0.0, V3{1, delta, 0}, V3{0, 0, delta / 2},
                                  V3{delta / 4, delta / 4, delta / 4});
    const SO3<double> x0 = SO3<double>::exp(V3{0.3, -0.2, 0.5});
    for (double tol : {1e-5, 1e-7}) {
      rcubic::HybridOptions<double> opt;
      opt.accuracy = tol;
      const auto sol = rcubic::solve_hybrid(lq, x0, times, opt);
      const Worst w = compare(lq, x0, times, sol);
      INFO("delta " << delta << " tol " << tol << ": max attitude error " << w.x << ", velocity "
                    << w.V << "; closed-form answers " << sol.stats.closed_form_answers);
      CHECK(w.x <= tol);
      CHECK(w.V <= tol);
    }
  }
}

TEST_CASE("hybrid: bad options and times are rejected", "[hybrid][errors]") {
  const LieQuadratic<double> lq(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125});
  const std::vector<double> t{0.5, 1.0};
  rcubic::HybridOptions<double> bad;
  bad.accuracy = 0;
  CHECK_THROWS_AS(rcubic::solve_hybrid(lq, SO3<double>(), t, bad), rcubic::invalid_argument);
  bad.accuracy = 1e-20;  // below 1000 eps
  CHECK_THROWS_AS(rcubic::solve_hybrid(lq, SO3<double>(), t, bad), rcubic::invalid_argument);
  bad = {};
  bad.max_window = -1;
  CHECK_THROWS_AS(rcubic::solve_hybrid(lq, SO3<double>(), t, bad), rcubic::invalid_argument);
  bad = {};
  bad.costs.horizon_panel = -1;
  CHECK_THROWS_WITH(rcubic::solve_hybrid(lq, SO3<double>(), t, bad),
                    Catch::Contains("HybridOptions::costs.horizon_panel"));
  bad = {};
  bad.costs.construction = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(rcubic::solve_hybrid(lq, SO3<double>(), t, bad), rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::solve_hybrid(lq, SO3<double>(), std::vector<double>{1.0, 0.5}),
                  rcubic::invalid_argument);
  // beta = 0 (degenerate closed form): the integrator answers everything, still accurately.
  const LieQuadratic<double> nb(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0, 0});
  const auto sol = rcubic::solve_hybrid(nb, SO3<double>(), grid(0, 2, 10));
  CHECK(sol.stats.integrator_answers > 0);
  const Worst w = compare(nb, SO3<double>(), grid(0, 2, 10), sol);
  CHECK(w.x <= 1e-6);
}

TEST_CASE("hybrid: closed_form says which samples came from the closed forms", "[hybrid]") {
  // delta 1e-5 at tol 1e-11: the first horizon (about 0.6) covers part of [0, 2].
  const auto sol = rcubic::solve_hybrid(nearly_geodesic(1e-5), SO3<double>(), grid(0.1, 2, 19),
                                        closed_forms_free(1e-11));
  REQUIRE(sol.closed_form.size() == sol.samples.size());
  const auto closed = std::count(sol.closed_form.begin(), sol.closed_form.end(), true);
  CHECK(closed == sol.stats.closed_form_answers);
  CHECK(static_cast<long>(sol.samples.size()) - closed == sol.stats.integrator_answers);
  CHECK(closed > 0);
  CHECK(closed < static_cast<long>(sol.samples.size()));
}

// One generic check (tests/support/cubic_checks.hpp, written against rcubic::EvaluatedCubic)
// applied to every solver's samples: V'' - V' x V is the constant C of eq. (2), V''' = V'' x V
// (eq. 3), |V''|^2 and <V, C> - |V'|^2 / 2 are constant, x is on SO(3); and every solver agrees
// with CVODE at rtol 1e-12.
TEST_CASE("every solver's samples keep the invariants of eqs. 2 and 3 on Example 9",
          "[hybrid][cvode][geometric]") {
  const LieQuadratic<double> ex9(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0},
                                 V3{0.001, -0.005, 0.005});
  const auto times = grid(0, 25, 100);
  rcubic::CvodeOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto cvode = rcubic::solve_cvode(ex9, SO3<double>(), times, tight);
  const auto fixed = rcubic::solve_geometric_fixed(ex9, SO3<double>(), times);
  rcubic::GeometricAdaptiveOptions<double> adaptive_options;
  adaptive_options.rtol = 1e-11;
  adaptive_options.atol = 1e-14;
  const auto adaptive =
      rcubic::solve_geometric_adaptive(ex9, SO3<double>(), times, adaptive_options);
  rcubic::HybridOptions<double> hybrid_options;
  hybrid_options.accuracy = 1e-6;
  const auto hybrid = rcubic::solve_hybrid(ex9, SO3<double>(), times, hybrid_options);
  // The closed-form answers' invariants: on nearly geodesic data, where they are trusted (and
  // free, so that the cost rule takes them).
  const auto near = nearly_geodesic(1e-5);
  const auto near_times = grid(0.1, 2, 19);
  const rcubic::HybridOptions<double> near_options = closed_forms_free(1e-10);
  const auto near_hybrid = rcubic::solve_hybrid(near, SO3<double>(), near_times, near_options);
  rcubic::CvodeOptions tighter = tight;
  tighter.rtol = 1e-13;
  tighter.atol = 1e-16;
  const auto near_cvode = rcubic::solve_cvode(near, SO3<double>(), near_times, tighter);

  const auto check = [&](const char* name, const LieQuadratic<double>& lq, const auto& samples,
                         const auto& reference, long closed_form_answers, double invariant_tol,
                         double distance_tol) {
    const auto w = rcubic::test::invariant_errors(lq, samples);
    const auto d = rcubic::test::max_distance(samples, reference);
    INFO(name << " (closed-form answers " << closed_form_answers << "): C " << w.C << ", eq. (3) "
              << w.third << ", c " << w.c << ", energy " << w.energy << ", orthonormality "
              << w.orthonormality << "; from CVODE: x " << d.x << ", V " << d.V << ", V' " << d.dV
              << ", V'' " << d.ddV << ", V''' " << d.dddV);
    CHECK(w.C <= invariant_tol);
    CHECK(w.third <= 1e-13);  // V''' is eq. (3) of the sample's own V and V''
    CHECK(w.c <= invariant_tol);
    CHECK(w.energy <= invariant_tol);
    CHECK(w.orthonormality <= 1e-13);
    CHECK(d.x <= distance_tol);
    CHECK(d.V <= distance_tol);
    CHECK(d.dV <= distance_tol);
    CHECK(d.ddV <= distance_tol);
    CHECK(d.dddV <= distance_tol);
  };
  // CVODE and RKMK4 integrate eq. (3) itself and keep the invariants to 1e-9 (as in test_cvode).
  // The hybrid's closed-form answers are V^2 and its derivatives: within the accuracy in V
  // (and, as checked here, in V' and V''), so C = V'' - V' x V is within about the accuracy,
  // relative to |C|: accuracy / |C| = 1e-6 / 7.1e-3.
  check("CVODE", ex9, cvode.samples, cvode.samples, 0, 1e-9, 1e-14);
  check("geometric fixed", ex9, fixed.samples, cvode.samples, 0, 1e-9, 1e-9);
  check("geometric adaptive", ex9, adaptive.samples, cvode.samples, 0, 1e-9, 1e-9);
  check("hybrid", ex9, hybrid.samples, cvode.samples, hybrid.stats.closed_form_answers,
        hybrid_options.accuracy / rcubic::norm(ex9.C()), hybrid_options.accuracy);
  REQUIRE(near_hybrid.stats.closed_form_answers > 0);
  check("hybrid (nearly geodesic)", near, near_hybrid.samples, near_cvode.samples,
        near_hybrid.stats.closed_form_answers, near_options.accuracy / rcubic::norm(near.C()),
        near_options.accuracy);
}

TEST_CASE("trusted_horizon is continuous and trusts the README data at tol 1e-6",
          "[hybrid][horizon]") {
  // The README data (Example 10, delta 0.05, D = V(t0)). With quarter-radian panels alone the
  // horizon at tol 1e-6 was 0, so solve_hybrid never answered from the closed forms there.
  const LieQuadratic<double> lq(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125});
  const rcubic::NearlyGeodesic<double> ng(lq, SO3<double>());
  const double h6 = ng.trusted_horizon(1e-6, 10.0);
  INFO("horizon at tol 1e-6: " << h6);
  CHECK(h6 > 0.0);
  // Continuous and increasing in tol: a 1 % looser tol moves the horizon a little, not by a
  // quarter-radian panel (0.25 here, the old step of the horizon), and never backwards.
  const double h6b = ng.trusted_horizon(1.01e-6, 10.0);
  INFO("horizon at tol 1.01e-6: " << h6b);
  CHECK(h6b >= h6);
  CHECK(h6b - h6 <= 0.02);
  // At the horizon the larger indicator is tol to the bisection's resolution (2^-8 of a
  // quarter-radian panel, 0.001 here, over which the attitude indicator, ~ tau^2 near 0.05,
  // grows by about 4 %), and the true errors of V^2 and x^ there (against CVODE at rtol 1e-12)
  // are below tol.
  const auto e = ng.error_estimate(h6);
  const double larger = std::max(e.velocity, e.attitude);
  INFO("indicators at the horizon: velocity " << e.velocity << ", attitude " << e.attitude);
  CHECK(larger <= 1e-6);
  CHECK(larger >= 0.95e-6);
  rcubic::CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  const std::vector<double> at{h6};
  const auto ref = rcubic::solve_cvode(lq, SO3<double>(), at, o);
  const double true_v = rcubic::norm(ref.samples[0].V - ng.V2(h6));
  const double true_x = rcubic::frobenius_norm(ref.samples[0].x.matrix() - ng.x(h6).matrix());
  INFO("true errors at the horizon: |V - V^2| " << true_v << ", ||x - x^||_F " << true_x);
  CHECK(true_v <= 1e-6);
  CHECK(true_x <= 1e-6);
  // solve_hybrid at tol 1e-6 stays within it (the cost rule leaves these outputs to the
  // integrator: a horizon of 0.05 holds 4 of them, which its scan costs more than).
  rcubic::HybridOptions<double> opt;
  opt.accuracy = 1e-6;
  const auto times = grid(0, 2, 200);
  const auto sol = rcubic::solve_hybrid(lq, SO3<double>(), times, opt);
  INFO("closed-form answers " << sol.stats.closed_form_answers << " of " << times.size());
  const Worst w = compare(lq, SO3<double>(), times, sol);
  CHECK(w.x <= 1e-6);
  CHECK(w.V <= 1e-6);
}
