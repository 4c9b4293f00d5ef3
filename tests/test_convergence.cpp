// Convergence orders of Theorems 2, 3 and 4 from least-squares slopes of log(error) against
// log(delta), errors against CVODE at rtol 1e-12; the error indicator on the same ladder; and
// the global convergence of the spline solve (issue 10): the hard keyframe families, smooth
// motions at irregular times, and the fold where the continuation stops.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <rcubic/approx.hpp>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/spline.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "support/cvode_reference.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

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

namespace {

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::test::check_passes;
using rcubic::test::check_spline;
using rcubic::test::SplineCheck;

/// The smallest singular value of the 9n x 9n Jacobian of the shooting residual at the
/// spline's knot data (tests/support/shooting_jacobian.hpp: central differences, independent
/// of the solver's analytic Jacobian), in unknowns scaled to radians.
double smallest_singular_value(const CubicSpline<>& s, const std::vector<rcubic::Keyframe>& keys) {
  const auto pb = rcubic::test::natural_problem(keys);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      rcubic::test::shooting_jacobian(pb, rcubic::test::knot_data(s)));
  return svd.singularValues()(svd.singularValues().size() - 1);
}

/// The spline of `pb` by the energy descent alone (detail::solve_by_descent), not through
/// the solver's direct attempt and continuation.
struct DescentResult {
  bool converged = false;
  std::vector<rcubic::test::KnotDataD> z;
  double residual = 0, energy = 0;
};

DescentResult descent_alone(const rcubic::test::ShootingProblemD& pb) {
  DescentResult d;
  rcubic::detail::StepStore<double> dense;
  int steps = 0;
  double best = 0;
  d.converged = rcubic::detail::solve_by_descent("descent", pb, d.z, rcubic::SplineOptions{}, dense,
                                                 d.residual, steps, best);
  d.energy = rcubic::detail::stored_energy(dense);
  return d;
}

}  // namespace

TEST_CASE(
    "hard irregular keyframes converge to independently checked splines and harder ones "
    "fail fast",
    "[spline][hard][cvode][convergence_error]") {
  // Issue 10's rows (50 keyframes, natural ends, 0.2 to A rad per interval, adjacent speed
  // ratios up to R, 8 seeds each): every set converges (directly, by the continuation or by
  // the energy descent: include/rcubic/spline/README.md, "Globalisation"), and each result is
  // checked by CVODE from its knot data. Beyond them (2.5 rad with ratios up to 30) sets may have
  // no reachable spline: each failure must name a segment and the remedies, and cost at most 10
  // times the median Newton steps of the converged solves of the same size (the time bound,
  // counted instead of timed; wall times: docs/benchmarks.md).
  std::vector<int> converged_steps, failed_steps;
  struct Row {
    double amax, ratio;
    bool must_converge;
  };
  for (const Row row : {Row{1.0, 10, true}, Row{1.5, 3, true}, Row{1.5, 10, true},
                        Row{2.5, 3, true}, Row{2.5, 10, true}, Row{2.5, 30, false}}) {
    for (unsigned seed = 1; seed <= (row.must_converge ? 8u : 4u); ++seed) {
      const auto keys = rcubic::test::irregular_walk(row.amax, row.ratio, seed);
      INFO(row.amax << " rad, ratio " << row.ratio << ", seed " << seed);
      try {
        const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
        const SplineCheck c = check_spline(s, keys);
        INFO(s.iterations() << " steps, residual " << s.residual() << "; CVODE keyframe error "
                            << c.keyframe << ", scaled V/V' jumps " << c.jump << ", end V' "
                            << c.ends);
        check_passes(s, c);
        converged_steps.push_back(s.iterations());
      } catch (const rcubic::convergence_error& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK_FALSE(row.must_converge);
        CHECK(what.find("CubicSpline: no spline found on the branch continued from the flat "
                        "spline") == 0);
        // A segment is blamed only at a fold; otherwise the message says no one segment
        // blocks the branch (include/rcubic/spline/README.md, "Budgets"). Either way it names one.
        const bool fold = what.find("] blocks it: insert a keyframe") != std::string::npos;
        const bool no_fold = what.find("no fold, so no one segment blocks it") != std::string::npos;
        CHECK(fold != no_fold);
        CHECK(what.find("segment ") != std::string::npos);
        CHECK(what.find("respace the times") != std::string::npos);
        CHECK(what.find("energy descent") != std::string::npos);
        CHECK(e.residual() > 1e-10);
        failed_steps.push_back(e.iterations());
      }
    }
  }
  REQUIRE(!converged_steps.empty());
  // The ratio-30 row is there to exercise the failure: if the solver learns to solve it, a
  // harder row must take its place.
  REQUIRE(!failed_steps.empty());
  std::sort(converged_steps.begin(), converged_steps.end());
  const int median = converged_steps[converged_steps.size() / 2];
  const int slowest_failure = *std::max_element(failed_steps.begin(), failed_steps.end());
  WARN(converged_steps.size() << " converged (median " << median << " Newton steps); "
                              << failed_steps.size() << " failed, the slowest after "
                              << slowest_failure << " steps");
  CHECK(slowest_failure <= 10 * median);
}

