// Periodic and world-frame clamped end conditions of CubicSpline (spline/options.hpp) against
// independent values: CVODE integrations of the returned knot data across the wrap, the
// constant-rate rotation as the exact periodic spline of keyframes on a circle, the body-frame
// clamp with V = R^T omega, clamps given as Eigen vectors, and the errors.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/spline.hpp>
#include <string>
#include <vector>

#include "support/cvode_reference.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/random.hpp"
#include "support/random_keyframes.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::LieQuadratic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

using rcubic::test::cvode_segment;

const rcubic::SplineOptions kTight{.residual_tolerance = 1e-12, .max_iterations = 50};

double dist(const SO3<double>& a, const SO3<double>& b) {
  return rcubic::frobenius_norm(a.matrix() - b.matrix());
}

/// A closed loop: the rotation vector r(phi) = (0.8 cos phi, 0.8 sin phi, 0.3 sin 2 phi) at
/// n irregular angles phi_k (phi_0 = 0, phi_n = 2 pi), perturbed at the interior keyframes,
/// at irregular times; keyframe n is keyframe 0.
std::vector<Keyframe> closed_loop(int n, std::uint32_t seed) {
  rcubic::test::Random rng(seed);
  const SO3<double> base = SO3<double>::exp(rng.vec(2.0));
  std::vector<Keyframe> keys;
  double t = rng.uniform(-1, 1);
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * (k + (k % n == 0 ? 0.0 : rng.uniform(-0.2, 0.2))) / n;
    V3 r{0.8 * std::cos(phi), 0.8 * std::sin(phi), 0.3 * std::sin(2 * phi)};
    if (k % n != 0) r = r + rng.vec(0.1);
    keys.push_back(Keyframe{t, k == n ? keys.front().R : base * SO3<double>::exp(r)});
    t += rng.uniform(0.5, 1.5);
  }
  return keys;
}

/// A nutating coning loop that winds once: R(phi) = Rz(phi) Rx(0.6 + 0.25 sin 2 phi) at n
/// irregular phi in [0, 2 pi]. (Without the nutation the flat start is already the spline.)
std::vector<Keyframe> coning_loop(int n, std::uint32_t seed) {
  rcubic::test::Random rng(seed);
  std::vector<Keyframe> keys;
  double t = 0;
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * (k + (k % n == 0 ? 0.0 : rng.uniform(-0.25, 0.25))) / n;
    keys.push_back(Keyframe{t, SO3<double>::exp(V3{0, 0, phi}) *
                                   SO3<double>::exp(V3{0.6 + 0.25 * std::sin(2 * phi), 0, 0})});
    t += rng.uniform(0.6, 1.4);
  }
  return keys;
}

/// The periodic spline `s` through `keys` against CVODE from each segment's knot data: the
/// keyframes, V and V' continuous at every knot and across the wrap, the evaluation, and the
/// wrap through the public evaluation.
void check_periodic_spline(const char* name, const std::vector<Keyframe>& keys,
                           const CubicSpline<>& s) {
  const std::size_t n = s.segments();
  double interp = 0, jump = 0, eval = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto sol = cvode_segment(s, i, 5);
    const auto& e = sol.samples.back();
    interp = std::max(interp, dist(e.x, keys[i + 1].R));
    // V, V' at t_{i+1}^- (CVODE) against the next segment's data; across the wrap, segment 0's.
    const auto next = s.segment_data((i + 1) % n);
    jump = std::max({jump, rcubic::norm(e.V - next.V0()), rcubic::norm(e.dV - next.dV0())});
    for (std::size_t j = 0; j + 1 < sol.samples.size(); ++j) {
      const auto& r = sol.samples[j];
      const auto p = s.evaluate(r.t);
      eval = std::max({eval, dist(p.x, r.x), rcubic::norm(p.V - r.V), rcubic::norm(p.dV - r.dV)});
    }
  }
  // The wrap through the public evaluation: the two ends are the same state up to V''.
  const auto a = s.evaluate(s.times().front()), b = s.evaluate(s.times().back());
  const double wrap =
      std::max({dist(a.x, b.x), rcubic::norm(a.V - b.V), rcubic::norm(a.dV - b.dV)});
  INFO(name << ": " << s.iterations() << " iterations, residual " << s.residual()
            << "; keyframe error " << interp << ", V/V' jump " << jump << ", evaluate vs CVODE "
            << eval << ", wrap " << wrap << ", |V'(t_0)| " << rcubic::norm(a.dV));
  CHECK(s.residual() <= 1e-12);
  CHECK(interp <= 1e-10);
  CHECK(jump <= 1e-9);
  CHECK(eval <= 1e-9);
  CHECK(wrap <= 1e-10);
  CHECK(rcubic::norm(a.dV) > 1e-3);  // not a natural end in disguise
  CHECK(s.start_condition().kind == EndCondition::Kind::periodic);
  CHECK(s.end_condition().kind == EndCondition::Kind::periodic);
}

