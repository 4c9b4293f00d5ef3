// CubicSpline::evaluate and HermiteSegment::evaluate: the end clamping rule (both sides of it
// at both ends) and the batch member (bitwise against one evaluate per point, for sorted,
// unsorted and far-jumping times; no partial result on bad input).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <rcubic/planning/sampling.hpp>
#include <rcubic/spline.hpp>
#include <span>
#include <vector>

#include "support/random.hpp"
#include "support/random_keyframes.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::HermiteSegment;
using rcubic::Keyframe;
using rcubic::SO3;
using rcubic::SplineSample;
using V3 = rcubic::Vec3<double>;

namespace {

using rcubic::test::random_walk;

constexpr double eps = std::numeric_limits<double>::epsilon();

bool same_bits(const V3& a, const V3& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

/// Every number of the two samples is equal (== on doubles: the same value, bit for bit up
/// to the sign of zero).
bool same_bits(const SplineSample& a, const SplineSample& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (!(a.x.matrix()(i, j) == b.x.matrix()(i, j))) return false;
    }
  }
  return a.t == b.t && same_bits(a.V, b.V) && same_bits(a.dV, b.dV) && same_bits(a.ddV, b.ddV) &&
         same_bits(a.dddV, b.dddV);
}

/// The n-th representable double after x toward `to`.
double steps_from(double x, int n, double to) {
  for (int k = 0; k < n; ++k)
    x = std::nextafter(x, to);
  return x;
}

template <class Curve>
void check_clamping(const Curve& c, double a, double b) {
  const double slack = 4 * eps * std::max(std::abs(a), std::abs(b));
  const double inf = std::numeric_limits<double>::infinity();
  // The last times inside the rule: exactly `slack` outside each end (a - slack and
  // b + slack are representable for the ends used here; checked).
  const double below = a - slack, above = b + slack;
  REQUIRE(a - below == slack);
  REQUIRE(above - b == slack);
  const auto at_a = c.evaluate(a), at_b = c.evaluate(b);
  const auto lo = c.evaluate(below), hi = c.evaluate(above);
  CHECK(same_bits(lo, at_a));  // evaluated at the end, and its t is the end's
  CHECK(lo.t == a);
  CHECK(same_bits(hi, at_b));
  CHECK(hi.t == b);
  CHECK(same_bits(c.evaluate(std::nextafter(a, -inf)), at_a));
  CHECK(same_bits(c.evaluate(std::nextafter(b, inf)), at_b));
  // The first representable times beyond the rule throw.
  CHECK_THROWS_AS(c.evaluate(std::nextafter(below, -inf)), rcubic::invalid_argument);
  CHECK_THROWS_AS(c.evaluate(std::nextafter(above, inf)), rcubic::invalid_argument);
  CHECK_THROWS_AS(c.evaluate(b + 1e-9), rcubic::invalid_argument);
  CHECK_THROWS_AS(c.evaluate(std::nan("")), rcubic::invalid_argument);
  CHECK_THROWS_AS(c.evaluate(inf), rcubic::invalid_argument);
}

}  // namespace

TEST_CASE("evaluation within 4 epsilon of an end is clamped to the end and beyond it throws",
          "[spline][evaluate][clamp]") {
  // t_0 = 3, t_n = 8: slack = 32 eps = 4 ulps of 8 and 16 ulps of 3.
  const auto keys = random_walk(5, 0.7, 11, 1.0, 3.0);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::clamped(V3{0.1, -0.2, 0.3}));
  check_clamping(s, 3.0, 8.0);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(s.evaluate(steps_from(8.0, 4, inf)).t == 8.0);
  CHECK_THROWS_AS(s.evaluate(steps_from(8.0, 5, inf)), rcubic::invalid_argument);
  CHECK(s.evaluate(steps_from(3.0, 16, -inf)).t == 3.0);
  CHECK_THROWS_AS(s.evaluate(steps_from(3.0, 17, -inf)), rcubic::invalid_argument);

  // Negative times, t_0 the larger in magnitude: slack = 4 eps 4096 = 4 ulps of 4096 and 32
  // ulps of 1024.
  const auto neg = random_walk(4, 0.5, 12, 768.0, -4096.0);
  const CubicSpline sn(neg, EndCondition::natural(), EndCondition::natural());
  check_clamping(sn, -4096.0, -1024.0);

  // A 100 Hz grid computed as t_0 + k (1 / rate) ends one ulp past t_n = 9.1; it is accepted
  // as t_n.
  auto grid_keys = random_walk(5, 0.7, 13, 1.2, 3.0);
  grid_keys.back().t = 9.1;
  const CubicSpline g(grid_keys, EndCondition::natural(), EndCondition::natural());
  const double last = 3.0 + 610 * (1 / 100.0);
  CHECK(last == std::nextafter(9.1, inf));
  CHECK(g.evaluate(last).t == 9.1);
}

