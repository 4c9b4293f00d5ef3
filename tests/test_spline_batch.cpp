// CubicSpline::evaluate and HermiteSegment::evaluate: the end clamping rule (both sides of it
// at both ends) and the batch member (bitwise against one evaluate per point, for sorted,
// unsorted and far-jumping times; no partial result on bad input), the keyframes and knot data
// met to rounding, and the continued ends (bitwise in batches; bad times throw).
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

#include "support/irregular_keyframes.hpp"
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

namespace {

double angle_between(const SO3<double>& a, const SO3<double>& b) {
  return rcubic::norm((a.inverse() * b).log());
}

double max_norm3(const V3& a, const V3& b, const V3& c) {
  return std::max({rcubic::norm(a), rcubic::norm(b), rcubic::norm(c)});
}

/// The worst defects of `s` at its knots, each divided by what rounding allows there: the
/// keyframe (x(t_i) against R_i, 4 eps rad) and the jumps of x, V and V' between the left
/// limit (the last double before t_i, in segment i - 1) and t_i (segment i). Over that ulp
/// dt the curve itself moves by |V| dt, |V'| dt and |V''| dt; rounding of the evaluation adds
/// a few eps of the rates' size (|V|, |V'| h^-1, |V''| h, max over both sides).
struct KnotDefects {
  double keyframe = 0, x = 0, V = 0, dV = 0;
};

template <class Keys>
KnotDefects knot_defects(const CubicSpline<>& s, const Keys& keys) {
  KnotDefects d;
  const auto t = s.times();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const SplineSample r = s.evaluate(t[i]);
    d.keyframe = std::max(d.keyframe, angle_between(r.x, keys[i].R) / (4 * eps));
    if (i == 0) continue;
    const double tl = std::nextafter(t[i], -std::numeric_limits<double>::infinity());
    const SplineSample l = s.evaluate(tl);
    const double dt = t[i] - tl, h = t[i] - t[i - 1];
    const double scale =
        max_norm3(r.V, r.dV * h, r.ddV * (h * h)) + max_norm3(l.V, l.dV * h, l.ddV * (h * h));
    const double round = 4 * eps * scale;
    d.x = std::max(d.x, angle_between(l.x, r.x) / (4 * eps + rcubic::norm(r.V) * dt));
    d.V = std::max(d.V, rcubic::norm(l.V - r.V) * h / (round + rcubic::norm(r.dV) * dt * h));
    d.dV = std::max(d.dV, rcubic::norm(l.dV - r.dV) * h * h /
                              (round + (rcubic::norm(l.ddV) + rcubic::norm(r.ddV)) * dt * h * h));
  }
  return d;
}

}  // namespace

