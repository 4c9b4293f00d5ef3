// CubicSpline's warm-start constructor: the spline found from a warm start (a solved spline
// through the same rotations at other times, rescaled per interval) is the one the cold solve
// finds, to the solve's tolerance (and near the old times in fewer Newton steps); a uniform
// rescaling is an exact start. Also its argument checks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <rcubic/spline.hpp>
#include <string>
#include <vector>

#include "support/random.hpp"
#include "support/random_keyframes.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

using rcubic::test::random_walk;

/// The same rotations with interval i stretched by factor[i] (t_0 kept).
std::vector<Keyframe> retimed_keys(const std::vector<Keyframe>& keys,
                                   const std::vector<double>& factor) {
  std::vector<Keyframe> r = keys;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i)
    r[i + 1].t = r[i].t + factor[i] * (keys[i + 1].t - keys[i].t);
  return r;
}

/// max over the knots of |a - b| for V, V', V'' of each segment, each relative to the
/// largest magnitude of that quantity over the cold spline, and max over 2000 times of the
/// attitude difference (Frobenius).
struct Difference {
  double knots = 0, attitude = 0;
};
Difference difference(const CubicSpline<>& a, const CubicSpline<>& b) {
  double sV = 0, sdV = 0, sddV = 0;
  for (std::size_t i = 0; i < a.segments(); ++i) {
    const auto d = a.segment_data(i);
    sV = std::max(sV, rcubic::norm(d.V0()));
    sdV = std::max(sdV, rcubic::norm(d.dV0()));
    sddV = std::max(sddV, rcubic::norm(d.ddV0()));
  }
  Difference r;
  for (std::size_t i = 0; i < a.segments(); ++i) {
    const auto p = a.segment_data(i), q = b.segment_data(i);
    r.knots =
        std::max({r.knots, rcubic::norm(p.V0() - q.V0()) / sV,
                  rcubic::norm(p.dV0() - q.dV0()) / sdV, rcubic::norm(p.ddV0() - q.ddV0()) / sddV});
  }
  const double t0 = a.times().front(), t1 = a.times().back();
  for (int k = 0; k <= 2000; ++k) {
    const double t = t0 + (t1 - t0) * k / 2000.0;
    r.attitude = std::max(
        r.attitude, rcubic::frobenius_norm(a.evaluate(t).x.matrix() - b.evaluate(t).x.matrix()));
  }
  return r;
}

}  // namespace

TEST_CASE("a warm-started solve finds the cold solve's spline", "[spline][warm_start]") {
  rcubic::SplineOptions tight;
  tight.residual_tolerance = 1e-12;
  const auto keys = random_walk(40, 0.8, 71);
  rcubic::test::Random rng(72);
  for (const bool clamped : {false, true}) {
    const EndCondition start =
        clamped ? EndCondition::clamped(V3{0.3, -0.2, 0.1}) : EndCondition::natural();
    const EndCondition end = EndCondition::natural();
    const CubicSpline old(keys, start, end, tight);
    // Per-interval factors 1 +- spread: a knot-time step (1e-3) and a retiming (0.4).
    for (const double spread : {1e-3, 0.4}) {
      CAPTURE(clamped, spread);
      std::vector<double> f(keys.size() - 1);
      for (double& v : f)
        v = 1 + rng.uniform(-spread, spread);
      const auto moved = retimed_keys(keys, f);
      const EndCondition moved_start =
          clamped ? EndCondition::clamped(start.V / f.front()) : EndCondition::natural();
      const CubicSpline cold(moved, moved_start, end, tight);
      const CubicSpline warm(moved, moved_start, end, tight, old);
      CHECK(warm.residual() <= 1e-12);
      // Near the old times the start is close, so it takes no more Newton steps than the cold
      // solve. (Not fewer: the cold solve starts from the rotation-vector spline, and at this
      // tolerance both take the same number of chord steps, 5 here; with the flat start the
      // cold solve took 7. A uniform rescaling, whose warm start is exact, takes none: below.)
      // At a spread of 0.4 it takes about as many as the cold start.
      if (spread < 0.01) CHECK(warm.iterations() <= cold.iterations());
      const Difference d = difference(cold, warm);
      // Both meet the scaled residual 1e-12, so they agree to about that (measured: at most
      // 4e-14 relative in the knot data and 1e-13 in x); 1e-11 leaves room for the
      // conditioning, and a different spline would differ by far more.
      CHECK(d.knots <= 1e-11);
      CHECK(d.attitude <= 1e-11);
      CHECK(std::abs(warm.energy() - cold.energy()) <= 1e-11 * cold.energy());
    }
  }
}

TEST_CASE("a uniformly rescaled warm start is exact and takes no Newton step",
          "[spline][warm_start]") {
  const auto keys = random_walk(25, 0.6, 81);
  const CubicSpline old(keys, EndCondition::natural(), EndCondition::natural());
  const std::vector<double> f(keys.size() - 1, 1.7);
  const auto moved = retimed_keys(keys, f);
  const CubicSpline cold(moved, EndCondition::natural(), EndCondition::natural());
  const CubicSpline warm(moved, EndCondition::natural(), EndCondition::natural(),
                         rcubic::SplineOptions{}, old);
  CHECK(warm.iterations() == 0);
  CHECK(cold.iterations() > 0);
  CHECK(warm.residual() <= 1e-10);
  // The rescaled spline is the old one at t / 1.7 (V / 1.7): the time-scaling symmetry.
  for (int k = 0; k <= 100; ++k) {
    const double t = 25.0 * k / 100;
    const auto p = old.evaluate(t), q = warm.evaluate(1.7 * t);
    CHECK(rcubic::frobenius_norm(p.x.matrix() - q.x.matrix()) <= 1e-9);
    CHECK(rcubic::norm(p.V / 1.7 - q.V) <= 1e-9);
  }
}