/// A wide loop: rotation vectors 2.6 (cos phi, sin phi) + 1.5 sin 3 phi e_3, perturbed, at
/// intervals in [0.3, 3]: Newton from the flat start stalls on some, the continuation solves
/// them.
std::vector<Keyframe> wide_loop(int n, std::uint32_t seed) {
  rcubic::test::Random rng(seed);
  const SO3<double> base = SO3<double>::exp(rng.vec(1.0));
  std::vector<Keyframe> keys;
  double t = 0;
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * k / n;
    V3 r{2.6 * std::cos(phi), 2.6 * std::sin(phi), 1.5 * std::sin(3 * phi)};
    if (k % n != 0) r = r + rng.vec(0.4);
    keys.push_back(Keyframe{t, k == n ? keys.front().R : base * SO3<double>::exp(r)});
    t += rng.uniform(0.3, 3.0);
  }
  return keys;
}

}  // namespace

TEST_CASE("periodic splines are C^2 across the wrap (CVODE on the knot data)", "[spline][ends]") {
  const auto periodic = EndCondition::periodic();
  struct Case {
    const char* name;
    std::vector<Keyframe> keys;
  };
  const std::vector<Case> cases{{"loop of 9", closed_loop(9, 11)},
                                {"loop of 4", closed_loop(4, 12)},
                                {"coning loop of 7", coning_loop(7, 13)},
                                {"coning loop of 3", coning_loop(3, 14)}};
  for (const Case& c : cases)
    check_periodic_spline(c.name, c.keys, CubicSpline(c.keys, periodic, periodic, kTight));
}

TEST_CASE("periodic loops on which Newton stalls are solved by the continuation",
          "[spline][ends][continuation]") {
  const auto periodic = EndCondition::periodic();
  for (const std::uint32_t seed : {9u, 10u}) {
    const auto keys = wide_loop(12, seed);
    // Newton from the flat start alone stops far from the solution on these (what sends
    // solve_spline to the continuation).
    std::vector<double> t;
    std::vector<SO3<double>> R;
    for (const Keyframe& k : keys) {
      t.push_back(k.t);
      R.push_back(k.R);
    }
    const rcubic::detail::ShootingProblem<double> pb(t, R, periodic, periodic);
    auto z = rcubic::detail::flat_initial_guess(pb);
    rcubic::detail::StepStore<double> dense;
    rcubic::detail::NewtonSystem<double> system;
    double residual = 0;
    double direct_residual = 0;
    try {
      rcubic::detail::damped_newton("direct", pb, z, rcubic::SplineOptions{}, dense, system,
                                    residual);
    } catch (const rcubic::convergence_error& e) {
      direct_residual = e.residual();
    }
    CAPTURE(seed, direct_residual);
    CHECK(direct_residual > 1e-6);
    check_periodic_spline(seed == 9 ? "wide loop 9" : "wide loop 10", keys,
                          CubicSpline(keys, periodic, periodic, kTight));
  }
}

