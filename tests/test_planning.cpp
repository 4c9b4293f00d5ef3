// Planning on Riemannian cubic splines (rcubic/planning.hpp) against independent values:
// brute-force sampling of CVODE solutions from the knot data, CVODE re-integrations of
// retimed splines, central differences of full solves, numerical differentiation, the exact
// SLERP case, and Eigen's own conversions.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <type_traits>
#include <utility>
#include <vector>

#include "support/cvode_reference.hpp"
#include "support/planning_keyframes.hpp"
#include "support/random.hpp"

using CubicSpline = rcubic::CubicSpline<>;
using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

/// Keyframes along a random walk R_{i+1} = R_i exp(step u_i), with intervals drawn from
/// [hmin, hmax] (uneven, so that retiming and time optimisation have something to do).
std::vector<Keyframe> random_keys(int n, double step, std::uint32_t seed, double hmin = 0.5,
                                  double hmax = 2.0, double t0 = 0.3) {
  rcubic::test::Random rng(seed);
  std::vector<Keyframe> keys;
  SO3<double> R = SO3<double>::exp(rng.vec(2.0));
  double t = t0;
  for (int i = 0; i <= n; ++i) {
    keys.push_back(Keyframe{t, R});
    R = R * SO3<double>::exp(rng.vec_with_norm(step * 0.5, step * 1.5));
    t += rng.uniform(hmin, hmax);
  }
  return keys;
}

double dist(const SO3<double>& a, const SO3<double>& b) {
  return rcubic::frobenius_norm(a.matrix() - b.matrix());
}

/// CVODE from segment i's knot data at `times` (inside [t_i, t_{i+1}], sorted).
template <class Spline>
rcubic::CvodeSolution cvode_on(const Spline& s, std::size_t i, const std::vector<double>& times) {
  return rcubic::solve_cvode(s.segment_data(i), s.keyframe(i), times,
                             rcubic::test::reference_cvode_options());
}

/// Brute-force max over a segment of |V| (rate) or |V'| (!rate) from CVODE on the knot
/// data: m points evenly over the segment, then m points over the two sample intervals
/// around the best one. Returns (max, where).
template <class Spline>
std::pair<double, double> brute_max(const Spline& s, std::size_t i, int m, bool rate) {
  const double a = s.times()[i], b = s.times()[i + 1];
  auto best_of = [&](const std::vector<double>& ts) {
    const auto sol = cvode_on(s, i, ts);
    double best = -1, where = a;
    for (const auto& p : sol.samples) {
      const double v = rcubic::norm(rate ? p.V : p.dV);
      if (v > best) {
        best = v;
        where = p.t;
      }
    }
    return std::pair{best, where};
  };
  std::vector<double> ts;
  for (int j = 0; j <= m; ++j)
    ts.push_back(j == m ? b : a + (b - a) * j / m);
  const auto coarse = best_of(ts);
  const double dt = (b - a) / m;
  const double lo = std::max(a, coarse.second - dt), hi = std::min(b, coarse.second + dt);
  ts.clear();
  for (int j = 0; j <= m; ++j)
    ts.push_back(j == m ? hi : lo + (hi - lo) * j / m);
  auto fine = best_of(ts);
  return fine.first >= coarse.first ? fine : coarse;
}

/// A spline through three samples of one fast-spinning Riemannian cubic, clamped with its
/// end velocities, so that it is that cubic. At t = 0 the cubic has V = (0, 0, 6),
/// V' = (1, 0, 0), V'' = (0, -5, 0): then d/dt |V'|^2 = 2 V'.V'' = 0 and
/// d^2/dt^2 |V'|^2 / 2 = C.V'' = -5 < 0 (C = V'' - V' x V = (0, 1, 0)), so |V'| has a
/// maximum inside the segment [-0.3, 0.05] (rare: on slow splines |V'|^2 is convex).
CubicSpline fast_spin_spline() {
  // Data at t = -0.3 by integrating the reversed cubic W(s) = -V(-s) (W''' = W'' x W too).
  const auto back = rcubic::solve_cvode(
      rcubic::LieQuadratic<double>(0.0, V3{0, 0, -6}, V3{1, 0, 0}, V3{0, 5, 0}),
      SO3<double>::identity(), std::vector<double>{0.3}, rcubic::test::reference_cvode_options());
  const auto& b = back.samples.back();
  const rcubic::LieQuadratic<double> lq(-0.3, -1.0 * b.V, b.dV, -1.0 * b.ddV);
  const auto fwd =
      rcubic::solve_cvode(lq, SO3<double>::identity(), std::vector<double>{-0.3, 0.05, 0.4},
                          rcubic::test::reference_cvode_options());
  std::vector<Keyframe> keys;
  for (const auto& p : fwd.samples)
    keys.push_back(Keyframe{p.t, p.x});
  const CubicSpline s(keys, EndCondition::clamped(fwd.samples.front().V),
                      EndCondition::clamped(fwd.samples.back().V), {1e-13, 50});
  REQUIRE(rcubic::norm(s.evaluate(0.0).dV - V3{1, 0, 0}) <= 1e-9);  // it is that cubic
  return s;
}

/// J of the spline through the same rotations at times t (natural ends unless told, tight solve).
double energy_at(const CubicSpline& s, const std::vector<double>& t,
                 const rcubic::SplineEnds& ends = {}) {
  std::vector<Keyframe> keys;
  for (std::size_t i = 0; i < t.size(); ++i)
    keys.push_back(Keyframe{t[i], s.keyframe(i)});
  return CubicSpline(keys, ends.start, ends.end, {1e-12, 50}).energy();
}

/// A closed loop of n keyframes (keyframe n is keyframe 0) around the rotation vectors
/// 0.9 (cos phi, sin phi, 0.3 sin 2 phi), perturbed, at uneven times.
std::vector<Keyframe> loop_keys(int n, std::uint32_t seed) {
  rcubic::test::Random rng(seed);
  const SO3<double> base = SO3<double>::exp(rng.vec(2.0));
  std::vector<Keyframe> keys;
  double t = 0.2;
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * k / n;
    const V3 r = V3{0.9 * std::cos(phi), 0.9 * std::sin(phi), 0.3 * std::sin(2 * phi)} +
                 (k % n == 0 ? V3{} : rng.vec(0.15));
    keys.push_back(Keyframe{t, k == n ? keys.front().R : base * SO3<double>::exp(r)});
    t += rng.uniform(0.4, 2.0);
  }
  return keys;
}

/// The largest jump of x, V or V' across the wrap of a periodic spline (t_n against t_0).
double wrap_jump(const CubicSpline& s) {
  const auto a = s.evaluate(s.times().front()), b = s.evaluate(s.times().back());
  return std::max({dist(a.x, b.x), rcubic::norm(a.V - b.V), rcubic::norm(a.dV - b.dV)});
}

}  // namespace