TEST_CASE("smooth motions up to 6 rad/s sampled at irregular times converge",
          "[spline][hard][cvode]") {
  // Intervals spread over one (even seeds) or two (odd seeds) decades, the longest up to
  // 0.4 s and 0.8 s (up to about 1.7 and 2.9 rad per interval); CVODE checks each spline.
  for (const double hmax : {0.4, 0.8}) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
      const auto keys = rcubic::test::smooth_irregular_motion(hmax, seed);
      const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
      const SplineCheck c = check_spline(s, keys);
      INFO("hmax " << hmax << ", seed " << seed << ": " << s.iterations() << " steps; CVODE "
                   << "keyframe error " << c.keyframe << ", jumps " << c.jump << ", end V' "
                   << c.ends);
      check_passes(s, c);
    }
  }
}

TEST_CASE("where the continuation stops the branch folds: the Jacobian becomes singular",
          "[spline][hard][convergence_error]") {
  // 0.2-1.0 rad, ratio 10, seed 8: the continuation in the keyframe angles alone (the solver
  // then falls back to the energy descent, which solves this set) stops short of s = 1.
  // Independently of the solver's Newton system (a finite-difference Jacobian of the
  // residual), its smallest singular value along the branch falls toward zero as s approaches
  // where it stopped: the curve of solutions turns back there (a fold), so the data have no
  // spline on it.
  const auto keys = rcubic::test::irregular_walk(1.0, 10, 8);
  double stopped = 0;
  try {
    std::vector<rcubic::test::KnotDataD> z;
    rcubic::detail::StepStore<double> dense;
    double residual = 0;
    rcubic::detail::continue_in_angles("CubicSpline", rcubic::test::natural_problem(keys), z,
                                       rcubic::SplineOptions{}, dense, residual, 0, 0, 0.0);
    FAIL("expected convergence_error, got a spline with residual " << residual);
  } catch (const rcubic::convergence_error& e) {
    const std::string what = e.what();
    INFO(what);
    const auto at = what.find("stopped at s = ");
    REQUIRE(at != std::string::npos);
    stopped = std::stod(what.substr(at + 15));
    CHECK(what.find("a fold") != std::string::npos);
  }
  REQUIRE(stopped > 0.3);
  const auto early = rcubic::test::deformed_keyframes(keys, 0.25);
  const auto late = rcubic::test::deformed_keyframes(keys, stopped);
  const CubicSpline s_early(early, EndCondition::natural(), EndCondition::natural());
  const CubicSpline s_late(late, EndCondition::natural(), EndCondition::natural());
  const double sigma_early = smallest_singular_value(s_early, early);
  const double sigma_late = smallest_singular_value(s_late, late);
  INFO("stopped at s = " << stopped << "; smallest singular value " << sigma_early
                         << " at s = 0.25, " << sigma_late << " there");
  CHECK(sigma_late <= 0.2 * sigma_early);
}

TEST_CASE("the energy descent alone lands on the continuation's spline",
          "[spline][hard][descent]") {
  // 0.2-1.5 rad, ratio 10: sets that the continuation in the angles solves. Started from the
  // descent instead (a discretised J minimised, then Newton: an independent path), the solver
  // must reach the same spline on seeds 1, 3, 5 and 7 (knot data in radians, and J). On seed
  // 6 it reaches another critical spline (docs/benchmarks.md); printed, not asserted.
  for (const unsigned seed : {1u, 3u, 5u, 6u, 7u}) {
    const auto keys = rcubic::test::irregular_walk(1.5, 10, seed);
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    const auto pb = rcubic::test::natural_problem(keys);
    const DescentResult d = descent_alone(pb);
    REQUIRE(d.converged);
    const double energy = d.energy;
    const double distance = rcubic::detail::scaled_distance(pb, d.z, rcubic::test::knot_data(s));
    INFO("seed " << seed << ": J " << energy << " by the descent, " << s.energy()
                 << " by the continuation; knot data " << distance << " rad apart");
    CHECK(d.residual <= 1e-10);
    if (seed == 6) {
      WARN("seed 6: J " << energy << " by the descent, " << s.energy() << " by the continuation");
      continue;
    }
    CHECK(distance <= 1e-9);
    CHECK(std::abs(energy - s.energy()) <= 1e-9 * s.energy());
  }
}