TEST_CASE("the evaluated spline meets its keyframes and knot data to rounding on hard sets",
          "[spline][evaluate][knots]") {
  // The solver's own end mismatches (the residual, 1e-13 to 1e-11 here) are 1e3-1e5 times
  // what these checks allow; the knot correction (spline/detail/knot_correction.hpp) removes
  // them. Irregular walks of up to 2.5 rad per interval with speed ratios up to 3, natural,
  // clamped and periodic ends.
  const V3 w0{0.4, -0.3, 0.2}, w1{-0.5, 0.1, 0.6};
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto keys = rcubic::test::irregular_walk(2.5, 3, seed, 12);
    const auto loop = rcubic::test::irregular_loop(2.5, 3, seed, 8);
    const CubicSpline natural(keys, EndCondition::natural(), EndCondition::natural());
    const CubicSpline clamped(keys, EndCondition::clamped(w0), EndCondition::clamped(w1));
    const CubicSpline periodic(loop, EndCondition::periodic(), EndCondition::periodic());
    for (const auto* s : {&natural, &clamped, &periodic}) {
      const KnotDefects d = knot_defects(*s, s == &periodic ? loop : keys);
      INFO("seed " << seed
                   << (s == &natural   ? " natural"
                       : s == &clamped ? " clamped"
                                       : " periodic")
                   << ": residual " << s->residual() << ", defects in rounding units: keyframe "
                   << d.keyframe << ", x " << d.x << ", V " << d.V << ", V' " << d.dV);
      CHECK(d.keyframe <= 1);
      CHECK(d.x <= 1);
      CHECK(d.V <= 1);
      CHECK(d.dV <= 1);
    }
    // The end conditions hold at t_n to rounding too (the last segment is corrected to them).
    const double hn = keys.back().t - keys[keys.size() - 2].t;
    const SplineSample n = natural.evaluate(keys.back().t);
    CHECK(rcubic::norm(n.dV) * hn <= 4 * eps * max_norm3(n.V, n.dV * hn, n.ddV * hn * hn));
    const SplineSample c = clamped.evaluate(keys.back().t);
    CHECK(rcubic::norm(c.V - w1) <= 4 * eps * max_norm3(c.V, c.dV * hn, c.ddV * hn * hn));
    const SplineSample p0 = periodic.evaluate(loop.front().t),
                       pn = periodic.evaluate(loop.back().t);
    const double hp = loop.back().t - loop[loop.size() - 2].t;
    const double pscale = max_norm3(pn.V, pn.dV * hp, pn.ddV * hp * hp);
    CHECK(rcubic::norm(pn.V - p0.V) <= 4 * eps * pscale);
    CHECK(rcubic::norm(pn.dV - p0.dV) * hp <= 4 * eps * pscale);
  }
  // A Hermite segment meets x1 and V1 at t1.
  const V3 V0{0.3, 0.1, -0.2}, V1{-0.1, 0.4, 0.2};
  const SO3<double> x1 = SO3<double>::exp(V3{2.1, -0.4, 0.6});
  const HermiteSegment h(0.5, SO3<double>::exp(V3{0.1, 0.2, 0.3}), V0, 2.5, x1, V1);
  const SplineSample e = h.evaluate(2.5);
  CHECK(angle_between(e.x, x1) <= 4 * eps);
  CHECK(rcubic::norm(e.V - V1) <= 4 * eps * max_norm3(e.V, e.dV * 2.0, e.ddV * 4.0));
}

TEST_CASE("continued ends: the batch equals single evaluation bit for bit, and bad times throw",
          "[spline][evaluate][extrapolation]") {
  const auto keys = rcubic::test::irregular_walk(2.5, 3, 2, 12);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const double a = keys.front().t, b = keys.back().t, span = b - a;
  constexpr auto cont = rcubic::Extrapolation::continue_cubic;
  std::vector<double> t;
  for (int k = -200; k <= 1200; ++k)
    t.push_back(a + span * k / 1000.0);  // 20 % of the span beyond each end
  t.push_back(std::nextafter(a, -1e300));
  t.push_back(std::nextafter(b, 1e300));
  std::vector<double> shuffled = t;
  std::mt19937_64 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (const std::vector<double>* times : {&t, &shuffled}) {
    std::vector<SplineSample> out(times->size()), via(times->size());
    s.evaluate(*times, out, cont);
    rcubic::sample(s, std::span<const double>(*times), std::span(via), cont);
    std::size_t mismatches = 0;
    for (std::size_t k = 0; k < times->size(); ++k) {
      const SplineSample one = s.evaluate((*times)[k], cont);
      mismatches += !same_bits(out[k], one) + !same_bits(via[k], one);
      CHECK(one.t == (*times)[k]);  // no clamping when continuing
    }
    CHECK(mismatches == 0);
  }
  // Inside [t_0, t_n] continuing changes nothing; outside, the default still throws.
  CHECK(same_bits(s.evaluate(a + 0.3 * span, cont), s.evaluate(a + 0.3 * span)));
  CHECK_THROWS_AS(s.evaluate(b + 1e-6), rcubic::invalid_argument);
  std::vector<double> outside{a, b + 1e-6};
  std::vector<SplineSample> two(2);
  CHECK_THROWS_AS(rcubic::sample(s, std::span<const double>(outside), std::span(two)),
                  rcubic::invalid_argument);
  // Not finite, or too far to continue (more Taylor steps than a segment may take).
  CHECK_THROWS_AS(s.evaluate(std::nan(""), cont), rcubic::invalid_argument);
  CHECK_THROWS_AS(s.evaluate(-std::numeric_limits<double>::infinity(), cont),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(s.evaluate(b + 1e12 * span, cont), rcubic::invalid_argument);
  std::vector<double> with_nan{a - 1.0, std::nan("")};
  SplineSample sentinel;
  sentinel.t = -42.0;
  std::vector<SplineSample> kept(2, sentinel);
  CHECK_THROWS_AS(s.evaluate(with_nan, kept, cont), rcubic::invalid_argument);
  CHECK(kept[0].t == -42.0);
}
