// Pose splines (rcubic/pose.hpp) against independent values: the tridiagonal solves against
// Eigen's dense LU, the Euclidean spline against exact cubics (which the clamped spline must
// reproduce) and its own defining conditions, the attitude part against CubicSpline alone,
// the linear extrema against refined dense sampling, and retimed pose splines against their
// limits, and pose splines rebuilt from their parts (the attitude from knot data, the position
// from checked moments) against the fitted ones, bit for bit. The position part against
// scipy's CubicSpline: python/tests/test_pose.py.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <rcubic/pose.hpp>
#include <span>
#include <vector>

#include "support/planning_keyframes.hpp"
#include "support/random.hpp"

using rcubic::EndCondition;
using rcubic::EuclideanCubicSpline;
using rcubic::Keyframe;
using rcubic::LinearEndCondition;
using rcubic::PoseEndCondition;
using rcubic::PoseSpline;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

struct PoseKeys {
  std::vector<Keyframe> keys;
  std::vector<V3> positions;
};

/// A random walk in attitude and position, intervals in [0.5, 2] (uneven).
PoseKeys random_pose_keys(int n, std::uint32_t seed, double t0 = 0.3) {
  rcubic::test::Random rng(seed);
  PoseKeys k;
  SO3<double> R = SO3<double>::exp(rng.vec(2.0));
  V3 p = rng.vec(3.0);
  double t = t0;
  for (int i = 0; i <= n; ++i) {
    k.keys.push_back(Keyframe{t, R});
    k.positions.push_back(p);
    R = R * SO3<double>::exp(rng.vec_with_norm(0.3, 1.0));
    p = p + rng.vec_with_norm(0.5, 2.0);
    t += rng.uniform(0.5, 2.0);
  }
  return k;
}

std::vector<double> times_of(const std::vector<Keyframe>& keys) {
  std::vector<double> t;
  for (const auto& k : keys)
    t.push_back(k.t);
  return t;
}

double dist(const V3& a, const V3& b) {
  return rcubic::norm(a - b);
}

}  // namespace

TEST_CASE("tridiagonal and cyclic tridiagonal solves match a dense LU", "[pose][solver]") {
  rcubic::test::Random rng(5);
  for (std::size_t m : {1u, 2u, 3u, 4u, 9u}) {
    for (const bool cyclic : {false, true}) {
      std::vector<double> lo(m), di(m), up(m), x(m);
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<int>(m), static_cast<int>(m));
      Eigen::VectorXd b(static_cast<int>(m));
      for (std::size_t i = 0; i < m; ++i) {
        lo[i] = rng.uniform(0.1, 1.0);
        up[i] = rng.uniform(0.1, 1.0);
        di[i] = lo[i] + up[i] + rng.uniform(0.1, 1.0);
        x[i] = rng.uniform(-1.0, 1.0);
        b(static_cast<int>(i)) = x[i];
        const int r = static_cast<int>(i);
        A(r, r) += di[i];
        if (i > 0) A(r, r - 1) += lo[i];
        if (i + 1 < m) A(r, r + 1) += up[i];
      }
      if (cyclic) {
        A(0, static_cast<int>(m) - 1) += lo[0];
        A(static_cast<int>(m) - 1, 0) += up[m - 1];
        rcubic::detail::solve_cyclic_tridiagonal(std::span<const double>(lo),
                                                 std::span<const double>(di),
                                                 std::span<const double>(up), std::span(x));
      } else {
        rcubic::detail::solve_tridiagonal(std::span<const double>(lo), std::span<const double>(di),
                                          std::span<const double>(up), std::span(x));
      }
      const Eigen::VectorXd ref = A.partialPivLu().solve(b);
      CAPTURE(m, cyclic);
      for (std::size_t i = 0; i < m; ++i)
        CHECK(std::abs(x[i] - ref(static_cast<int>(i))) <= 1e-14);
    }
  }
}

TEST_CASE("the clamped Euclidean spline reproduces a cubic and the natural one a line",
          "[pose][euclidean]") {
  // p(t) = a + b t + c t^2 + d t^3 is C^2 and cubic on every interval, so with its own end
  // velocities it is the clamped spline (the unique solution of the system).
  const V3 a{1, -2, 0.5}, b{0.3, 0.1, -0.7}, c{-0.2, 0.4, 0.05}, d{0.03, -0.01, 0.02};
  auto cubic = [&](double t) { return a + t * (b + t * (c + t * d)); };
  auto dcubic = [&](double t) { return b + t * (2.0 * c + 3.0 * t * d); };
  const std::vector<double> t{-1.0, -0.2, 0.5, 2.0, 2.3, 4.0};
  std::vector<V3> p;
  for (double ti : t)
    p.push_back(cubic(ti));
  const EuclideanCubicSpline<double> s(t, p, LinearEndCondition::clamped(dcubic(t.front())),
                                       LinearEndCondition::clamped(dcubic(t.back())));
  double worst = 0;
  for (int k = 0; k <= 400; ++k) {
    const double tk = t.front() + (t.back() - t.front()) * k / 400;
    const auto e = s.evaluate(tk);
    worst = std::max({worst, dist(e.p, cubic(tk)), dist(e.dp, dcubic(tk)),
                      dist(e.ddp, 2.0 * c + 6.0 * tk * d), dist(e.dddp, 6.0 * d)});
  }
  CHECK(worst <= 1e-13);
  // A line: natural ends (p'' = 0) hold, so it is the natural spline.
  std::vector<V3> line;
  for (double ti : t)
    line.push_back(a + ti * b);
  const EuclideanCubicSpline<double> l(t, line, LinearEndCondition::natural(),
                                       LinearEndCondition::natural());
  CHECK(l.energy() <= 1e-28);
  for (std::size_t i = 0; i <= l.segments(); ++i)
    CHECK(rcubic::norm(l.moment(i)) <= 1e-14);
  CHECK(dist(l.evaluate(1.1).dp, b) <= 1e-14);
}