TEST_CASE("clamped ends: the energy descent's splines pass the independent checks",
          "[spline][hard][descent][cvode]") {
  // Hard sets with clamped (body-frame) ends on which the continuation folds, so that the
  // spline comes from the energy descent (it equals solve_by_descent's result); CVODE checks
  // the keyframes, the continuity and the clamped velocities.
  const auto start = EndCondition::clamped({0.3, -0.2, 0.1});
  const auto end = EndCondition::clamped({0.0, 0.5, 0.0});
  for (const auto& [amax, seed] : {std::pair{1.0, 6u}, std::pair{1.5, 4u}}) {
    const auto keys = rcubic::test::irregular_walk(amax, 10, seed);
    const CubicSpline s(keys, start, end);
    const auto pb = rcubic::test::shooting_problem(keys, start, end);
    const DescentResult d = descent_alone(pb);
    REQUIRE(d.converged);
    const SplineCheck c = check_spline(s, keys, start, end);
    INFO(amax << " rad, seed " << seed << ": " << s.iterations() << " steps; CVODE keyframe "
              << "error " << c.keyframe << ", jumps " << c.jump << ", end V " << c.ends);
    CHECK(rcubic::detail::scaled_distance(pb, d.z, rcubic::test::knot_data(s)) <= 1e-9);
    check_passes(s, c);
  }
}

TEST_CASE("long double: a spline found by the energy descent reproduces the double one",
          "[spline][hard][descent][long_double]") {
  // 0.2-1.0 rad, ratio 10, seed 6: the continuation folds, so both solves go through the
  // energy descent. The long double one reaches 1e-15 and the same spline as double at
  // 1e-14, to what the double one resolves: its residual's norm divided by the smallest
  // singular value of the Jacobian there (2e-3: an ill-conditioned set), with a factor 2 for
  // the first-order estimate.
  using L = long double;
  const auto keys = rcubic::test::irregular_walk(1.0, 10, 6);
  std::vector<rcubic::BasicKeyframe<L>> keys_l;
  for (const auto& k : keys)
    keys_l.push_back({static_cast<L>(k.t), rcubic::SO3<L>::cast(k.R)});
  const auto nat_l = rcubic::BasicEndCondition<L>::natural();
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural(),
                      rcubic::SplineOptions{.residual_tolerance = 1e-14, .max_iterations = 50});
  const CubicSpline sl(keys_l, nat_l, nat_l,
                       rcubic::SplineOptions{.residual_tolerance = 1e-15, .max_iterations = 50});
  double diff = 0;
  for (std::size_t k = 0; k < s.segments(); ++k) {
    const double h = keys[k + 1].t - keys[k].t;
    const auto a = s.segment_data(k);
    const auto b = sl.segment_data(k);
    diff = std::max({diff, rcubic::norm(a.V0() - rcubic::Vec3<double>::cast(b.V0())) * h,
                     rcubic::norm(a.dV0() - rcubic::Vec3<double>::cast(b.dV0())) * h * h,
                     rcubic::norm(a.ddV0() - rcubic::Vec3<double>::cast(b.ddV0())) * h * h * h});
  }
  INFO("long double: " << sl.iterations() << " steps, residual "
                       << static_cast<double>(sl.residual()) << "; knot data differ by " << diff
                       << " rad; J " << static_cast<double>(sl.energy()) << " and " << s.energy());
  // How far the double spline can be from the exact one: |F(z)| / sigma_min to first order,
  // F the scaled residual of its knot data integrated in long double (so that the double
  // flow's own truncation error counts; max-norm times sqrt(9n) bounds the 2-norm), sigma_min
  // from an independent finite-difference Jacobian (tests/support/shooting_jacobian.hpp).
  const double sigma = smallest_singular_value(s, keys);
  std::vector<L> t_l;
  std::vector<rcubic::SO3<L>> R_l;
  for (const auto& k : keys_l) {
    t_l.push_back(k.t);
    R_l.push_back(k.R);
  }
  const rcubic::detail::ShootingProblem<L> pb_l(t_l, R_l, nat_l, nat_l);
  std::vector<rcubic::detail::KnotData<L>> z_l;
  for (const auto& k : rcubic::test::knot_data(s)) {
    z_l.push_back(
        {rcubic::Vec3<L>::cast(k.V), rcubic::Vec3<L>::cast(k.dV), rcubic::Vec3<L>::cast(k.ddV)});
  }
  rcubic::detail::Shot<L> shot;
  rcubic::detail::NewtonSystem<L>* none = nullptr;
  rcubic::detail::shoot(pb_l, std::span<const rcubic::detail::KnotData<L>>(z_l), shot, none);
  REQUIRE(shot.ok);
  const double true_residual =
      static_cast<double>(shot.max_residual) * std::sqrt(9.0 * static_cast<double>(s.segments()));
  const double distance_bound = true_residual / sigma;
  INFO("smallest singular value " << sigma << "; the double spline's residual in long double "
                                  << static_cast<double>(shot.max_residual) << " (max-norm), "
                                  << s.residual() << " in double; |F| / sigma " << distance_bound);
  CHECK(s.iterations() > 50);  // past the direct solve's 50 steps: the globalisers ran
  CHECK(sl.residual() <= 1e-15L);
  CHECK(diff <= 2 * distance_bound);
  CHECK(std::abs(static_cast<double>(sl.energy()) - s.energy()) <= 1e-12 * s.energy());
}