TEST_CASE("exact extrema match brute-force sampling of CVODE from the knot data",
          "[planning][extrema]") {
  Catch::StringMaker<double>::precision = 17;
  const auto natural = EndCondition::natural();
  const auto keys = random_keys(4, 1.0, 11);
  // A tight solve: CVODE on segment i's knot data matches the spline on that segment to the
  // solve's tolerance (at the right end, evaluate uses segment i + 1, continuous to that
  // tolerance), and this test is about the extrema, not the solve.
  const rcubic::SplineOptions tight{.residual_tolerance = 1e-13, .max_iterations = 50};
  const CubicSpline natural_spline(keys, natural, natural, tight);
  const CubicSpline clamped_spline(keys, EndCondition::clamped(V3{0.3, -0.2, 0.5}),
                                   EndCondition::clamped(V3{0, 0, 0}), tight);
  const CubicSpline spin_spline = fast_spin_spline();
  int interior_rates = 0, interior_accels = 0;
  for (const CubicSpline* s : {&natural_spline, &clamped_spline, &spin_spline}) {
    const auto rates = rcubic::segment_max_rates(*s);
    const auto accels = rcubic::segment_max_accelerations(*s);
    REQUIRE(rates.size() == s->segments());
    // 10^5 points over the spline, 2.5e4 per segment, then 2.5e4 around each best sample.
    const int m = 25000;
    for (std::size_t i = 0; i < s->segments(); ++i) {
      for (const bool rate : {true, false}) {
        const rcubic::Extremum e = rate ? rates[i] : accels[i];
        CAPTURE(i, rate, e.value, e.t);
        REQUIRE(e.segment == i);
        REQUIRE(e.t >= s->times()[i]);
        REQUIRE(e.t <= s->times()[i + 1]);
        const auto [bv, bt] = brute_max(*s, i, m, rate);
        CAPTURE(bv, bt, (e.value - bv) / bv);
        CHECK(std::abs(e.value - bv) <= 1e-12 * bv);
        CHECK(std::abs(e.t - bt) <= 1e-6 * (s->times()[i + 1] - s->times()[i]));
        const bool interior = e.t != s->times()[i] && e.t != s->times()[i + 1];
        (rate ? interior_rates : interior_accels) += interior;
      }
    }
    const auto whole = rcubic::max_rate(*s);
    CHECK(whole.value == std::max_element(rates.begin(), rates.end(), [](auto& x, auto& y) {
                           return x.value < y.value;
                         })->value);
    CHECK(rcubic::max_acceleration(*s).value >= accels.front().value);
    CHECK(rcubic::max_rate(*s, 0).value == rates.front().value);
  }
  // The root search was exercised: some maxima are inside segments, not at knots.
  CHECK(interior_rates >= 2);
  CHECK(interior_accels >= 1);
  CHECK_THROWS_AS(rcubic::max_rate(natural_spline, 4), rcubic::invalid_argument);
}

TEST_CASE("extrema of a geodesic at constant speed and of a rest-to-rest slew",
          "[planning][extrema][exact]") {
  // Constant speed: |V| = theta / T everywhere, V' = 0 (phi is identically 0).
  const V3 axis = V3{1, 2, -2} / 3.0;
  const double theta = 1.2;
  std::vector<Keyframe> keys;
  for (int i = 0; i <= 3; ++i)
    keys.push_back(Keyframe{2.0 * i, SO3<double>::exp(axis * (theta * i))});
  const V3 w = axis * (theta / 2.0);
  const CubicSpline geodesic(keys, EndCondition::clamped(w), EndCondition::clamped(w));
  CHECK(std::abs(rcubic::max_rate(geodesic).value - theta / 2.0) <= 1e-13);
  CHECK(rcubic::max_acceleration(geodesic).value <= 1e-12);
  // Rest to rest about one axis: s(tau) = 3 tau^2 - 2 tau^3, peak rate 1.5 theta / T at
  // T / 2, peak acceleration 6 theta / T^2 at both ends.
  const double T = 3.0;
  const std::vector<Keyframe> slew{{0.0, SO3<double>::identity()},
                                   {T, SO3<double>::exp(axis * theta)}};
  const CubicSpline rest(slew, EndCondition::clamped(V3{}), EndCondition::clamped(V3{}));
  const auto r = rcubic::max_rate(rest);
  CHECK(std::abs(r.value - 1.5 * theta / T) <= 1e-13);
  CHECK(std::abs(r.t - T / 2) <= 1e-7);
  const auto a = rcubic::max_acceleration(rest);
  CHECK(std::abs(a.value - 6 * theta / (T * T)) <= 1e-13);
  CHECK((a.t == 0.0 || a.t == T));
}

TEST_CASE("world-frame rates match numerical differentiation of x(t) V(t)", "[planning][world]") {
  const auto keys = random_keys(3, 1.0, 5);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  auto omega = [&](double t) {
    const auto p = s.evaluate(t);
    return p.x * p.V;
  };
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double a = s.times()[i], b = s.times()[i + 1];
    for (const double f : {0.2, 0.5, 0.8}) {
      const double t = a + f * (b - a);
      const auto p = s.evaluate(t);
      const auto w = rcubic::world_rates(p);
      CHECK(rcubic::norm(w.omega - p.x * p.V) == 0.0);
      const double h = 1e-3;
      const V3 w_m2 = omega(t - 2 * h), w_m1 = omega(t - h), w0 = omega(t), w_p1 = omega(t + h),
               w_p2 = omega(t + 2 * h);
      // Fourth-order central differences: truncation ~h^4, rounding ~1e-16 / h^2.
      const V3 d1 = (w_m2 - w_p2 + 8.0 * (w_p1 - w_m1)) / (12 * h);
      const V3 d2 = (-1.0 * w_m2 + 16.0 * w_m1 - 30.0 * w0 + 16.0 * w_p1 - w_p2) / (12 * h * h);
      const double scale = rcubic::norm(w.domega) + rcubic::norm(w.ddomega) + 1.0;
      CAPTURE(i, f, rcubic::norm(d1 - w.domega), rcubic::norm(d2 - w.ddomega));
      CHECK(rcubic::norm(d1 - w.domega) <= 1e-10 * scale);
      CHECK(rcubic::norm(d2 - w.ddomega) <= 1e-8 * scale);
    }
  }
}