TEST_CASE("the Euclidean spline is C^2 at the knots and across a periodic wrap, with its ends",
          "[pose][euclidean]") {
  const auto k = random_pose_keys(7, 11);
  const std::vector<double> t = times_of(k.keys);
  std::vector<V3> loop = k.positions;
  loop.back() = loop.front();
  const V3 v0{0.5, -1, 2}, v1{0, 0.3, -0.4};
  struct Case {
    LinearEndCondition start, end;
    const std::vector<V3>* p;
  };
  for (const Case& c :
       {Case{LinearEndCondition::natural(), LinearEndCondition::natural(), &k.positions},
        Case{LinearEndCondition::clamped(v0), LinearEndCondition::natural(), &k.positions},
        Case{LinearEndCondition::natural(), LinearEndCondition::clamped(v1), &k.positions},
        Case{LinearEndCondition::periodic(), LinearEndCondition::periodic(), &loop}}) {
    const EuclideanCubicSpline<double> s(t, *c.p, c.start, c.end);
    const std::size_t n = s.segments();
    CAPTURE(c.start.name(), c.end.name());
    for (std::size_t i = 0; i <= n; ++i) {
      // the left segment's cubic at t_i against the right one's (or across the wrap)
      const bool wrap = c.start.is_periodic() && (i == 0 || i == n);
      const auto left = s.evaluate_in(i == 0 ? n - 1 : i - 1, i == 0 ? t[n] : t[i]);
      const auto right = s.evaluate_in(i == n ? 0 : i, i == n ? t[0] : t[i]);
      CHECK(dist(s.evaluate_in(i == n ? n - 1 : i, t[i]).p, (*c.p)[i]) <= 1e-13);
      if ((i > 0 && i < n) || wrap) {
        CHECK(dist(left.p, right.p) <= 1e-13);
        CHECK(dist(left.dp, right.dp) <= 1e-13);
        CHECK(dist(left.ddp, right.ddp) <= 1e-13);
      }
    }
    const auto e0 = s.evaluate(t.front());
    const auto e1 = s.evaluate(t.back());
    if (c.start.is_clamped()) CHECK(dist(e0.dp, v0) <= 1e-13);
    if (c.end.is_clamped()) CHECK(dist(e1.dp, v1) <= 1e-13);
    if (c.start.kind == LinearEndCondition::Kind::natural) CHECK(rcubic::norm(e0.ddp) <= 1e-13);
    if (c.end.kind == LinearEndCondition::Kind::natural) CHECK(rcubic::norm(e1.ddp) <= 1e-13);
    // J by Simpson's rule on each segment (exact: |p''|^2 is quadratic there).
    double J = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double h = t[i + 1] - t[i];
      auto f = [&](double u) { return rcubic::squared_norm(s.evaluate_in(i, t[i] + u).ddp); };
      J += h / 6 * (f(0) + 4 * f(h / 2) + f(h));
    }
    CHECK(std::abs(J - s.energy()) <= 1e-13 * J);
  }
}

TEST_CASE("a pose spline's attitude is the CubicSpline alone and its position the Euclidean one",
          "[pose]") {
  const auto k = random_pose_keys(6, 21);
  const V3 w0{0.2, -0.1, 0.3}, v1{1, 0, -1};
  const PoseEndCondition start{EndCondition::clamped_world(w0), LinearEndCondition::natural()};
  const PoseEndCondition end{EndCondition::natural(), LinearEndCondition::clamped(v1)};
  const PoseSpline<double> s(k.keys, k.positions, start, end);
  const rcubic::CubicSpline<double> a(k.keys, start.attitude, end.attitude);
  const std::vector<double> t = times_of(k.keys);
  const EuclideanCubicSpline<double> p(t, k.positions, start.position, end.position);
  CHECK(s.attitude().energy() == a.energy());
  CHECK(s.position_energy() == p.energy());
  CHECK(s.energy(2.0) == a.energy() + p.energy() / 4);
  std::vector<double> ts;
  for (int j = 0; j <= 300; ++j)
    ts.push_back(j == 300 ? t.back() : t.front() + (t.back() - t.front()) * j / 300);
  for (double tk : t)
    ts.push_back(tk);  // knots, out of order: the batch searches backwards too
  std::vector<rcubic::PoseSample> batch(ts.size());
  s.evaluate(ts, batch);
  for (std::size_t j = 0; j < ts.size(); ++j) {
    const auto e = s.evaluate(ts[j]);
    const auto ea = a.evaluate(ts[j]);
    const auto ep = p.evaluate(ts[j]);
    CHECK(e.x.matrix() == ea.x.matrix());
    CHECK(e.V == ea.V);
    CHECK(e.dV == ea.dV);
    CHECK(e.ddV == ea.ddV);
    CHECK(e.p == ep.p);
    CHECK(e.dp == ep.dp);
    CHECK(e.ddp == ep.ddp);
    CHECK(e.dddp == ep.dddp);
    CHECK(batch[j].p == e.p);
    CHECK(batch[j].dddp == e.dddp);
    CHECK(batch[j].x.matrix() == e.x.matrix());
    CHECK(batch[j].ddV == e.ddV);
    const auto b = rcubic::linear_body_rates(e);
    CHECK(dist(e.x * b.velocity, e.dp) <= 1e-14 * (1 + rcubic::norm(e.dp)));
  }
  CHECK(dist(s.evaluate(t.back()).dp, v1) <= 1e-13);
  CHECK(dist(s.evaluate(t.front()).x * s.evaluate(t.front()).V, w0) <= 1e-9);
  const auto eig = rcubic::to_eigen(s.evaluate(1.0));
  CHECK(eig.p.x() == s.evaluate(1.0).p[0]);
  CHECK((eig.attitude.R - rcubic::to_eigen(s.evaluate(1.0).x)).norm() == 0.0);
  // body frame: x^T p' by Eigen's own product
  CHECK((eig.body_dp - eig.attitude.R.transpose() * eig.dp).norm() <= 1e-14 * eig.dp.norm());
  // positions from Eigen vectors: the same spline
  std::vector<Eigen::Vector3d> ep;
  for (const auto& q : k.positions)
    ep.emplace_back(q[0], q[1], q[2]);
  const PoseSpline<double> from_eigen(k.keys, rcubic::positions_from_eigen(ep), start, end);
  CHECK(from_eigen.evaluate(1.0).p == s.evaluate(1.0).p);
}