TEST_CASE("periodic loops with irregular timing converge to independently checked splines",
          "[spline][hard][descent][cvode]") {
  // The hard walks closed into loops (tests/support/irregular_keyframes.hpp), periodic ends:
  // the continuation folds on most of the 2.5 rad ones, and the energy descent (its wrap
  // coupling solved by the Woodbury identity) finds them. CVODE checks the keyframes, the
  // continuity at every knot and across the wrap.
  const auto periodic = EndCondition::periodic();
  for (const double amax : {1.5, 2.5}) {
    for (const unsigned seed : {2u, 4u, 8u}) {
      const auto keys = rcubic::test::irregular_loop(amax, 10, seed);
      const CubicSpline s(keys, periodic, periodic);
      const SplineCheck c = check_spline(s, keys, periodic, periodic);
      INFO(amax << " rad, seed " << seed << ": " << s.iterations() << " steps, residual "
                << s.residual() << "; CVODE keyframe error " << c.keyframe << ", jumps " << c.jump
                << ", across the wrap " << c.ends);
      check_passes(s, c);
    }
  }
}

TEST_CASE("the energy descent gives the same spline in any time unit", "[spline][hard][descent]") {
  // 0.2-1.0 rad, ratio 10, seed 8 goes through the descent. Times scaled by f give the same
  // curve at t f: V / f, V' / f^2 and J / f^3 (J = int |V'|^2 dt), to the solve's tolerance.
  const auto keys = rcubic::test::irregular_walk(1.0, 10, 8);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  for (const double f : {1e-3, 1e6}) {
    auto scaled = keys;
    for (auto& k : scaled)
      k.t *= f;
    const CubicSpline sf(scaled, EndCondition::natural(), EndCondition::natural());
    double worst = 0;
    for (std::size_t k = 0; k < s.segments(); ++k) {
      const double h = keys[k + 1].t - keys[k].t;
      worst = std::max(
          {worst, rcubic::norm(sf.segment_data(k).V0() * f - s.segment_data(k).V0()) * h,
           rcubic::norm(sf.segment_data(k).dV0() * (f * f) - s.segment_data(k).dV0()) * h * h});
    }
    INFO("f = " << f << ": " << sf.iterations() << " steps (" << s.iterations()
                << " unscaled); J f^3 " << sf.energy() * f * f * f << " against " << s.energy()
                << "; knot data " << worst << " rad apart");
    CHECK(s.iterations() > 50);
    CHECK(worst <= 1e-9);
    CHECK(std::abs(sf.energy() * f * f * f - s.energy()) <= 1e-9 * s.energy());
  }
}

TEST_CASE("a direct solve still contracting at its budget is not cut off",
          "[spline][hard][cvode][budget]") {
  // 40 keyframes, 0.2 to 2.5 rad per interval, speed ratios up to 3, seed 33 (the first of
  // seeds 1-199 whose direct solve was stopped by the count): Newton's residual is still
  // falling at step 50 (4.8e-10 there, above the default tolerance), so it goes on past
  // SplineOptions::max_iterations (the budget is a stagnation guard: a contraction by 10 over
  // 3 steps continues). CVODE from the knot data checks the result.
  const auto keys = rcubic::test::irregular_walk(2.5, 3, 33, 40);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const SplineCheck c = check_spline(s, keys);
  INFO(s.iterations() << " steps, residual " << s.residual() << "; CVODE keyframe error "
                      << c.keyframe << ", jumps " << c.jump << ", end V' " << c.ends);
  CHECK(s.iterations() > rcubic::SplineOptions{}.max_iterations);
  check_passes(s, c);
  // It is the direct solve that converges (no globaliser): without them, the same steps.
  rcubic::SplineOptions direct;
  direct.globalise = false;
  const CubicSpline d(keys, EndCondition::natural(), EndCondition::natural(), direct);
  CHECK(d.iterations() == s.iterations());
}