TEST_CASE("the periodic spline of keyframes on a circle is the constant-rate rotation",
          "[spline][ends]") {
  // R_k = B exp(2 pi k / n a) at t_k = t0 + k h: x(t) = B exp(w (t - t0) a) with w = 2 pi / (n h)
  // interpolates, is periodic, and has V = w a constant, so J = 0: the minimum.
  rcubic::test::Random rng(5);
  for (int n : {3, 5, 12}) {
    const SO3<double> B = SO3<double>::exp(rng.vec(2.0));
    const V3 axis = rng.vec_with_norm(1.0, 1.0);
    const double h = 0.7, t0 = 1.5, w = 2 * M_PI / (n * h);
    std::vector<Keyframe> keys;
    for (int k = 0; k <= n; ++k)
      keys.push_back(Keyframe{t0 + k * h, B * SO3<double>::exp((2 * M_PI * k / n) * axis)});
    const CubicSpline s(keys, EndCondition::periodic(), EndCondition::periodic());
    double err_x = 0, err_V = 0, err_dV = 0;
    for (int j = 0; j <= 200; ++j) {
      const double t = t0 + n * h * j / 200.0;
      const auto p = s.evaluate(t);
      err_x = std::max(err_x, dist(p.x, B * SO3<double>::exp((w * (t - t0)) * axis)));
      err_V = std::max(err_V, rcubic::norm(p.V - w * axis));
      err_dV = std::max(err_dV, rcubic::norm(p.dV));
    }
    INFO("n = " << n << ": x " << err_x << ", V " << err_V << ", V' " << err_dV << ", J "
                << s.energy() << ", " << s.iterations() << " iterations");
    CHECK(err_x <= 1e-13);
    CHECK(err_V <= 1e-13);
    CHECK(err_dV <= 1e-13);
    CHECK(s.energy() <= 1e-26);
  }
}

TEST_CASE("periodic ends accept q and -q and a last keyframe within 1e-6 rad", "[spline][ends]") {
  const auto loop = closed_loop(6, 21);
  std::vector<double> t;
  std::vector<std::array<double, 4>> q;
  for (const Keyframe& k : loop) {
    t.push_back(k.t);
    q.push_back(k.R.quaternion());
  }
  q.back() = {-q.front()[0], -q.front()[1], -q.front()[2], -q.front()[3]};
  const auto periodic = EndCondition::periodic();
  const CubicSpline a(rcubic::keyframes_from_quaternions(t, q), periodic, periodic);
  auto nearly = loop;
  nearly.back().R = loop.front().R * SO3<double>::exp(V3{5e-7, 0, 0});
  const CubicSpline b(nearly, periodic, periodic);
  // The last keyframe is taken to be exactly the first: both splines solve the same problem.
  CHECK(dist(b.keyframe(b.segments()), b.keyframe(0)) == 0.0);
  double diff = 0;
  for (int j = 0; j <= 100; ++j) {
    const double tt = t.front() + (t.back() - t.front()) * j / 100.0;
    diff = std::max(diff, dist(a.evaluate(tt).x, b.evaluate(tt).x));
  }
  CHECK(diff <= 1e-12);
}

