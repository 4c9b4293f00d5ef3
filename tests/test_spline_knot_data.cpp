// CubicSpline::knot_data() and the constructor from knot data (spline/knot_data.hpp): the
// rebuilt spline is the solved one bit for bit (natural, clamped in the body and the world
// frame, mixed and periodic ends, a threaded build, long double), and knot data that are not
// a spline, or malformed, are rejected.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <rcubic/spline.hpp>

#include "support/random_keyframes.hpp"
#include "support/spline_bits.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::SO3;
using rcubic::SplineKnotData;
using rcubic::SplineOptions;
using rcubic::test::random_walk;
using rcubic::test::spline_difference;
using V3 = rcubic::Vec3<double>;

namespace {

/// A spline rebuilt from s's knot data, required to be s bit for bit.
void check_round_trip(const CubicSpline<double>& s) {
  const CubicSpline<double> r(s.knot_data());
  CHECK(spline_difference(s, r).empty());
  CHECK(r.iterations() == 0);
  CHECK(r.start_condition().kind == s.start_condition().kind);
  CHECK(r.end_condition().kind == s.end_condition().kind);
  // And once more from the rebuilt one.
  CHECK(spline_difference(s, CubicSpline<double>(r.knot_data())).empty());
}

/// Keyframes on a loop: the walk closed by a last keyframe equal to the first.
std::vector<Keyframe> loop(int n, std::uint32_t seed) {
  std::vector<Keyframe> keys = random_walk(n - 1, 0.5, seed);
  keys.push_back(Keyframe{static_cast<double>(n), keys.front().R});
  return keys;
}

/// The knot data of a natural spline through 9 keyframes of a 0.5 rad walk (seed 7).
SplineKnotData natural_knot_data() {
  const std::vector<Keyframe> keys = random_walk(8, 0.5, 7);
  return CubicSpline(keys, EndCondition::natural(), EndCondition::natural()).knot_data();
}

/// Requires CubicSpline(d) to throw knot_data_mismatch naming one of `segments`.
void require_mismatch(const SplineKnotData& d, std::vector<std::size_t> segments) {
  try {
    const CubicSpline<double> s(d);
    FAIL("knot data accepted, residual " << s.residual());
  } catch (const rcubic::knot_data_mismatch& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("segment " + std::to_string(e.segment())) !=
          std::string::npos);
    CHECK(std::find(segments.begin(), segments.end(), e.segment()) != segments.end());
    CHECK(e.residual() > d.options.residual_tolerance);
  }
}

}  // namespace

TEST_CASE("a spline rebuilt from its knot data is the solved one bit for bit", "[spline][knots]") {
  const std::vector<Keyframe> keys = random_walk(12, 0.6, 3, 0.7, 1.5);
  const V3 w0{0.3, -0.2, 0.5}, w1{-0.1, 0.4, 0.2};
  SECTION("natural") {
    check_round_trip(CubicSpline(keys, EndCondition::natural(), EndCondition::natural()));
  }
  SECTION("clamped in the body frame") {
    check_round_trip(CubicSpline(keys, EndCondition::clamped(w0), EndCondition::clamped(w1)));
  }
  SECTION("clamped in the world frame, and mixed ends") {
    const CubicSpline s(keys, EndCondition::clamped_world(w0), EndCondition::natural());
    check_round_trip(s);
    CHECK(s.knot_data().start.kind == EndCondition::Kind::clamped_world);
    check_round_trip(CubicSpline(keys, EndCondition::natural(), EndCondition::clamped_world(w1)));
  }
  SECTION("periodic") {
    const CubicSpline s(loop(10, 5), EndCondition::periodic(), EndCondition::periodic());
    check_round_trip(s);
  }
  SECTION("a tolerance of its own and a threaded build (2 ranges of 70 segments)") {
    const std::vector<Keyframe> many = random_walk(140, 0.4, 11);
    const CubicSpline s(many, EndCondition::natural(), EndCondition::clamped(w1),
                        SplineOptions{.residual_tolerance = 1e-12, .threads = 2});
    check_round_trip(s);
    // The serial pass rounds otherwise (SplineOptions::threads): the rebuild keeps the number.
    SplineKnotData serial = s.knot_data();
    serial.options.threads = 1;
    CHECK_FALSE(spline_difference(s, CubicSpline<double>(serial)).empty());
  }
  SECTION("a warm-started solve") {
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    std::vector<Keyframe> later = keys;
    for (std::size_t i = 0; i < later.size(); ++i)
      later[i].t *= 1.0 + 0.01 * static_cast<double>(i % 3);
    check_round_trip(
        CubicSpline(later, EndCondition::natural(), EndCondition::natural(), SplineOptions{}, s));
  }
}

TEST_CASE("the knot correction folded on two threads is the serial one bit for bit",
          "[spline][knots]") {
  // correct_knots (spline/detail/spline_evaluation.hpp) on one dense output, serially and in
  // 2 ranges of 70 segments: every coefficient and both continued ends the same.
  const CubicSpline s(random_walk(140, 0.6, 5), EndCondition::natural(), EndCondition::natural());
  rcubic::detail::RebuiltSpline<double> r =
      rcubic::detail::rebuild_from_knot_data("test", s.knot_data());
  rcubic::detail::StepStore<double> serial = r.dense, threaded = r.dense;
  const V3 zero{};
  auto fold = [&](rcubic::detail::StepStore<double>& dense, int threads) {
    return rcubic::detail::correct_knots(
        dense, std::span<const double>(r.problem.t), std::span<const SO3<double>>(r.problem.R),
        std::span<const rcubic::detail::KnotData<double>>(r.knots), nullptr, &zero, threads);
  };
  const auto a = fold(serial, 1), b = fold(threaded, 2);
  REQUIRE(serial.coefs.size() == threaded.coefs.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < serial.coefs.size(); ++k) {
    const auto &x = serial.coefs[k], &y = threaded.coefs[k];
    differ += !(x.v == y.v && x.q.w == y.q.w && x.q.x == y.q.x && x.q.y == y.q.y && x.q.z == y.q.z);
  }
  CHECK(differ == 0);
  CHECK(a.last.q.w == b.last.q.w);
  CHECK(a.last.V == b.last.V);
  CHECK(a.last.dV == b.last.dV);
  // And the fold did something: the corrected coefficients are not the rebuilt ones.
  std::size_t moved = 0;
  for (std::size_t k = 0; k < std::min(serial.coefs.size(), r.dense.coefs.size()); ++k)
    moved += !(serial.coefs[k].v == r.dense.coefs[k].v);
  CHECK(moved > 0);
}