TEST_CASE("uniform retiming is the time-scaled spline and attains one limit",
          "[planning][retime]") {
  const auto keys = random_keys(5, 0.8, 21);
  const rcubic::SplineEnds clamped{EndCondition::clamped(V3{0.2, 0.1, -0.3}),
                                   EndCondition::clamped(V3{-0.1, 0.4, 0.0})};
  for (const bool natural : {true, false}) {
    const rcubic::SplineEnds ends = natural ? rcubic::SplineEnds{} : clamped;
    const CubicSpline s(keys, ends.start, ends.end);
    const double rate = rcubic::max_rate(s).value, accel = rcubic::max_acceleration(s).value;
    for (const auto& limits :
         {rcubic::Limits{.max_rate = 0.5 * rate}, rcubic::Limits{.max_acceleration = 3.0 * accel},
          rcubic::Limits{.max_rate = 0.7 * rate, .max_acceleration = 0.7 * accel},
          rcubic::Limits{.max_rate = 2.0 * rate, .max_acceleration = 0.1 * accel}}) {
      const double k = rcubic::uniform_time_scale(s, limits);
      const rcubic::Retiming<CubicSpline> retiming = rcubic::retimed_uniform(s, limits, ends);
      const CubicSpline& u = retiming.spline;
      CAPTURE(natural, k);
      // The report of a uniform retiming: every factor k, no iteration, its own duration.
      CHECK(retiming.factors == std::vector<double>(s.segments(), k));
      CHECK(retiming.iterations == 0);
      CHECK(retiming.converged);
      CHECK(std::abs(retiming.uniform_duration - (u.times().back() - u.times()[0])) <=
            1e-13 * retiming.uniform_duration);
      // t_0, the keyframes and their order are kept; intervals scale by k.
      REQUIRE(u.segments() == s.segments());
      CHECK(u.times()[0] == s.times()[0]);
      for (std::size_t i = 0; i <= s.segments(); ++i) {
        CHECK(std::abs(u.times()[i] - (s.times()[0] + k * (s.times()[i] - s.times()[0]))) <=
              1e-13 * (1 + std::abs(u.times()[i])));
        CHECK(dist(u.keyframe(i), s.keyframe(i)) == 0.0);
      }
      // The re-solved spline is the scaled original: x_new(t0 + k s) = x(t0 + s),
      // V_new = V / k, V'_new = V' / k^2.
      for (int j = 0; j <= 200; ++j) {
        const double sp = (s.times().back() - s.times()[0]) * j / 200;
        const auto p = s.evaluate(s.times()[0] + sp);
        const auto q = u.evaluate(std::min(u.times().back(), u.times()[0] + k * sp));
        CHECK(dist(p.x, q.x) <= 1e-9);
        CHECK(rcubic::norm(q.V - p.V / k) <= 1e-9 * rate / k);
        CHECK(rcubic::norm(q.dV - p.dV / (k * k)) <= 1e-9 * accel / (k * k));
      }
      // Both limits hold, and one is attained.
      const double ur = rcubic::max_rate(u).value, ua = rcubic::max_acceleration(u).value;
      const double rr = limits.max_rate ? ur / *limits.max_rate : 0;
      const double ra = limits.max_acceleration ? ua / *limits.max_acceleration : 0;
      CAPTURE(rr, ra);
      // Exact for the scaled original; the re-solved spline matches it to the solve's
      // tolerance (1e-10 scaled residual). Measured: 2.2e-16 (Newton ends far below it).
      CHECK(std::abs(std::max(rr, ra) - 1) <= 1e-9);
    }
  }
}

TEST_CASE(
    "per-interval retiming respects every limit on a CVODE re-integration and is never "
    "longer than uniform",
    "[planning][retime]") {
  // Uneven steps: some segments turn 0.2 rad, others 1.5 rad.
  rcubic::test::Random rng(3);
  std::vector<Keyframe> keys;
  SO3<double> R = SO3<double>::identity();
  for (int i = 0; i <= 6; ++i) {
    keys.push_back(Keyframe{0.5 + i, R});
    R = R * SO3<double>::exp(rng.vec_with_norm(i % 2 ? 0.2 : 1.5, i % 2 ? 0.2 : 1.5));
  }
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const double rate = rcubic::max_rate(s).value, accel = rcubic::max_acceleration(s).value;
  for (const auto& limits :
       {rcubic::Limits{.max_rate = 0.5 * rate}, rcubic::Limits{.max_acceleration = 0.5 * accel},
        rcubic::Limits{.max_rate = 0.6 * rate, .max_acceleration = 0.4 * accel}}) {
    const auto r = rcubic::retimed(s, limits);
    const CubicSpline u = rcubic::retimed_uniform(s, limits).spline;
    const double T = r.spline.times().back() - r.spline.times()[0];
    const double Tu = u.times().back() - u.times()[0];
    CAPTURE(T, Tu, r.uniform_duration, r.iterations);
    CHECK(T <= Tu * (1 + 1e-12));
    CHECK(std::abs(r.uniform_duration - Tu) <= 1e-12 * Tu);
    CHECK(T < 0.97 * Tu);  // these uneven keyframes leave slack to remove
    CHECK(r.spline.times()[0] == s.times()[0]);
    for (std::size_t i = 0; i <= s.segments(); ++i)
      CHECK(dist(r.spline.keyframe(i), s.keyframe(i)) == 0.0);
    // CVODE from the retimed spline's knot data, 2000 points per segment.
    double peak_rate = 0, peak_accel = 0;
    for (std::size_t i = 0; i < r.spline.segments(); ++i) {
      const double a = r.spline.times()[i], b = r.spline.times()[i + 1];
      std::vector<double> ts;
      for (int j = 0; j <= 2000; ++j)
        ts.push_back(j == 2000 ? b : a + (b - a) * j / 2000);
      for (const auto& p : cvode_on(r.spline, i, ts).samples) {
        peak_rate = std::max(peak_rate, rcubic::norm(p.V));
        peak_accel = std::max(peak_accel, rcubic::norm(p.dV));
      }
    }
    CAPTURE(peak_rate, peak_accel);
    // CVODE and the spline's dense output agree to ~1e-10 relative, the solve's tolerance.
    if (limits.max_rate) CHECK(peak_rate <= *limits.max_rate * (1 + 1e-9));
    if (limits.max_acceleration) CHECK(peak_accel <= *limits.max_acceleration * (1 + 1e-9));
  }
}