TEST_CASE("a world-frame clamp is the body clamp with V = R^T omega", "[spline][ends]") {
  rcubic::test::Random rng(31);
  std::vector<Keyframe> keys;
  SO3<double> R = SO3<double>::exp(rng.vec(2.0));
  for (int i = 0; i <= 6; ++i) {
    keys.push_back(Keyframe{0.8 * i + rng.uniform(0, 0.3), R});
    R = R * SO3<double>::exp(rng.vec_with_norm(0.6, 0.6));
  }
  const V3 w0{0.4, -0.3, 0.2}, w1{-0.1, 0.5, 0.3};
  const CubicSpline world(keys, EndCondition::clamped_world(w0), EndCondition::clamped_world(w1),
                          kTight);
  const CubicSpline body(keys, EndCondition::clamped(keys.front().R.inverse() * w0),
                         EndCondition::clamped(keys.back().R.inverse() * w1), kTight);
  const CubicSpline mixed(keys, EndCondition::natural(), EndCondition::clamped_world(w1), kTight);
  double diff = 0;
  for (int j = 0; j <= 100; ++j) {
    const double t = keys.front().t + (keys.back().t - keys.front().t) * j / 100.0;
    const auto a = world.evaluate(t), b = body.evaluate(t);
    diff = std::max({diff, dist(a.x, b.x), rcubic::norm(a.V - b.V), rcubic::norm(a.dV - b.dV)});
  }
  // omega = x V at both ends: the spline's own samples, and CVODE from the last knot's data.
  const auto first = world.evaluate(keys.front().t);
  const auto last = cvode_segment(world, world.segments() - 1, 0).samples.back();
  const auto last_mixed = cvode_segment(mixed, mixed.segments() - 1, 0).samples.back();
  const double start_err = rcubic::norm(first.x * first.V - w0);
  const double end_err = rcubic::norm(last.x * last.V - w1);
  const double mixed_err = rcubic::norm(last_mixed.x * last_mixed.V - w1);
  INFO("world vs body " << diff << ", omega errors " << start_err << ", " << end_err << ", "
                        << mixed_err);
  CHECK(diff <= 1e-12);
  CHECK(start_err <= 1e-12);
  CHECK(end_err <= 1e-9);
  CHECK(mixed_err <= 1e-9);
  CHECK(rcubic::norm(mixed.evaluate(keys.front().t).dV) <= 1e-9);
  CHECK(world.start_condition().kind == EndCondition::Kind::clamped_world);
  CHECK(world.start_condition().V == w0);
  CHECK(mixed.start_condition().kind == EndCondition::Kind::natural);
}

TEST_CASE("bad periodic and world-frame ends are invalid_argument", "[spline][ends]") {
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const rcubic::invalid_argument& e) {
      return e.what();
    }
    return "no invalid_argument";
  };
  using Catch::Matchers::Contains;
  const auto loop = closed_loop(5, 41);
  const auto periodic = EndCondition::periodic(), natural = EndCondition::natural();
  CHECK_THAT(message([&] { CubicSpline(loop, periodic, natural); }),
             Contains("periodic at both ends") && Contains("natural at the end"));
  CHECK_THAT(message([&] { CubicSpline(loop, EndCondition::clamped(V3{}), periodic); }),
             Contains("periodic at both ends") && Contains("clamped at the start"));
  auto open = loop;
  open.back().R = loop.front().R * SO3<double>::exp(V3{0, 2e-6, 0});
  CHECK_THAT(message([&] { CubicSpline(open, periodic, periodic); }),
             Contains("same rotation") && Contains("differ by 1.99999"));
  const V3 bad{0, std::nan(""), 0};
  CHECK_THAT(message([&] { CubicSpline(loop, EndCondition::clamped_world(bad), natural); }),
             Contains("clamped start velocity"));
  CHECK_THAT(message([&] { CubicSpline(loop, natural, EndCondition::clamped_world(bad)); }),
             Contains("clamped end velocity"));
}

TEST_CASE("a periodic spline through two equal keyframes stays at rest", "[spline][ends]") {
  const SO3<double> R = SO3<double>::exp(V3{0.3, -1.0, 0.4});
  const std::vector<Keyframe> keys{{0.0, R}, {2.0, R}};
  const CubicSpline s(keys, EndCondition::periodic(), EndCondition::periodic());
  const auto p = s.evaluate(0.7);
  CHECK(dist(p.x, R) <= 1e-15);
  CHECK(rcubic::norm(p.V) <= 1e-15);
  CHECK(s.energy() <= 1e-30);
}