TEST_CASE("pose splines reject bad positions and end conditions with clear errors",
          "[pose][errors]") {
  const auto k = random_pose_keys(4, 3);
  const auto nat = PoseEndCondition::natural();
  using Catch::Matchers::Contains;
  std::vector<V3> short_p(k.positions.begin(), k.positions.end() - 1);
  CHECK_THROWS_WITH(PoseSpline<double>(k.keys, short_p, nat, nat),
                    Contains("4 positions for 5 keyframes"));
  std::vector<V3> bad = k.positions;
  bad[2][1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(PoseSpline<double>(k.keys, bad, nat, nat), Contains("position of keyframe 2"));
  const PoseEndCondition clamp{EndCondition::natural(), LinearEndCondition::clamped(V3{1, 0, 0})};
  CHECK_THROWS_WITH(PoseSpline<double>(k.keys, std::vector<V3>{}, clamp, nat),
                    Contains("needs positions"));
  const PoseEndCondition inf_clamp{EndCondition::natural(),
                                   LinearEndCondition::clamped(V3{0, HUGE_VAL, 0})};
  CHECK_THROWS_WITH(PoseSpline<double>(k.keys, k.positions, nat, inf_clamp),
                    Contains("clamped end linear velocity"));
  // Periodic: the rotations close, the positions do not.
  std::vector<Keyframe> loop = k.keys;
  loop.back().R = loop.front().R;
  const auto per = PoseEndCondition::periodic();
  CHECK_THROWS_WITH(PoseSpline<double>(loop, k.positions, per, per),
                    Contains("first and last positions to be the same"));
  const PoseEndCondition half{EndCondition::periodic(), LinearEndCondition::natural()};
  CHECK_THROWS_WITH(PoseSpline<double>(loop, k.positions, half, half),
                    Contains("close both parts"));
  CHECK_THROWS_AS(PoseSpline<double>(k.keys, k.positions, nat, nat).energy(0.0),
                  rcubic::invalid_argument);
  // The attitude spline cannot take linear limits.
  const rcubic::CubicSpline<double> a(k.keys, EndCondition::natural(), EndCondition::natural());
  CHECK_THROWS_WITH(rcubic::retimed_uniform(a, rcubic::Limits{.max_speed = 1.0}),
                    Contains("need a spline with positions"));
  // A pose spline takes no end conditions from the caller.
  const PoseSpline<double> s(k.keys, k.positions, nat, nat);
  CHECK_THROWS_WITH(
      rcubic::retimed_uniform(s, rcubic::Limits{.max_rate = 1.0}, rcubic::SplineEnds{}),
      Contains("give none"));
}

namespace {

/// max over a segment of |p'| (speed) or |p''| by 2000 samples refined by 2000 more around the
/// best one: a lower bound of the true maximum, within (h/2000)^2 |f''| of it.
double sampled_linear_max(const PoseSpline<double>& s, std::size_t i, bool speed) {
  const double a = s.times()[i], b = s.times()[i + 1];
  auto f = [&](double t) {
    const auto e = s.position().evaluate_in(i, t);
    return rcubic::norm(speed ? e.dp : e.ddp);
  };
  double best = -1, where = a;
  for (int j = 0; j <= 2000; ++j) {
    const double t = j == 2000 ? b : a + (b - a) * j / 2000;
    if (f(t) > best) best = f(t), where = t;
  }
  const double lo = std::max(a, where - (b - a) / 2000), hi = std::min(b, where + (b - a) / 2000);
  for (int j = 0; j <= 2000; ++j)
    best = std::max(best, f(lo + (hi - lo) * j / 2000));
  return best;
}

}  // namespace

TEST_CASE("exact max |p'| and |p''| match refined dense sampling", "[pose][extrema]") {
  const auto k = random_pose_keys(6, 31);
  const PoseEndCondition start{EndCondition::natural(), LinearEndCondition::clamped(V3{3, 0, 1})};
  const PoseSpline<double> s(k.keys, k.positions, start, PoseEndCondition::natural());
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const auto sp = rcubic::max_speed(s, i);
    const auto ac = rcubic::max_linear_acceleration(s, i);
    const double ref_sp = sampled_linear_max(s, i, true), ref_ac = sampled_linear_max(s, i, false);
    CAPTURE(i, sp.value, ref_sp, ac.value, ref_ac);
    CHECK(sp.value >= ref_sp * (1 - 1e-14));
    CHECK(sp.value <= ref_sp * (1 + 1e-9));
    CHECK(ac.value >= ref_ac * (1 - 1e-14));
    CHECK(ac.value <= ref_ac * (1 + 1e-9));
    CHECK(std::abs(rcubic::norm(s.position().evaluate_in(i, sp.t).dp) - sp.value) <=
          1e-14 * sp.value);
  }
  double largest = 0;
  for (const auto& e : rcubic::segment_max_speeds(s))
    largest = std::max(largest, e.value);
  CHECK(rcubic::max_speed(s).value == largest);
  // the attitude extrema take the pose spline as they take its attitude
  CHECK(rcubic::max_rate(s).value == rcubic::max_rate(s.attitude()).value);
  CHECK(rcubic::max_acceleration(s).value == rcubic::max_acceleration(s.attitude()).value);
}