TEST_CASE("a long double spline rebuilt from its knot data is the solved one bit for bit",
          "[spline][knots]") {
  std::vector<rcubic::BasicKeyframe<long double>> keys;
  for (const Keyframe& k : random_walk(5, 0.5, 9))
    keys.push_back({static_cast<long double>(k.t), SO3<long double>::cast(k.R)});
  const CubicSpline s(keys, rcubic::BasicEndCondition<long double>::natural(),
                      rcubic::BasicEndCondition<long double>::clamped({0.1L, 0.2L, -0.3L}),
                      SplineOptions{.residual_tolerance = 1e-13});
  const CubicSpline<long double> r(s.knot_data());
  CHECK(spline_difference(s, r).empty());
}

TEST_CASE("knot data that are not a spline are rejected, naming the segment", "[spline][knots]") {
  const SplineKnotData good = natural_knot_data();
  REQUIRE_NOTHROW(CubicSpline<double>(good));
  SECTION("a perturbed V' at knot 4") {
    SplineKnotData d = good;
    d.dV[4][1] += 1e-6;
    require_mismatch(d, {3, 4});
  }
  SECTION("a perturbed V at knot 2 and V'' at knot 6") {
    SplineKnotData d = good;
    d.V[2][0] *= 1 + 1e-7;
    require_mismatch(d, {1, 2});
    d = good;
    d.ddV[6][2] += 1e-5;
    require_mismatch(d, {6});
  }
  SECTION("a wrong keyframe") {
    SplineKnotData d = good;
    d.rotations[5] = d.rotations[5] * SO3<double>::exp(V3{0, 1e-6, 0});
    require_mismatch(d, {4, 5});
  }
  SECTION("keyframes in the wrong order") {
    SplineKnotData d = good;
    std::swap(d.rotations[3], d.rotations[4]);
    require_mismatch(d, {2, 3, 4});
  }
  SECTION("other end conditions or knot times") {
    SplineKnotData d = good;
    d.end = EndCondition::clamped(V3{0.1, 0, 0});
    require_mismatch(d, {7});
    d = good;
    d.times[3] += 1e-3;
    require_mismatch(d, {2, 3});
  }
  SECTION("a tolerance below the solve's residual") {
    const CubicSpline<double> s(good);
    SplineKnotData d = good;
    d.options.residual_tolerance = 0.5 * s.residual();
    require_mismatch(d, {0, 1, 2, 3, 4, 5, 6, 7});
  }
  SECTION("a change well within the tolerance is a spline, though another one") {
    SplineKnotData d = good;
    d.dV[4][1] += 1e-14;
    const CubicSpline<double> s(d);
    CHECK(s.residual() <= good.options.residual_tolerance);
    CHECK_FALSE(spline_difference(CubicSpline<double>(good), s).empty());
  }
}

TEST_CASE("malformed knot data are invalid_argument", "[spline][knots]") {
  const SplineKnotData good = natural_knot_data();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto rejects = [](const SplineKnotData& d, const std::string& says) {
    try {
      (void)CubicSpline<double>(d);
      FAIL("accepted");
    } catch (const rcubic::knot_data_mismatch& e) {
      FAIL("a mismatch, not a malformed input: " << e.what());
    } catch (const rcubic::invalid_argument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(says) != std::string::npos);
    }
  };
  SplineKnotData d = good;
  d.V.pop_back();
  rejects(d, "need 8 V, got 7");
  d = good;
  d.ddV.push_back(V3{});
  rejects(d, "need 8 V'', got 9");
  d = good;
  d.rotations.pop_back();
  rejects(d, "need 9 rotations, got 8");
  d = good;
  d.times.resize(1);
  rejects(d, "at least 2 knot times");
  d = good;
  d.dV[2][0] = nan;
  rejects(d, "V'[2]");
  d = good;
  d.ddV[0][2] = nan;
  rejects(d, "V''[0]");
  d = good;
  d.times[4] = nan;
  rejects(d, "times[4]");
  d = good;
  d.times[4] = d.times[3];
  rejects(d, "strictly increasing");
  d = good;
  rcubic::Mat3<double> m = d.rotations[2].matrix();
  m(0, 0) += 1e-9;
  d.rotations[2] = SO3<double>::from_orthonormal_unchecked(m);
  rejects(d, "rotations[2]");
  d = good;
  d.end = EndCondition::periodic();
  rejects(d, "periodic at both ends");
  d = good;
  d.start = d.end = EndCondition::periodic();
  rejects(d, "last rotation to be the first");
  d = good;
  d.start = EndCondition::clamped(V3{nan, 0, 0});
  rejects(d, "clamped start velocity");
  d = good;
  d.options.threads = 0;
  rejects(d, "SplineOptions::threads");
  d = good;
  d.options.residual_tolerance = -1;
  rejects(d, "SplineOptions::residual_tolerance");
}