TEST_CASE("a warm start must go through the same rotations", "[spline][warm_start][errors]") {
  const auto keys = random_walk(5, 0.6, 91);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const std::vector<Keyframe> fewer(keys.begin(), keys.end() - 1);
  CHECK_THROWS_AS(CubicSpline(fewer, EndCondition::natural(), EndCondition::natural(),
                              rcubic::SplineOptions{}, s),
                  rcubic::invalid_argument);
  auto other = keys;
  other[3].R = other[3].R * SO3<double>::exp(V3{0.0, 1e-3, 0.0});
  try {
    CubicSpline(other, EndCondition::natural(), EndCondition::natural(), rcubic::SplineOptions{},
                s);
    FAIL("no exception");
  } catch (const rcubic::invalid_argument& e) {
    CHECK_THAT(e.what(), Catch::Contains("keyframe 3"));
  }
  // "The same rotation" is an angle of at most 1e-6 rad, as for periodic ends: 0.9e-6 rad is
  // accepted, 1.1e-6 rad is not (a Frobenius norm of the difference, sqrt(2) times the angle,
  // would reject both).
  auto near = keys;
  near[3].R = near[3].R * SO3<double>::exp(V3{0.0, 0.9e-6, 0.0});
  CHECK_NOTHROW(CubicSpline(near, EndCondition::natural(), EndCondition::natural(),
                            rcubic::SplineOptions{}, s));
  auto far = keys;
  far[3].R = far[3].R * SO3<double>::exp(V3{0.0, 1.1e-6, 0.0});
  CHECK_THROWS_WITH(CubicSpline(far, EndCondition::natural(), EndCondition::natural(),
                                rcubic::SplineOptions{}, s),
                    Catch::Contains("keyframe 3"));
  // The usual checks still come first.
  auto unsorted = keys;
  unsorted[2].t = unsorted[1].t;
  CHECK_THROWS_AS(CubicSpline(unsorted, EndCondition::natural(), EndCondition::natural(),
                              rcubic::SplineOptions{}, s),
                  rcubic::invalid_argument);
}

TEST_CASE("a poor warm start is abandoned for the flat start and finds the cold spline",
          "[spline][warm_start]") {
  // The warm starts were clamped to a spin at t_0 and t_n; the new spline is natural. At
  // 10 rad/s Newton from the warm start wandered to another critical spline in 23 steps before
  // the warm start's step budget (kResolveIterations) existed.
  const auto keys = random_walk(6, 1.0, 95);
  const CubicSpline cold(keys, EndCondition::natural(), EndCondition::natural());
  int abandoned = 0;
  for (const double spin : {3.0, 6.0, 10.0, 15.0}) {
    CAPTURE(spin);
    const CubicSpline fast(keys, EndCondition::clamped(V3{spin, 0.0, 0.0}),
                           EndCondition::clamped(V3{0.0, -spin, 0.0}));
    const CubicSpline warm(keys, EndCondition::natural(), EndCondition::natural(),
                           rcubic::SplineOptions{}, fast);
    abandoned += warm.iterations() > rcubic::detail::kResolveIterations;
    const Difference d = difference(cold, warm);
    CHECK(d.knots <= 1e-8);  // the default tolerance 1e-10
    CHECK(d.attitude <= 1e-8);
  }
  CHECK(abandoned >= 1);  // the fallback was exercised
}

TEST_CASE("a failed warm-started solve counts the abandoned warm steps in its error",
          "[spline][warm_start][errors]") {
  // A tolerance below what double resolves (1e-300) and no globalisers: the 10 rad/s previous
  // spline of the case above does not converge in the re-solve's 3 steps (a cap), nor does the
  // solve from the initial guess (it stagnates at the rounding floor), so the error's
  // iterations() is the re-solve's 3 plus the steps of that solve on its own (every Newton
  // step taken).
  const auto keys = random_walk(6, 1.0, 95);
  const CubicSpline fast(keys, EndCondition::clamped(V3{10.0, 0.0, 0.0}),
                         EndCondition::clamped(V3{0.0, -10.0, 0.0}));
  rcubic::SplineOptions three;
  three.max_iterations = 3;
  three.residual_tolerance = 1e-300;
  three.globalise = false;
  int alone = -1;
  try {
    const CubicSpline cold(keys, EndCondition::natural(), EndCondition::natural(), three);
  } catch (const rcubic::convergence_error& e) {
    alone = e.iterations();
  }
  REQUIRE(alone > 0);
  bool threw = false;
  try {
    const CubicSpline warm(keys, EndCondition::natural(), EndCondition::natural(), three, fast);
  } catch (const rcubic::convergence_error& e) {
    threw = true;
    CHECK(e.iterations() == 3 + alone);
  }
  CHECK(threw);
}