TEST_CASE("a long double periodic spline reproduces the double one", "[spline][ends]") {
  using L = long double;
  const auto keys = closed_loop(6, 51);
  std::vector<rcubic::BasicKeyframe<L>> keys_l;
  for (const Keyframe& k : keys)
    keys_l.push_back({static_cast<L>(k.t), SO3<L>::cast(k.R)});
  const auto periodic_l = rcubic::BasicEndCondition<L>::periodic();
  rcubic::SplineOptions double_options, long_options;
  // the double spline is accurate to about its tolerance
  double_options.residual_tolerance = 1e-13;
  long_options.residual_tolerance = 1e-15;
  const CubicSpline s(keys, EndCondition::periodic(), EndCondition::periodic(), double_options);
  const CubicSpline sl(keys_l, periodic_l, periodic_l, long_options);
  double diff = 0;
  const double t0 = keys.front().t, t1 = keys.back().t;
  for (int j = 0; j <= 120; ++j) {
    const double t = t0 + (t1 - t0) * j / 120;
    const auto p = s.evaluate(t);
    const auto q = sl.evaluate(static_cast<L>(t));
    diff = std::max(
        {diff, rcubic::frobenius_norm(p.x.matrix() - rcubic::Mat3<double>::cast(q.x.matrix())),
         rcubic::norm(p.V - V3::cast(q.V)), rcubic::norm(p.dV - V3::cast(q.dV))});
  }
  const auto a = sl.evaluate(sl.times().front()), b = sl.evaluate(sl.times().back());
  INFO("long double: " << sl.iterations() << " iterations, residual "
                       << static_cast<double>(sl.residual()) << ", difference from double "
                       << diff);
  CHECK(sl.residual() <= 1e-15L);
  CHECK(diff <= 1e-12);
  CHECK(static_cast<double>(rcubic::norm(a.dV - b.dV)) <= 1e-14);
}

TEST_CASE("Extrapolation::continue_cubic is the end cubic continued (CVODE from the end state)",
          "[spline][ends][extrapolation][cvode]") {
  // Past t_n: CVODE from the evaluated state at t_n (x, V, V', V'') must give what the
  // continued spline gives. Before t_0, where CVODE cannot run backward: CVODE from the
  // continued state at t_0 - d forward to t_0 must arrive at keyframe 0 and the knot data.
  // A large-angle walk, natural, clamped and a hard irregular set; one and two intervals out.
  constexpr auto cont = rcubic::Extrapolation::continue_cubic;
  const auto walk = rcubic::test::random_walk(6, 1.2, 41, 0.8, -1.0);
  const auto hard = rcubic::test::irregular_walk(2.5, 3, 3, 10);
  const CubicSpline natural(walk, EndCondition::natural(), EndCondition::natural());
  const CubicSpline clamped(walk, EndCondition::clamped(V3{0.3, -0.6, 0.2}),
                            EndCondition::clamped(V3{-0.2, 0.5, 0.4}));
  const CubicSpline irregular(hard, EndCondition::natural(), EndCondition::natural());
  for (const auto* s : {&natural, &clamped, &irregular}) {
    const auto t = s->times();
    const double a = t.front(), b = t.back();
    const double h0 = t[1] - a, hn = b - t[t.size() - 2];
    const rcubic::SplineSample e = s->evaluate(b);
    const std::vector<double> after{b + 0.5 * hn, b + hn, b + 2 * hn};
    const auto ref = rcubic::solve_cvode(LieQuadratic<double>(b, e.V, e.dV, e.ddV), e.x, after,
                                         rcubic::test::reference_cvode_options());
    double forward = 0;
    for (std::size_t k = 0; k < after.size(); ++k) {
      const auto c = s->evaluate(after[k], cont);
      const auto& r = ref.samples[k];
      forward = std::max({forward, dist(c.x, r.x), rcubic::norm(c.V - r.V) * hn,
                          rcubic::norm(c.dV - r.dV) * hn * hn,
                          rcubic::norm(c.ddV - r.ddV) * hn * hn * hn});
    }
    double backward = 0;
    for (const double d : {0.5 * h0, h0, 2 * h0}) {
      const auto c = s->evaluate(a - d, cont);
      const auto back =
          rcubic::solve_cvode(LieQuadratic<double>(a - d, c.V, c.dV, c.ddV), c.x,
                              std::vector<double>{a}, rcubic::test::reference_cvode_options())
              .samples.back();
      const LieQuadratic<double> z = s->segment_data(0);
      backward =
          std::max({backward, dist(back.x, s->keyframe(0)), rcubic::norm(back.V - z.V0()) * h0,
                    rcubic::norm(back.dV - z.dV0()) * h0 * h0,
                    rcubic::norm(back.ddV - z.ddV0()) * h0 * h0 * h0});
    }
    INFO("largest scaled difference from CVODE: forward " << forward << ", backward " << backward);
    CHECK(forward <= 1e-10);
    CHECK(backward <= 1e-10);
    // x, V, V' and V'' continue smoothly through t_n: one ulp on, the continued state is the
    // end's up to rounding and the curve's own change over that ulp dt.
    const double ulp = std::nextafter(b, 2 * std::abs(b) + 1), dt = ulp - b;
    const auto just = s->evaluate(ulp, cont);
    const double eps = std::numeric_limits<double>::epsilon();
    CHECK(dist(just.x, e.x) <= 8 * eps + 2 * rcubic::norm(e.V) * dt);  // Frobenius
    INFO("V'' step " << rcubic::norm(just.ddV - e.ddV) << " of " << rcubic::norm(e.ddV));
    CHECK(rcubic::norm(just.ddV - e.ddV) <=
          8 * eps * rcubic::norm(e.ddV) + 2 * rcubic::norm(e.dddV) * dt);
  }
}