TEST_CASE("a Hermite segment clamps evaluation at its ends by the same rule",
          "[spline][evaluate][clamp]") {
  const V3 V0{0.3, 0.1, -0.2}, V1{-0.1, 0.4, 0.2};
  const HermiteSegment h(0.5, SO3<double>::exp(V3{0.1, 0.2, 0.3}), V0, 2.5,
                         SO3<double>::exp(V3{0.9, -0.4, 0.6}), V1);
  check_clamping(h, 0.5, 2.5);
  std::vector<double> t{0.5, 1.0, 2.5};
  std::vector<SplineSample> out(3);
  h.evaluate(t, out);
  for (std::size_t k = 0; k < t.size(); ++k)
    CHECK(same_bits(out[k], h.evaluate(t[k])));
}

TEST_CASE("batch evaluation equals one evaluate per point bit for bit in any order",
          "[spline][evaluate][batch]") {
  const auto keys = random_walk(30, 0.8, 21, 0.7, 1.0);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const auto knots = s.times();
  const double a = knots.front(), b = knots.back();
  // Sorted: a dense grid, every knot exactly (V'' jumps there: the segment starting there must
  // be chosen, as evaluate does), repeated times, and the clamped ends.
  std::vector<double> t;
  t.push_back(a - 4 * eps * std::abs(b));  // 88 eps below a = 1: exact, on the rule
  for (int k = 0; k <= 5000; ++k)
    t.push_back(a + (b - a) * k / 5000.0);
  t.insert(t.end(), knots.begin(), knots.end());
  t.push_back(knots[7]);
  t.push_back(std::nextafter(b, 2 * b));
  std::sort(t.begin(), t.end());
  // Sparse sorted times jump over many steps (the walk gives way to a search).
  std::vector<double> sparse{a, knots[3], knots[20] + 0.1, knots[29], b};
  // Unsorted: the same dense times shuffled, and descending.
  std::vector<double> shuffled = t;
  std::mt19937_64 rng(5);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  std::vector<double> descending(t.rbegin(), t.rend());

  for (const std::vector<double>* times : {&t, &sparse, &shuffled, &descending}) {
    std::vector<SplineSample> out(times->size());
    s.evaluate(*times, out);
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < times->size(); ++k)
      mismatches += !same_bits(out[k], s.evaluate((*times)[k]));
    CHECK(mismatches == 0);
    // The planning sampler goes through the batch member and gives the same samples.
    std::vector<SplineSample> via(times->size());
    rcubic::sample(s, std::span<const double>(*times), std::span(via));
    mismatches = 0;
    for (std::size_t k = 0; k < times->size(); ++k)
      mismatches += !same_bits(out[k], via[k]);
    CHECK(mismatches == 0);
  }
  // At a knot the batch takes V'' of the segment that starts there.
  std::vector<double> at_knot{knots[10]};
  std::vector<SplineSample> one(1);
  s.evaluate(at_knot, one);
  CHECK(same_bits(one[0].ddV, s.segment_data(10).ddV0()));
  // Empty batches are fine.
  s.evaluate(std::span<const double>(), std::span<SplineSample>());
}

TEST_CASE("batch evaluation rejects bad input before writing anything",
          "[spline][evaluate][batch][errors]") {
  const auto keys = random_walk(6, 0.6, 31, 1.0, 0.0);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  SplineSample sentinel;
  sentinel.t = -42.0;
  std::vector<double> t{0.0, 1.5, 3.0};
  std::vector<SplineSample> small(2, sentinel);
  CHECK_THROWS_AS(s.evaluate(t, small), rcubic::invalid_argument);
  for (const auto& p : small)
    CHECK(p.t == -42.0);
  for (const double bad :
       {6.0 + 1e-9, -1e-9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> tb{0.0, 1.5, bad, 3.0};
    std::vector<SplineSample> out(tb.size(), sentinel);
    CHECK_THROWS_AS(s.evaluate(tb, out), rcubic::invalid_argument);
    for (const auto& p : out)
      CHECK(p.t == -42.0);  // nothing written, not even the times before the bad one
  }
  std::vector<SplineSample> out(t.size());
  try {
    s.evaluate(t, small);
    FAIL("no exception");
  } catch (const rcubic::invalid_argument& e) {
    CHECK(std::string(e.what()) == "CubicSpline::evaluate: 3 times but room for 2 samples");
  }
}