namespace {

/// Peaks of |V|, |V'|, |p'|, |p''| from 400 samples per segment (the batch evaluation, with
/// both ends of every segment by its own cubic).
rcubic::detail::Peaks<double> sampled_peaks(const PoseSpline<double>& s) {
  rcubic::detail::Peaks<double> p;
  std::vector<double> ts;
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double a = s.times()[i], b = s.times()[i + 1];
    for (int j = 0; j < 400; ++j)
      ts.push_back(a + (b - a) * j / 400);
  }
  ts.push_back(s.times().back());
  std::vector<rcubic::PoseSample> out(ts.size());
  s.evaluate(ts, out);
  for (const auto& e : out) {
    p.rate = std::max(p.rate, rcubic::norm(e.V));
    p.acceleration = std::max(p.acceleration, rcubic::norm(e.dV));
    p.speed = std::max(p.speed, rcubic::norm(e.dp));
    p.linear_acceleration = std::max(p.linear_acceleration, rcubic::norm(e.ddp));
  }
  return p;
}

}  // namespace

TEST_CASE("retimed pose splines respect every limit, from samples and from the exact maxima",
          "[pose][retime]") {
  const auto k = random_pose_keys(6, 41);
  const PoseEndCondition start{EndCondition::clamped(V3{0.1, 0.2, -0.1}),
                               LinearEndCondition::clamped(V3{0.5, 0.5, 0})};
  const PoseSpline<double> s(k.keys, k.positions, start, PoseEndCondition::natural());
  const double rate = rcubic::max_rate(s).value, accel = rcubic::max_acceleration(s).value;
  const double speed = rcubic::max_speed(s).value;
  const double lin = rcubic::max_linear_acceleration(s).value;
  using L = rcubic::Limits;
  for (const L& limits : {L{.max_speed = 0.5 * speed}, L{.max_linear_acceleration = 0.4 * lin},
                          L{.max_rate = 0.7 * rate, .max_speed = 0.6 * speed},
                          L{0.8 * rate, 0.5 * accel, 0.7 * speed, 0.3 * lin}}) {
    const PoseSpline<double> u = rcubic::retimed_uniform(s, limits).spline;
    const auto r = rcubic::retimed(s, limits);
    const double Tu = u.times().back() - u.times().front();
    const double T = r.spline.times().back() - r.spline.times().front();
    CAPTURE(T, Tu, r.iterations);
    CHECK(T <= Tu * (1 + 1e-12));
    CHECK(u.times().front() == s.times().front());
    for (const PoseSpline<double>* p : {&u, &r.spline}) {
      for (std::size_t i = 0; i <= s.segments(); ++i) {
        CHECK(p->keyframe(i).matrix() == s.keyframe(i).matrix());
        CHECK(p->keyframe_position(i) == s.keyframe_position(i));
      }
      const auto sampled = sampled_peaks(*p);
      const rcubic::detail::Peaks<double> exact{
          rcubic::max_rate(*p).value, rcubic::max_acceleration(*p).value,
          rcubic::max_speed(*p).value, rcubic::max_linear_acceleration(*p).value};
      auto within = [](const std::optional<double>& limit, double sampled_v, double exact_v) {
        if (!limit) return true;
        return sampled_v <= *limit * (1 + 1e-9) && exact_v <= *limit * (1 + 1e-9) &&
               sampled_v <= exact_v * (1 + 1e-9);
      };
      CHECK(within(limits.max_rate, sampled.rate, exact.rate));
      CHECK(within(limits.max_acceleration, sampled.acceleration, exact.acceleration));
      CHECK(within(limits.max_speed, sampled.speed, exact.speed));
      CHECK(within(limits.max_linear_acceleration, sampled.linear_acceleration,
                   exact.linear_acceleration));
    }
    // uniform: one limit attained; the clamped velocities divided by the factor
    const double kf = rcubic::uniform_time_scale(s, limits);
    const double attained = rcubic::detail::scale_for(
        limits, rcubic::detail::Peaks<double>{
                    rcubic::max_rate(u).value, rcubic::max_acceleration(u).value,
                    rcubic::max_speed(u).value, rcubic::max_linear_acceleration(u).value});
    CHECK(std::abs(attained - 1) <= 1e-9);
    CHECK(dist(u.evaluate(u.times().front()).dp, V3{0.5, 0.5, 0} / kf) <= 1e-13);
    CHECK(dist(u.start_condition().position.v, V3{0.5, 0.5, 0} / kf) <= 1e-15);
  }
}