TEST_CASE("per-interval retiming iterates until every segment is at a limit",
          "[planning][retime]") {
  // Issue 20's 12-keyframe slew with limits at 60 % of its peaks: stopped after 29 solves (of
  // a budget of 30) with slack left, 0.1 % longer than converged.
  const auto keys = rcubic::test::slew_keys();
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const rcubic::Limits limits{.max_rate = 0.6 * rcubic::max_rate(s).value,
                              .max_acceleration = 0.6 * rcubic::max_acceleration(s).value};
  const auto r = rcubic::retimed(s, limits);
  const double T = r.spline.times().back() - r.spline.times()[0];
  CAPTURE(T, r.uniform_duration, r.iterations);
  CHECK(r.converged);
  CHECK(r.iterations < rcubic::RetimeOptions{}.max_iterations);
  CHECK(T < 0.5 * r.uniform_duration);
  // The limits from the exact maxima, one of them attained.
  const double rate = rcubic::max_rate(r.spline).value;
  const double accel = rcubic::max_acceleration(r.spline).value;
  CHECK(rate <= *limits.max_rate * (1 + 1e-12));
  CHECK(accel <= *limits.max_acceleration * (1 + 1e-12));
  CHECK(std::max(rate / *limits.max_rate, accel / *limits.max_acceleration) >= 1 - 1e-9);
  // Converged: every segment at a limit, to the tolerance (twice it: the returned spline is the
  // best candidate, solved again), in its peaks from CVODE on its knot data (brute_max, 400
  // points and a refinement), which also respect the limits.
  const double tol = rcubic::RetimeOptions{}.slack_tolerance;
  for (std::size_t i = 0; i < r.spline.segments(); ++i) {
    const double seg_rate = brute_max(r.spline, i, 400, true).first;
    const double seg_accel = brute_max(r.spline, i, 400, false).first;
    const double ratio =
        std::max(seg_rate / *limits.max_rate, std::sqrt(seg_accel / *limits.max_acceleration));
    CAPTURE(i, seg_rate, seg_accel, ratio);
    CHECK(ratio <= 1 + 1e-9);
    CHECK(ratio >= 1 - 2 * tol);
  }
}

TEST_CASE("per-interval retiming with clamped ends divides the end velocities by their factors",
          "[planning][retime]") {
  const auto keys = random_keys(4, 1.0, 31);
  const V3 v0{0.4, -0.3, 0.2}, v1{0.0, 0.0, 0.0};
  const rcubic::SplineEnds ends{EndCondition::clamped(v0), EndCondition::clamped(v1)};
  const CubicSpline s(keys, ends.start, ends.end);
  const rcubic::Limits limits{.max_rate = 0.5 * rcubic::max_rate(s).value};
  const auto r = rcubic::retimed(s, limits, ends);
  REQUIRE(r.factors.size() == s.segments());
  CHECK(rcubic::norm(r.spline.evaluate(r.spline.times()[0]).V - v0 / r.factors.front()) <=
        1e-9 * rcubic::norm(v0));
  // The clamp holds to the solve: its velocity mismatch times the interval is part of the
  // scaled residual (SplineOptions::residual_tolerance).
  const double h_last = r.spline.times().back() - r.spline.times()[r.spline.segments() - 1];
  CHECK(r.spline.residual() <= rcubic::SplineOptions{}.residual_tolerance);
  CHECK(rcubic::norm(r.spline.evaluate(r.spline.times().back()).V) <= r.spline.residual() / h_last);
  CHECK(rcubic::max_rate(r.spline).value <= *limits.max_rate * (1 + 1e-12));
  CHECK(r.spline.times().back() - r.spline.times()[0] <= r.uniform_duration * (1 + 1e-12));
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double h = s.times()[i + 1] - s.times()[i];
    const double hn = r.spline.times()[i + 1] - r.spline.times()[i];
    CHECK(std::abs(hn - r.factors[i] * h) <= 1e-12 * hn);
  }
}

TEST_CASE("dJ/dt_i is the jump of H = 2 <V, C> - |V'|^2 and matches central differences",
          "[planning][gradient]") {
  for (const std::uint32_t seed : {1u, 2u, 3u}) {
    const auto keys = random_keys(5, 0.9, seed);
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural(), {1e-12, 50});
    const auto g = rcubic::energy_gradient(s);
    REQUIRE(g.size() == s.segments() - 1);
    double gmax = 0;
    for (double v : g)
      gmax = std::max(gmax, std::abs(v));
    // The same jump from the constant H_k of each segment.
    for (std::size_t i = 1; i < s.segments(); ++i) {
      const double H0 = 2 * s.segment_data(i - 1).energy_invariant();
      const double H1 = 2 * s.segment_data(i).energy_invariant();
      CHECK(std::abs((H0 - H1) - g[i - 1]) <= 1e-7 * gmax);
    }
    for (std::size_t i = 1; i < s.segments(); ++i) {
      const double h = 1e-4 * (s.times()[i + 1] - s.times()[i - 1]);
      std::vector<double> tp(s.times().begin(), s.times().end()), tm = tp;
      tp[i] += h;
      tm[i] -= h;
      const double fd = (energy_at(s, tp) - energy_at(s, tm)) / (2 * h);
      CAPTURE(seed, i, g[i - 1], fd);
      CHECK(std::abs(fd - g[i - 1]) <= 1e-6 * gmax);
    }
  }
}

/// Checks, independently of the optimiser, that the times of `r` are a local minimum of J over
/// the interior knot times: cold solves (energy_at) at t_i -+ a thousandth of the adjacent
/// interval give a higher J, and central differences of J at a ten-thousandth give a gradient
/// below 1e-6 max_k |H_k| (they match the exact gradient to that at a generic point, the
/// gradient test above, and the gradient before the optimisation is of order max_k |H_k|).
template <class Optimisation>
void check_local_minimum(const Optimisation& r, const rcubic::SplineEnds& ends) {
  std::vector<double> t(r.spline.times().begin(), r.spline.times().end());
  const double J = energy_at(r.spline, t, ends);
  CHECK(std::abs(J - r.energy_after) <= 1e-9 * J);
  double H = 0;
  for (std::size_t k = 0; k < r.spline.segments(); ++k)
    H = std::max(H, std::abs(2 * r.spline.segment_data(k).energy_invariant()));
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    for (const double sign : {-1.0, 1.0}) {
      std::vector<double> tt = t;
      tt[i] += sign * 1e-3 * (sign > 0 ? t[i + 1] - t[i] : t[i] - t[i - 1]);
      const double Jm = energy_at(r.spline, tt, ends);
      CAPTURE(i, sign, J, Jm);
      CHECK(Jm > J);
    }
    const double h = 1e-4 * std::min(t[i + 1] - t[i], t[i] - t[i - 1]);
    std::vector<double> tp = t, tm = t;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (energy_at(r.spline, tp, ends) - energy_at(r.spline, tm, ends)) / (2 * h);
    CAPTURE(i, fd, H);
    CHECK(std::abs(fd) <= 1e-6 * H);
  }
}

TEST_CASE("optimise_times reaches a minimum of J over the interior knot times",
          "[planning][optimise]") {
  const auto keys = random_keys(6, 0.9, 7, 0.3, 2.5);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const auto r = rcubic::optimise_times(s);
  CAPTURE(r.energy_before, r.energy_after, r.relative_energy_gradient, r.iterations);
  CHECK(r.converged);
  CHECK(r.relative_energy_gradient <= 1e-8);
  CHECK(r.energy_after < r.energy_before);
  CHECK(r.energy_before == s.energy());
  CHECK(r.energy_after == r.spline.energy());
  CHECK(r.spline.times()[0] == s.times()[0]);
  CHECK(r.spline.times().back() == s.times().back());
  REQUIRE(r.gradient.size() == s.segments() - 1);
  check_local_minimum(r, {});
}