TEST_CASE("clamped ends take an Eigen 3-vector or a std::array of 3 as they take a Vec3",
          "[spline][ends]") {
  static_assert(rcubic::Vec3Like<Eigen::Vector3d, double>);
  static_assert(rcubic::Vec3Like<Eigen::RowVector3d, double>);
  static_assert(rcubic::Vec3Like<std::array<double, 3>, double>);
  static_assert(!rcubic::Vec3Like<Eigen::VectorXd, double>);  // no size known at compile time
  static_assert(!rcubic::Vec3Like<Eigen::Vector4d, double>);
  static_assert(!rcubic::Vec3Like<std::vector<double>, double>);
  static_assert(!rcubic::Vec3Like<V3, double>);  // Vec3 takes the plain overload

  const V3 w0{0.3, -0.2, 0.5}, w1{-0.1, 0.4, 0.2};
  const EndCondition e = EndCondition::clamped(Eigen::Vector3d(w0[0], w0[1], w0[2]));
  CHECK(e.kind == EndCondition::Kind::clamped);
  CHECK(e.V == w0);
  const EndCondition w = EndCondition::clamped_world(std::array<double, 3>{w1[0], w1[1], w1[2]});
  CHECK(w.kind == EndCondition::Kind::clamped_world);
  CHECK(w.V == w1);
  const Eigen::RowVector3d row(w1[0], w1[1], w1[2]);
  CHECK(EndCondition::clamped(row).V == w1);

  // The spline of the Eigen-given ends is the one of the Vec3 ones, bit for bit.
  const std::vector<Keyframe> keys{{0.0, SO3<double>()},
                                   {0.7, SO3<double>::exp(V3{0.4, 0.1, -0.2})},
                                   {1.5, SO3<double>::exp(V3{0.9, -0.3, 0.1})}};
  const CubicSpline<> a(keys, e, w);
  const CubicSpline<> b(keys, EndCondition::clamped(w0), EndCondition::clamped_world(w1));
  for (const double t : {0.0, 0.35, 1.1, 1.5}) {
    CHECK(a.evaluate(t).x.matrix() == b.evaluate(t).x.matrix());
    CHECK(a.evaluate(t).V == b.evaluate(t).V);
  }
}