TEST_CASE("periodic pose splines close both parts and stay periodic under retiming",
          "[pose][periodic]") {
  auto k = random_pose_keys(5, 51);
  k.keys.back().R = k.keys.front().R;
  k.positions.back() = k.positions.front();
  const auto per = PoseEndCondition::periodic();
  const PoseSpline<double> s(k.keys, k.positions, per, per);
  const auto a = s.evaluate(s.times().front());
  const auto b = s.evaluate(s.times().back());
  CHECK(dist(a.dp, b.dp) <= 1e-12);
  CHECK(dist(a.ddp, b.ddp) <= 1e-12);
  const auto r =
      rcubic::retimed(s, rcubic::Limits{.max_speed = 1.0, .max_linear_acceleration = 0.5});
  CHECK(r.spline.start_condition().is_periodic());
  CHECK(rcubic::max_speed(r.spline).value <= 1.0 * (1 + 1e-9));
  CHECK(rcubic::max_linear_acceleration(r.spline).value <= 0.5 * (1 + 1e-9));
}

TEST_CASE("dJ_pos/dt_i is the jump of 2 p'.p''' - |p''|^2 and matches central differences",
          "[pose][gradient]") {
  auto k = random_pose_keys(5, 61);
  const std::vector<double> t = times_of(k.keys);
  std::vector<V3> loop = k.positions;
  loop.back() = loop.front();
  const V3 v0{1, -0.5, 0.2};
  struct Case {
    LinearEndCondition start, end;
    const std::vector<V3>* p;
  };
  for (const Case& c :
       {Case{LinearEndCondition::natural(), LinearEndCondition::natural(), &k.positions},
        Case{LinearEndCondition::clamped(v0), LinearEndCondition::clamped(-1.0 * v0), &k.positions},
        Case{LinearEndCondition::periodic(), LinearEndCondition::periodic(), &loop}}) {
    const EuclideanCubicSpline<double> s(t, *c.p, c.start, c.end);
    const std::vector<double> g = rcubic::position_energy_gradient(s);
    REQUIRE(g.size() == s.segments() - 1);
    CAPTURE(c.start.name());
    for (std::size_t i = 1; i < s.segments(); ++i) {
      // J is a rational function of t_i: central differences with step d have error O(d^2)
      const double d = 1e-5 * (t[i + 1] - t[i - 1]);
      auto J = [&](double ti) {
        std::vector<double> tt = t;
        tt[i] = ti;
        return EuclideanCubicSpline<double>(tt, *c.p, c.start, c.end).energy();
      };
      const double fd = (J(t[i] + d) - J(t[i] - d)) / (2 * d);
      CAPTURE(i, g[i - 1], fd);
      CHECK(std::abs(g[i - 1] - fd) <= 1e-7 * (std::abs(fd) + s.energy()));
    }
  }
  // The pose's J = J_att + J_pos / rho^2: the attitude's gradient plus the position's / rho^2,
  // against central differences of full pose solves.
  const PoseSpline<double> pose(
      k.keys, k.positions, PoseEndCondition::natural(), PoseEndCondition::natural(),
      rcubic::SplineOptions{.residual_tolerance = 1e-13, .max_iterations = 50});
  const double rho = 1.7;
  const std::vector<double> g = rcubic::energy_gradient(pose, rho);
  for (std::size_t i = 1; i < pose.segments(); i += 2) {
    const double d = 1e-4 * (t[i + 1] - t[i - 1]);
    auto J = [&](double ti) {
      std::vector<Keyframe> keys = k.keys;
      keys[i].t = ti;
      return PoseSpline<double>(
                 keys, k.positions, PoseEndCondition::natural(), PoseEndCondition::natural(),
                 rcubic::SplineOptions{.residual_tolerance = 1e-13, .max_iterations = 50})
          .energy(rho);
    };
    const double fd = (J(t[i] + d) - J(t[i] - d)) / (2 * d);
    CAPTURE(i, g[i - 1], fd);
    CHECK(std::abs(g[i - 1] - fd) <= 1e-6 * (std::abs(fd) + pose.energy(rho)));
  }
  CHECK_THROWS_AS(rcubic::energy_gradient(pose, -1.0), rcubic::invalid_argument);
}

TEST_CASE("sampling a pose spline at a rate reaches t_n", "[pose][sampling]") {
  const auto k = random_pose_keys(3, 71);
  const PoseSpline<double> s(k.keys, k.positions, PoseEndCondition::natural(),
                             PoseEndCondition::natural());
  const double rate = 7.3;
  const double t0 = s.times().front(), tn = s.times().back();
  const double periods = (tn - t0) * rate;
  REQUIRE(periods - std::floor(periods) > 1e-3);  // these keys' t_n is off the grid
  const auto t = rcubic::times_at_rate(s, rate);
  // The grid t_0 + k / rate below t_n, then t_n.
  REQUIRE(t.size() == static_cast<std::size_t>(std::floor(periods)) + 2);
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    CHECK(t[i] == t0 + static_cast<double>(i) / rate);
  CHECK(t.back() == tn);
  CHECK(t[t.size() - 2] < tn);
  const auto samples = rcubic::sample_at_rate(s, rate);
  REQUIRE(samples.size() == t.size());
  CHECK(samples.back().t == tn);
  CHECK(samples.back().p == s.evaluate(tn).p);
  CHECK(rcubic::frobenius_norm(samples.back().x.matrix() - s.keyframe(s.segments()).matrix()) <=
        1e-12);  // the final attitude
}