TEST_CASE("optimise_times converges with its defaults in at most 40 iterations on a slew",
          "[planning][optimise]") {
  // Issue 20's 12-keyframe slew at rest at both ends (tests/support/planning_keyframes.hpp),
  // where the BFGS iteration in the times took 76 iterations. The mild 30-keyframe walks, 3 of
  // 5 not converged in 200 iterations there, are the benchmark rows
  // BM_planning_optimise_times_family/1-5 and rcubic-knot-times (their cold solves cost this
  // test 45 s under the sanitizers), and python/tests/test_planning.py draws one.
  const rcubic::SplineEnds rest{EndCondition::clamped(V3{}), EndCondition::clamped(V3{})};
  for (const auto& [keys, ends] : {std::pair{rcubic::test::slew_keys(), rest},
                                   std::pair{rcubic::test::slew_keys(), rcubic::SplineEnds{}}}) {
    const CubicSpline s(keys, ends.start, ends.end);
    const auto r = rcubic::optimise_times(s);
    CAPTURE(keys.size(), r.energy_before, r.energy_after, r.relative_energy_gradient, r.iterations,
            r.solves);
    CHECK(r.converged);
    CHECK(r.iterations <= 40);
    CHECK(r.relative_energy_gradient <= rcubic::TimeOptimisationOptions{}.gradient_tolerance);
    CHECK(r.relative_energy_gradient == rcubic::relative_energy_gradient(r.spline));
    CHECK(r.energy_after < 0.5 * r.energy_before);
    check_local_minimum(r, ends);
  }
}

TEST_CASE("a rest-to-rest slew about one axis is SLERP with the cubic time scaling",
          "[planning][slerp][exact]") {
  const V3 axis = V3{2, -1, 2} / 3.0;
  const double theta = 2.0, t0 = 0.5, T = 4.0;
  const SO3<double> R0 = SO3<double>::exp(V3{0.3, 0.2, -0.1});
  const std::vector<Keyframe> keys{{t0, R0}, {t0 + T, R0 * SO3<double>::exp(axis * theta)}};
  const CubicSpline s(keys, EndCondition::clamped(V3{}), EndCondition::clamped(V3{}));
  double worst_x = 0, worst_v = 0;
  for (int j = 0; j <= 400; ++j) {
    const double tau = j / 400.0;
    const double sc = 3 * tau * tau - 2 * tau * tau * tau, ds = (6 * tau - 6 * tau * tau) / T;
    const auto p = s.evaluate(t0 + T * tau);
    worst_x = std::max(worst_x, dist(p.x, R0 * SO3<double>::exp(axis * (theta * sc))));
    worst_v = std::max(worst_v, rcubic::norm(p.V - axis * (theta * ds)));
  }
  CAPTURE(worst_x, worst_v);
  CHECK(worst_x <= 1e-14);
  CHECK(worst_v <= 1e-14);
}

TEST_CASE("Eigen round trips and keyframes from Eigen's coeffs order", "[planning][eigen]") {
  rcubic::test::Random rng(9);
  for (int k = 0; k < 20; ++k) {
    const SO3<double> r = SO3<double>::exp(rng.vec(3.0));
    const V3 v = rng.vec(2.0);
    CHECK(rcubic::norm(rcubic::from_eigen(rcubic::to_eigen(v)) - v) == 0.0);
    const Eigen::Matrix3d m = rcubic::to_eigen(r);
    CHECK(dist(rcubic::from_eigen<SO3<double>>(m), r) <= 1e-15);
    CHECK(rcubic::frobenius_norm(rcubic::from_eigen(m) - r.matrix()) == 0.0);
    const Eigen::Quaterniond q = rcubic::to_eigen<Eigen::Quaterniond>(r);
    CHECK(q.w() >= 0);
    // Eigen's own conversion: two formulas, each rounding (a few ulps in 9 entries).
    CHECK((q.toRotationMatrix() - m).norm() <= 4e-15);
    CHECK(dist(rcubic::from_eigen(q), r) <= 1e-15);
  }
  CHECK_THROWS_AS(rcubic::from_eigen<SO3<double>>(Eigen::Matrix3d(2 * Eigen::Matrix3d::Identity())),
                  rcubic::not_a_rotation);
  CHECK_THROWS_AS(rcubic::from_eigen(Eigen::Quaterniond(2, 0, 0, 0)), rcubic::not_a_rotation);

  // A user's quaternions arrive as Eigen storage (x, y, z, w), i.e. coeffs().
  const std::vector<double> times{0.0, 1.0, 2.5};
  const std::vector<std::array<double, 4>> xyzw{
      {0.0, 0.0, 0.0, 1.0}, {0.2, -0.1, 0.3, 0.9}, {-0.5, 0.4, 0.1, 0.3}};
  std::vector<Eigen::Quaterniond> eq;
  std::vector<std::array<double, 4>> wxyz;
  for (const auto& c : xyzw) {
    Eigen::Quaterniond e;
    e.coeffs() << c[0], c[1], c[2], c[3];  // coeffs() is (x, y, z, w)
    e.normalize();
    eq.push_back(e);
    wxyz.push_back({e.w(), e.x(), e.y(), e.z()});
  }
  const auto from_eigen = rcubic::keyframes_from_eigen(times, eq);
  const auto from_wxyz = rcubic::keyframes_from_quaternions(times, wxyz);
  std::vector<Eigen::Matrix3d> mats;
  for (const auto& e : eq)
    mats.push_back(e.toRotationMatrix());
  const auto from_mats = rcubic::keyframes_from_eigen(times, mats);
  for (std::size_t i = 0; i < times.size(); ++i) {
    CHECK(from_eigen[i].t == times[i]);
    CHECK(dist(from_eigen[i].R, from_wxyz[i].R) == 0.0);
    CHECK((rcubic::to_eigen(from_eigen[i].R) - eq[i].toRotationMatrix()).norm() <= 1e-15);
    CHECK(dist(from_mats[i].R, from_eigen[i].R) <= 1e-15);
  }
  // The trap: reading coeffs() as scalar-first gives another rotation.
  std::vector<std::array<double, 4>> wrong;
  for (const auto& e : eq)
    wrong.push_back({e.coeffs()[0], e.coeffs()[1], e.coeffs()[2], e.coeffs()[3]});
  CHECK(dist(rcubic::keyframes_from_quaternions(times, wrong)[1].R, from_eigen[1].R) > 0.1);
  CHECK_THROWS_AS(rcubic::keyframes_from_eigen(std::vector<double>{0.0}, eq),
                  rcubic::invalid_argument);
  mats[1](0, 0) += 0.01;
  CHECK_THROWS_WITH(rcubic::keyframes_from_eigen(times, mats),
                    Catch::Matchers::Contains("keyframe 1"));

  // Samples as Eigen.
  const CubicSpline s(from_eigen, EndCondition::natural(), EndCondition::natural());
  const auto p = s.evaluate(1.7);
  const rcubic::EigenSample e = rcubic::to_eigen(p);
  const auto w = rcubic::world_rates(p);
  CHECK(e.t == 1.7);
  CHECK((e.q.toRotationMatrix() - e.R).norm() <= 1e-15);
  CHECK((e.R - rcubic::to_eigen(p.x)).norm() == 0.0);
  CHECK(e.V == rcubic::to_eigen(p.V));
  CHECK(e.dV == rcubic::to_eigen(p.dV));
  CHECK(e.ddV == rcubic::to_eigen(p.ddV));
  CHECK((e.omega - e.R * e.V).norm() <= 1e-15 * (1 + e.V.norm()));
  CHECK(e.domega == rcubic::to_eigen(w.domega));
  CHECK(e.ddomega == rcubic::to_eigen(w.ddomega));
}

TEST_CASE("batch and uniform sampling and sign-continuous quaternion streams",
          "[planning][sampling]") {
  // A full turn about z over [0, 4]: w = cos(angle / 2) crosses 0 at the half turn.
  std::vector<Keyframe> keys;
  for (int i = 0; i <= 4; ++i)
    keys.push_back(Keyframe{1.0 * i, SO3<double>::exp(V3{0, 0, 0.5 * M_PI * i})});
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const std::vector<double> t{3.5, 0.0, 2.25, 4.0};
  std::vector<rcubic::SplineSample> out(t.size());
  rcubic::sample(s, std::span<const double>(t), std::span(out));
  for (std::size_t k = 0; k < t.size(); ++k) {
    CHECK(out[k].t == t[k]);
    CHECK(dist(out[k].x, s.evaluate(t[k]).x) == 0.0);
  }
  std::vector<rcubic::SplineSample> small(2);
  CHECK_THROWS_AS(rcubic::sample(s, std::span<const double>(t), std::span(small)),
                  rcubic::invalid_argument);

  const auto u = rcubic::sample_uniform(s, 101);
  REQUIRE(u.size() == 101);
  CHECK(u.front().t == 0.0);
  CHECK(u.back().t == 4.0);
  CHECK(std::abs(u[50].t - 2.0) <= 1e-15);
  CHECK_THROWS_AS(rcubic::uniform_times(s, 1), rcubic::invalid_argument);
  const auto hz = rcubic::times_at_rate(s, 100.0);
  REQUIRE(hz.size() == 401);
  CHECK(hz.back() == 4.0);
  CHECK(std::abs(hz[123] - 1.23) <= 1e-15);
  // Off the grid, t_n is appended: 0, 1/0.3 and 4 (2/0.3 > 4).
  CHECK(rcubic::times_at_rate(s, 0.3) == std::vector<double>{0.0, 1 / 0.3, 4.0});
  // On the grid to within 1e-9 of a period, t_n replaces the last grid time: at 3 + 1e-10 Hz,
  // 12 / rate = 4 - 1.3e-10 would be a second sample just before t_n.
  const auto near_grid = rcubic::times_at_rate(s, 3.0 + 1e-10);
  REQUIRE(near_grid.size() == 13);
  CHECK(near_grid.back() == 4.0);
  CHECK(near_grid[11] < 4.0 - 0.3);
  CHECK_THROWS_AS(rcubic::times_at_rate(s, 0.0), rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::times_at_rate(s, std::nan("")), rcubic::invalid_argument);

  // Raw quaternions (w >= 0) jump to -q after the half turn; the stream does not.
  int raw_jumps = 0, stream_jumps = 0;
  const auto q = rcubic::quaternion_stream(std::span<const rcubic::SplineSample>(u));
  for (std::size_t k = 1; k < u.size(); ++k) {
    const auto a = u[k - 1].x.quaternion(), b = u[k].x.quaternion();
    raw_jumps += (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0);
    stream_jumps += (q[k - 1][0] * q[k][0] + q[k - 1][1] * q[k][1] + q[k - 1][2] * q[k][2] +
                         q[k - 1][3] * q[k][3] <
                     0);
    // Same rotation either way.
    CHECK(dist(SO3<double>::from_quaternion(q[k][0], q[k][1], q[k][2], q[k][3]), u[k].x) <= 1e-15);
  }
  CHECK(raw_jumps == 1);
  CHECK(stream_jumps == 0);
  CHECK(q.back()[0] < -0.99);  // a full turn ends at -identity in the continuous stream
}

TEST_CASE("planning keeps periodic and world-frame clamped ends (the spline's own)",
          "[planning][ends]") {
  const auto periodic = EndCondition::periodic();
  const rcubic::SplineEnds loop_ends{periodic, periodic};
  const auto keys = loop_keys(6, 17);
  const CubicSpline s(keys, periodic, periodic, {1e-12, 50});
  // The gradient at the interior knots is the same jump of H, against central differences of
  // periodic solves.
  const auto g = rcubic::energy_gradient(s);
  double gmax = 0;
  for (double v : g)
    gmax = std::max(gmax, std::abs(v));
  for (std::size_t i = 1; i < s.segments(); ++i) {
    const double h = 1e-4 * (s.times()[i + 1] - s.times()[i - 1]);
    std::vector<double> tp(s.times().begin(), s.times().end()), tm = tp;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (energy_at(s, tp, loop_ends) - energy_at(s, tm, loop_ends)) / (2 * h);
    CAPTURE(i, g[i - 1], fd);
    CHECK(std::abs(fd - g[i - 1]) <= 1e-6 * gmax);
  }
  // Retiming and time optimisation without ends given: the results are periodic splines.
  const rcubic::Limits limits{.max_rate = 0.5 * rcubic::max_rate(s).value,
                              .max_acceleration = 0.5 * rcubic::max_acceleration(s).value};
  const auto r = rcubic::retimed(s, limits);
  const CubicSpline u = rcubic::retimed_uniform(s, limits).spline;
  const auto o = rcubic::optimise_times(s);
  CAPTURE(wrap_jump(r.spline), wrap_jump(u), wrap_jump(o.spline), o.relative_energy_gradient);
  for (const CubicSpline* p : {&r.spline, &u, &o.spline}) {
    CHECK(p->start_condition().is_periodic());
    CHECK(p->end_condition().is_periodic());
    CHECK(wrap_jump(*p) <= 1e-9);
  }
  CHECK(rcubic::max_rate(r.spline).value <= *limits.max_rate * (1 + 1e-12));
  CHECK(rcubic::max_acceleration(r.spline).value <= *limits.max_acceleration * (1 + 1e-12));
  CHECK(r.spline.times().back() - r.spline.times()[0] <= r.uniform_duration * (1 + 1e-12));
  CHECK(o.converged);
  CHECK(o.relative_energy_gradient <= 1e-8);
  CHECK(o.energy_after < o.energy_before);
  // A world-frame clamp stays one, divided by the factor: omega = x V at the retimed ends.
  const auto open = random_keys(4, 0.8, 23);
  const V3 w0{0.3, -0.4, 0.2}, w1{-0.2, 0.1, 0.5};
  const CubicSpline c(open, EndCondition::clamped_world(w0), EndCondition::clamped_world(w1));
  const rcubic::Limits rate_only{.max_rate = 0.5 * rcubic::max_rate(c).value};
  const double k = rcubic::uniform_time_scale(c, rate_only);
  const CubicSpline cu = rcubic::retimed_uniform(c, rate_only).spline;
  CHECK(cu.start_condition().kind == EndCondition::Kind::clamped_world);
  const auto a = cu.evaluate(cu.times().front());
  CHECK(rcubic::norm(a.x * a.V - w0 / k) <= 1e-9 * rcubic::norm(w0));
  const auto cr = rcubic::retimed(c, rate_only);
  const auto b = cr.spline.evaluate(cr.spline.times().back());
  CHECK(rcubic::norm(b.x * b.V - w1 / cr.factors.back()) <= 1e-9 * rcubic::norm(w1));
  // The same ends given explicitly are accepted (checked against the spline).
  const rcubic::SplineEnds world{EndCondition::clamped_world(w0), EndCondition::clamped_world(w1)};
  CHECK(rcubic::retimed_uniform(c, rate_only, world).spline.energy() == cu.energy());
}