namespace {

/// Issue 20's 12-keyframe slew (tests/support/planning_keyframes.hpp) with a translation along
/// it: p(s) = (4 s, 1.5 sin(pi s), 2 s^2) at the same s = k / 11.
PoseKeys slew_with_translation() {
  PoseKeys k;
  k.keys = rcubic::test::slew_keys();
  for (std::size_t i = 0; i < k.keys.size(); ++i) {
    const double s = static_cast<double>(i) / static_cast<double>(k.keys.size() - 1);
    k.positions.push_back(V3{4 * s, 1.5 * std::sin(M_PI * s), 2 * s * s});
  }
  return k;
}

/// J = J_att + J_pos / rho^2 of the pose spline through `r`'s keyframes at times t, solved
/// cold (no warm start) with both parts' end conditions of `r`.
double pose_energy_at(const PoseSpline<double>& r, const std::vector<double>& t, double rho) {
  std::vector<Keyframe> keys;
  std::vector<V3> p;
  for (std::size_t i = 0; i < t.size(); ++i) {
    keys.push_back(Keyframe{t[i], r.keyframe(i)});
    p.push_back(r.keyframe_position(i));
  }
  return PoseSpline<double>(keys, p, r.start_condition(), r.end_condition(),
                            rcubic::SplineOptions{.residual_tolerance = 1e-12})
      .energy(rho);
}

/// Checks, independently of the optimiser, that `r`'s times are a local minimum of J over the
/// interior knot times: cold solves at t_i -+ a thousandth of the adjacent interval give a
/// higher J, and central differences of J at a ten-thousandth give a gradient below 1e-6 of
/// the scale max(max |H_att|, max |H_pos| / rho^2), H_att = 2 <V, V'' - V' x V> - |V'|^2 and
/// H_pos = 2 p'.p''' - |p''|^2 sampled at the segments' midpoints (constant on each; the
/// gradient before an optimisation is of this order, test_planning's check_local_minimum).
void check_pose_minimum(const rcubic::TimeOptimisation<PoseSpline<double>>& r, double rho) {
  const PoseSpline<double>& s = r.spline;
  std::vector<double> t(s.times().begin(), s.times().end());
  const double J = pose_energy_at(s, t, rho);
  CHECK(std::abs(J - r.energy_after) <= 1e-9 * J);
  double H = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const auto e = s.evaluate(0.5 * (t[k] + t[k + 1]));
    const double att =
        2 * rcubic::dot(e.V, e.ddV - rcubic::cross(e.dV, e.V)) - rcubic::dot(e.dV, e.dV);
    const double pos = 2 * rcubic::dot(e.dp, e.dddp) - rcubic::dot(e.ddp, e.ddp);
    H = std::max({H, std::abs(att), std::abs(pos) / (rho * rho)});
  }
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    for (const double sign : {-1.0, 1.0}) {
      std::vector<double> tt = t;
      tt[i] += sign * 1e-3 * (sign > 0 ? t[i + 1] - t[i] : t[i] - t[i - 1]);
      const double Jm = pose_energy_at(s, tt, rho);
      CAPTURE(i, sign, J, Jm);
      CHECK(Jm > J);
    }
    const double h = 1e-4 * std::min(t[i + 1] - t[i], t[i] - t[i - 1]);
    std::vector<double> tp = t, tm = t;
    tp[i] += h;
    tm[i] -= h;
    const double fd = (pose_energy_at(s, tp, rho) - pose_energy_at(s, tm, rho)) / (2 * h);
    CAPTURE(i, fd, H);
    CHECK(std::abs(fd) <= 1e-6 * H);
  }
}