TEST_CASE("planning rejects bad limits and end conditions that do not match the spline",
          "[planning][errors]") {
  const auto keys = random_keys(3, 0.7, 4);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  CHECK_THROWS_AS(rcubic::retimed_uniform(s, rcubic::Limits{}), rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::retimed_uniform(s, rcubic::Limits{.max_rate = -1.0}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::retimed(s, rcubic::Limits{.max_acceleration = std::nan("")}),
                  rcubic::invalid_argument);
  const rcubic::SplineEnds wrong{EndCondition::clamped(V3{1, 0, 0}), EndCondition::natural()};
  CHECK_THROWS_WITH(rcubic::retimed_uniform(s, rcubic::Limits{.max_rate = 1.0}, wrong),
                    Catch::Matchers::Contains("start end condition"));
  const CubicSpline c(keys, EndCondition::clamped(V3{0.1, 0.2, 0.3}), EndCondition::natural());
  CHECK_THROWS_AS(rcubic::optimise_times(c, rcubic::SplineEnds{}), rcubic::invalid_argument);
  const auto periodic = EndCondition::periodic();
  CHECK_THROWS_WITH(rcubic::retimed_uniform(s, rcubic::Limits{.max_rate = 1.0},
                                            rcubic::SplineEnds{periodic, periodic}),
                    Catch::Matchers::Contains("(periodic) is not the one"));
  const auto loop = loop_keys(4, 8);
  const CubicSpline closed(loop, periodic, periodic);
  CHECK_THROWS_WITH(
      rcubic::retimed_uniform(closed, rcubic::Limits{.max_rate = 1.0}, rcubic::SplineEnds{}),
      Catch::Matchers::Contains("(natural) is not the one"));
  // A spline at rest has no time scale that attains a limit.
  const std::vector<Keyframe> still{{0.0, SO3<double>::identity()}, {1.0, SO3<double>::identity()}};
  const CubicSpline rest(still, EndCondition::natural(), EndCondition::natural());
  CHECK_THROWS_WITH(
      rcubic::retimed_uniform(rest, rcubic::Limits{.max_rate = 1.0, .max_acceleration = 1.0}),
      Catch::Matchers::Contains("does not move"));
}

namespace {
/// Whether max_rate accepts T at the call (AttitudeSpline, rcubic/spline.hpp).
template <class T>
concept max_rate_accepts = requires(const T& s) {
  rcubic::max_rate(s);
};
}  // namespace

TEST_CASE("planning in long double agrees with double: max_rate, retimed, optimise_times",
          "[planning][long_double]") {
  using L = long double;
  // The check needs a long double wider than double (x87's 64-bit significand here).
  REQUIRE(std::numeric_limits<L>::digits > std::numeric_limits<double>::digits);
  // A type that is no AttitudeSpline is rejected at the call (the overload does not exist).
  static_assert(max_rate_accepts<CubicSpline> && max_rate_accepts<rcubic::CubicSpline<L>>);
  static_assert(!max_rate_accepts<rcubic::HermiteSegment<>> && !max_rate_accepts<double>);
  static_assert(std::is_same_v<decltype(rcubic::max_rate(std::declval<rcubic::CubicSpline<L>>())),
                               rcubic::BasicExtremum<L>>);

  // 5 keyframes: a few dozen solves in all, so the case stays cheap.
  const auto keys = random_keys(4, 0.9, 11, 0.5, 2.0);
  std::vector<rcubic::BasicKeyframe<L>> keys_l;
  for (const Keyframe& k : keys)
    keys_l.push_back({static_cast<L>(k.t), SO3<L>::cast(k.R)});
  // The double spline solved to a scaled residual of 1e-13, which bounds its error in V and V'
  // relative to their scale (tests/test_spline.cpp compares it with long double at 1e-12);
  // the long double spline to 1e-15, far below that.
  const rcubic::SplineOptions double_options{.residual_tolerance = 1e-13};
  const rcubic::SplineOptions long_options{.residual_tolerance = 1e-15};
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural(), double_options);
  const auto nat_l = rcubic::BasicEndCondition<L>::natural();
  const rcubic::CubicSpline<L> sl(keys_l, nat_l, nat_l, long_options);

  // max |V| per segment: the double value carries its spline's error (1e-13) and the search's
  // (1e-14 in |V|^2). Where the peak is may move much more on a flat peak, so the long double
  // peak's time is checked by the double spline's |V| there, which must be its peak as well.
  const auto rates = rcubic::segment_max_rates(s);
  const auto rates_l = rcubic::segment_max_rates(sl);
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double there = rcubic::norm(s.evaluate(static_cast<double>(rates_l[i].t)).V);
    CAPTURE(i, rates[i].value, static_cast<double>(rates_l[i].value), rates[i].t,
            static_cast<double>(rates_l[i].t), there);
    CHECK(std::abs(static_cast<double>(rates_l[i].value) - rates[i].value) <=
          1e-13 * rates[i].value);
    CHECK(std::abs(there - rates[i].value) <= 1e-13 * rates[i].value);
    CHECK(rates_l[i].segment == i);
  }
  const auto peak = rcubic::max_rate(s);
  CHECK(rcubic::max_rate(sl).segment == peak.segment);

  // Sampling, world rates and Eigen output in long double: the double spline's samples at the
  // same times, to its 1e-13 (scaled by the rates).
  const auto u = rcubic::sample_uniform(s, 9);
  const auto ul = rcubic::sample_uniform(sl, 9);
  static_assert(std::is_same_v<decltype(ul)::value_type, rcubic::BasicSplineSample<L>>);
  REQUIRE(ul.size() == u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const auto e = rcubic::to_eigen(ul[k]);
    static_assert(std::is_same_v<decltype(e), const rcubic::BasicEigenSample<L>>);
    const auto w = rcubic::world_rates(u[k]);
    CAPTURE(k, u[k].t);
    CHECK(std::abs(static_cast<double>(e.t) - u[k].t) <=
          4 * std::numeric_limits<double>::epsilon() * u[k].t);
    CHECK(dist(SO3<double>::cast(ul[k].x), u[k].x) <= 1e-13);
    CHECK((e.omega.cast<double>() - rcubic::to_eigen(w.omega)).norm() <= 1e-13 * peak.value);
  }
  // Keyframes from Eigen quaternions in long double: the rotations given, to long double rounding.
  std::vector<L> times_l;
  std::vector<Eigen::Quaternion<L>> quaternions_l;
  for (const auto& k : keys_l) {
    times_l.push_back(k.t);
    quaternions_l.push_back(rcubic::to_eigen<Eigen::Quaternion<L>>(k.R));
  }
  const auto from_eigen = rcubic::keyframes_from_eigen<L>(times_l, quaternions_l);
  REQUIRE(from_eigen.size() == keys_l.size());
  for (std::size_t i = 0; i < keys_l.size(); ++i) {
    CHECK(from_eigen[i].t == keys_l[i].t);
    CHECK(rcubic::frobenius_norm(from_eigen[i].R.matrix() - keys_l[i].R.matrix()) <=
          16 * std::numeric_limits<L>::epsilon());
  }

  // retimed: one limit is attained exactly by the exact result, so the double result's own
  // error is its gap to the nearer limit (in the factors: that gap for a rate, half of it for
  // an acceleration, which scales as 1 / k^2), plus its spline's 1e-13 in the peaks.
  const rcubic::Limits limits{.max_rate = 0.8 * peak.value, .max_acceleration = 0.4};
  const auto r =
      rcubic::retimed(s, limits, std::nullopt, rcubic::RetimeOptions{.spline = double_options});
  const auto rl =
      rcubic::retimed(sl, limits, std::nullopt, rcubic::RetimeOptions{.spline = long_options});
  auto gap = [&](const auto& spline) {
    using S = rcubic::spline_scalar_t<std::remove_cvref_t<decltype(spline)>>;
    return std::min(std::abs(1 - rcubic::max_rate(spline).value / static_cast<S>(*limits.max_rate)),
                    std::abs(1 - rcubic::max_acceleration(spline).value /
                                     static_cast<S>(*limits.max_acceleration)));
  };
  const double own = gap(r.spline);
  CAPTURE(r.iterations, rl.iterations, r.converged, rl.converged, own,
          static_cast<double>(gap(rl.spline)));
  CHECK(r.converged);
  CHECK(rl.converged);
  CHECK(gap(rl.spline) <= 1e-15L);  // the long double result is at its limit to its rounding
  REQUIRE(r.factors.size() == rl.factors.size());
  for (std::size_t i = 0; i < r.factors.size(); ++i) {
    CAPTURE(i, r.factors[i], static_cast<double>(rl.factors[i]));
    CHECK(std::abs(static_cast<double>(rl.factors[i]) - r.factors[i]) <=
          (own + 1e-13) * r.factors[i]);
  }
  CHECK(std::abs(static_cast<double>(rl.uniform_duration) - r.uniform_duration) <=
        1e-13 * r.uniform_duration);

  // optimise_times: the double run stops at a relative gradient <= 1e-9 (the default), so its
  // times are off the minimum by about H^-1 g, g its own dJ/dt_i and H the Hessian of J in
  // the interior times (central differences of energy_gradient, step 1e-5, in double). The
  // long double run, taken to a relative gradient of 1e-13, must be the double result moved
  // by that Newton step, to the double gradient's own accuracy (its spline's 1e-13 relative
  // to max |H_k|, over a curvature of the same order): 1e-13 of the time span.
  const auto o = rcubic::optimise_times(s, std::nullopt, {.spline = double_options});
  const auto ol = rcubic::optimise_times(sl, std::nullopt,
                                         {.gradient_tolerance = 1e-13, .spline = long_options});
  CAPTURE(o.iterations, ol.iterations, o.relative_energy_gradient,
          static_cast<double>(ol.relative_energy_gradient));
  REQUIRE(o.converged);
  REQUIRE(ol.converged);
  const auto t = o.spline.times();
  const auto tl = ol.spline.times();
  const auto m = static_cast<Eigen::Index>(t.size() - 2);  // interior knots
  auto gradient_at = [&](std::vector<double> tt, Eigen::Index j, double dt) {
    tt[static_cast<std::size_t>(j) + 1] += dt;
    std::vector<Keyframe> k;
    for (std::size_t i = 0; i < tt.size(); ++i)
      k.push_back(Keyframe{tt[i], s.keyframe(i)});
    return rcubic::energy_gradient(
        CubicSpline(k, EndCondition::natural(), EndCondition::natural(), double_options));
  };
  Eigen::MatrixXd H(m, m);
  Eigen::VectorXd g(m);
  const std::vector<double> at(t.begin(), t.end());
  for (Eigen::Index j = 0; j < m; ++j) {
    g[j] = o.gradient[static_cast<std::size_t>(j)];
    const auto up = gradient_at(at, j, 1e-5), down = gradient_at(at, j, -1e-5);
    for (Eigen::Index i = 0; i < m; ++i)
      H(i, j) = (up[static_cast<std::size_t>(i)] - down[static_cast<std::size_t>(i)]) / 2e-5;
  }
  const Eigen::VectorXd newton = H.lu().solve(g);
  const double span = t.back() - t.front();
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i) + 1;
    const double moved = t[k] - newton[i];
    CAPTURE(i, t[k], static_cast<double>(tl[k]), newton[i], static_cast<double>(tl[k] - moved));
    CHECK(std::abs(static_cast<double>(tl[k] - moved)) <= 1e-13 * span);
  }
  CHECK(tl.front() == static_cast<L>(t.front()));
  CHECK(tl.back() == static_cast<L>(t.back()));
  // J at the double times is within (1/2) g^T H^-1 g of the minimum (1e-20 here), so the two
  // energies differ by the double spline's own error in J.
  CHECK(std::abs(static_cast<double>(ol.energy_after) - o.energy_after) <= 1e-13 * o.energy_after);
}