double max_time_difference(std::span<const double> a, std::span<const double> b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("optimise_times of a pose spline reaches a minimum of J_att + J_pos / rho^2",
          "[pose][optimise]") {
  const auto slew = slew_with_translation();
  const auto walk = random_pose_keys(10, 81);
  const PoseEndCondition rest{EndCondition::clamped(V3{}), LinearEndCondition::clamped(V3{})};
  struct Case {
    const PoseKeys* k;
    PoseEndCondition start, end;
    double rho;
  };
  for (const Case& c : {Case{&slew, rest, rest, 1.0}, Case{&walk, PoseEndCondition::natural(),
                                                           PoseEndCondition::natural(), 2.0}}) {
    const PoseSpline<double> s(c.k->keys, c.k->positions, c.start, c.end);
    const auto r = rcubic::optimise_times(s, c.rho);
    CAPTURE(s.segments(), c.rho, s.attitude_energy(), s.position_energy(), r.energy_before,
            r.energy_after, r.relative_energy_gradient, r.iterations, r.solves);
    CHECK(r.converged);
    CHECK(r.relative_energy_gradient <= rcubic::TimeOptimisationOptions{}.gradient_tolerance);
    CHECK(r.relative_energy_gradient == rcubic::relative_energy_gradient(r.spline, c.rho));
    CHECK(r.energy_before == s.energy(c.rho));
    CHECK(r.energy_after == r.spline.energy(c.rho));
    CHECK(r.energy_after < r.energy_before);
    REQUIRE(r.gradient.size() == s.segments() - 1);
    CHECK(r.gradient == rcubic::energy_gradient(r.spline, c.rho));
    // t_0, t_n, the keyframes and both parts' end conditions kept
    CHECK(r.spline.times().front() == s.times().front());
    CHECK(r.spline.times().back() == s.times().back());
    for (std::size_t i = 0; i <= s.segments(); ++i) {
      CHECK(r.spline.keyframe(i).matrix() == s.keyframe(i).matrix());
      CHECK(r.spline.keyframe_position(i) == s.keyframe_position(i));
    }
    for (const auto& [a, b] : {std::pair{r.spline.start_condition(), c.start},
                               std::pair{r.spline.end_condition(), c.end}}) {
      CHECK(a.attitude.kind == b.attitude.kind);
      CHECK(a.attitude.V == b.attitude.V);
      CHECK(a.position.kind == b.position.kind);
      CHECK(a.position.v == b.position.v);
    }
    for (const double at : {s.times().front(), s.times().back()}) {
      const auto e = r.spline.evaluate(at);
      if (c.start.position.is_clamped()) {
        CHECK(rcubic::norm(e.V) <= 1e-10);
        CHECK(rcubic::norm(e.dp) <= 1e-12);
      } else {
        CHECK(rcubic::norm(e.dV) <= 1e-10);
        CHECK(rcubic::norm(e.ddp) <= 1e-12);
      }
    }
    check_pose_minimum(r, c.rho);
  }
}

TEST_CASE("rho weighs the parts: large rho gives the attitude's own optimal knot times",
          "[pose][optimise]") {
  const auto k = random_pose_keys(10, 81);
  const PoseSpline<double> s(k.keys, k.positions, PoseEndCondition::natural(),
                             PoseEndCondition::natural());
  const auto attitude = rcubic::optimise_times(s.attitude());
  REQUIRE(attitude.converged);
  const double T = s.times().back() - s.times().front();
  // rho matters here: at rho = 2 (J_pos / rho^2 comparable to J_att) the times move far from
  // the attitude's optimum.
  const auto mixed = rcubic::optimise_times(s, 2.0);
  REQUIRE(mixed.converged);
  CHECK(max_time_difference(mixed.spline.times(), attitude.spline.times()) > 1e-2 * T);
  // At rho = 1e5 the position's weight 1 / rho^2 = 1e-10 shifts the minimum by about
  // 1e-10 (J_pos / J_att) of an interval, far below the optimisers' own spread: both stop at a
  // relative gradient <= 1e-9, i.e. within about 1e-9 times the conditioning of the Hessian of
  // an interval of the minimum. 1e-6 T allows a conditioning up to 1e3 (measured: 9e-10, T = 14).
  const auto far = rcubic::optimise_times(s, 1e5);
  REQUIRE(far.converged);
  const double d = max_time_difference(far.spline.times(), attitude.spline.times());
  CAPTURE(d, T, s.attitude_energy(), s.position_energy());
  CHECK(d <= 1e-6 * T);
}

TEST_CASE("optimise_times of a pose spline rejects a bad length scale and bad options",
          "[pose][optimise][errors]") {
  const auto k = random_pose_keys(4, 91);
  const PoseSpline<double> s(k.keys, k.positions, PoseEndCondition::natural(),
                             PoseEndCondition::natural());
  for (const double rho : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    CAPTURE(rho);
    CHECK_THROWS_AS(rcubic::optimise_times(s, rho), rcubic::invalid_argument);
    CHECK_THROWS_AS(rcubic::relative_energy_gradient(s, rho), rcubic::invalid_argument);
  }
  CHECK_THROWS_AS(rcubic::optimise_times(s, 1.0, {.gradient_tolerance = 0}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::optimise_times(s, 1.0, {.max_iterations = 0}), rcubic::invalid_argument);
  // one segment: nothing to move, and the result says it is at its minimum
  const std::vector<Keyframe> two(k.keys.begin(), k.keys.begin() + 2);
  const std::vector<V3> p(k.positions.begin(), k.positions.begin() + 2);
  const auto one = rcubic::optimise_times(
      PoseSpline<double>(two, p, PoseEndCondition::natural(), PoseEndCondition::natural()), 1.0);
  CHECK(one.converged);
  CHECK(one.iterations == 0);
  CHECK(one.gradient.empty());
}

namespace {

/// The moments M_0..M_n of a Euclidean spline.
std::vector<V3> moments_of(const EuclideanCubicSpline<double>& p) {
  std::vector<V3> m;
  for (std::size_t i = 0; i <= p.segments(); ++i)
    m.push_back(p.moment(i));
  return m;
}

/// The pose spline rebuilt from its parts' data without a solve.
PoseSpline<double> rebuilt_from_parts(const PoseSpline<double>& s) {
  const auto& p = s.position();
  std::vector<V3> points;
  for (std::size_t i = 0; i <= p.segments(); ++i)
    points.push_back(p.point(i));
  return PoseSpline<double>(rcubic::CubicSpline<double>(s.attitude().knot_data()),
                            EuclideanCubicSpline<double>(p.times(), points, moments_of(p),
                                                         p.start_condition(), p.end_condition()));
}

}  // namespace

TEST_CASE("a pose spline rebuilt from its parts' knot data and moments is the fitted one, bitwise",
          "[pose][knot_data]") {
  const V3 w0{0.2, -0.1, 0.3}, v1{1, 0, -1};
  auto loop = random_pose_keys(5, 51);
  loop.keys.back().R = loop.keys.front().R;
  loop.positions.back() = loop.positions.front();
  struct Case {
    PoseKeys k;
    PoseEndCondition start, end;
  };
  const std::vector<Case> cases{
      {random_pose_keys(6, 21), PoseEndCondition::natural(), PoseEndCondition::natural()},
      {random_pose_keys(6, 22),
       PoseEndCondition{EndCondition::clamped_world(w0), LinearEndCondition::clamped(v1)},
       PoseEndCondition{EndCondition::natural(), LinearEndCondition::clamped(-v1)}},
      {loop, PoseEndCondition::periodic(), PoseEndCondition::periodic()}};
  for (const auto& c : cases) {
    const PoseSpline<double> s(c.k.keys, c.k.positions, c.start, c.end);
    const PoseSpline<double> r = rebuilt_from_parts(s);
    CHECK(r.start_condition().position.kind == c.start.position.kind);
    CHECK(r.end_condition().attitude.kind == c.end.attitude.kind);
    CHECK(r.energy(0.7) == s.energy(0.7));
    const std::span<const double> t = s.times();
    for (int j = 0; j <= 200; ++j) {
      const double tj = j == 200 ? t.back() : t.front() + (t.back() - t.front()) * j / 200;
      const auto a = s.evaluate(tj), b = r.evaluate(tj);
      CHECK(a.x.matrix() == b.x.matrix());
      CHECK((a.V == b.V && a.dV == b.dV && a.ddV == b.ddV));
      CHECK((a.p == b.p && a.dp == b.dp && a.ddp == b.ddp && a.dddp == b.dddp));
    }
  }
  // Moments from the solve meet the residual bound on many random sets (uneven intervals,
  // every kind of end), so the check refuses no genuine spline.
  for (std::uint32_t seed = 100; seed < 160; ++seed) {
    const auto k = random_pose_keys(3 + static_cast<int>(seed % 40), seed);
    const std::vector<double> t = times_of(k.keys);
    const auto v = LinearEndCondition::clamped(V3{0.5, -2, 1});
    const EuclideanCubicSpline<double> p(t, k.positions,
                                         seed % 2 ? v : LinearEndCondition::natural(),
                                         seed % 3 ? v : LinearEndCondition::natural());
    CHECK_NOTHROW(EuclideanCubicSpline<double>(t, k.positions, moments_of(p), p.start_condition(),
                                               p.end_condition()));
    auto closed = k.positions;
    closed.back() = closed.front();
    const auto per = LinearEndCondition::periodic();
    const EuclideanCubicSpline<double> q(t, closed, per, per);
    CHECK_NOTHROW(EuclideanCubicSpline<double>(t, closed, moments_of(q), per, per));
  }
}

TEST_CASE("rebuilding a pose spline from parts or moments that are not a spline throws",
          "[pose][knot_data][errors]") {
  using Catch::Matchers::Contains;
  const auto k = random_pose_keys(5, 31);
  const std::vector<double> t = times_of(k.keys);
  const auto nat = LinearEndCondition::natural();
  const auto clamp = LinearEndCondition::clamped(V3{1, 2, 3});
  const EuclideanCubicSpline<double> p(t, k.positions, clamp, nat);
  const std::vector<V3> m = moments_of(p);
  using E = EuclideanCubicSpline<double>;
  // One moment changed by 1e-12 relative (far above the 64 eps bound) is not the spline's.
  for (std::size_t i : {std::size_t{0}, std::size_t{3}}) {
    auto nudged = m;
    nudged[i][1] *= 1 + 1e-12;
    CHECK_THROWS_WITH(E(t, k.positions, nudged, clamp, nat), Contains("not the spline's"));
  }
  auto nudged_v = clamp;
  nudged_v.v[0] += 1e-9;
  CHECK_THROWS_WITH(E(t, k.positions, m, nudged_v, nat), Contains("clamped start row"));
  CHECK_THROWS_WITH(E(t, k.positions, m, nat, nat), Contains("a natural start needs M = 0"));
  CHECK_THROWS_WITH(E(t, k.positions, std::span(m).first(5), clamp, nat),
                    Contains("5 moments for 6 points"));
  auto nan = m;
  nan[2][0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(E(t, k.positions, nan, clamp, nat), Contains("moment 2"));
  auto closed = k.positions;
  closed.back() = closed.front();
  const auto per = LinearEndCondition::periodic();
  auto open_m = moments_of(E(t, closed, per, per));
  open_m.back()[2] += 1e-3;
  CHECK_THROWS_WITH(E(t, closed, open_m, per, per), Contains("M_n = M_0"));

  // The parts must share their knot times and their periodicity.
  const rcubic::CubicSpline<double> a(k.keys, EndCondition::natural(), EndCondition::natural());
  std::vector<double> shifted = t;
  shifted[2] = std::nextafter(shifted[2], 100.0);
  CHECK_THROWS_WITH(PoseSpline<double>(a, E(shifted, k.positions, clamp, nat)),
                    Contains("knot times differ"));
  CHECK_THROWS_WITH(
      PoseSpline<double>(a, E(std::span(t).first(5), std::span(k.positions).first(5), nat, nat)),
      Contains("the attitude has 6 knots and the position 5"));
  auto loop = k.keys;
  loop.back().R = loop.front().R;
  const rcubic::CubicSpline<double> ap(loop, EndCondition::periodic(), EndCondition::periodic());
  CHECK_THROWS_WITH(PoseSpline<double>(ap, p), Contains("periodic ends close both parts"));
  CHECK_NOTHROW(PoseSpline<double>(a, p));
}
