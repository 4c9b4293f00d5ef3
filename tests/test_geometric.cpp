// The geometric integrator (RKMK4) against exact solutions, CVODE, the independent scipy
// reference data, and its own error contract.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/integrators/geometric.hpp>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "support/reference_data.hpp"

#if defined(RCUBIC_WITH_CVODE)
#include <rcubic/integrators/cvode.hpp>
#endif

using rcubic::GeometricAdaptiveOptions;
using rcubic::GeometricFixedOptions;
using rcubic::GeometricSolution;
using rcubic::LieQuadratic;
using rcubic::Mat3;
using rcubic::SO3;
using rcubic::Vec3;
using V3 = Vec3<double>;
using LD = long double;

namespace {

const LieQuadratic<double> kExample9(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0.0},
                                     V3{0.001, -0.005, 0.005});
const LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                      V3{0.0125, 0.0125, 0.0125});

template <class S>
S eps() {
  return std::numeric_limits<S>::epsilon();
}

template <class S>
std::vector<S> grid(S a, S b, int n) {
  std::vector<S> t(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i)
    t[static_cast<std::size_t>(i)] = a + (b - a) * static_cast<S>(i) / static_cast<S>(n);
  return t;
}

template <class S, class T>
LD max_abs_diff(const Mat3<S>& a, const Mat3<T>& b) {
  LD m = 0;
  for (std::size_t i = 0; i < 9; ++i)
    m = std::max(m, std::abs(static_cast<LD>(a.m[i]) - static_cast<LD>(b.m[i])));
  return m;
}

template <class S, class T>
LD max_abs_diff(const Vec3<S>& a, const Vec3<T>& b) {
  return rcubic::max_abs(Vec3<LD>::cast(a) - Vec3<LD>::cast(b));
}

/// Least-squares slope of log(err) against log(h).
double observed_order(const std::vector<double>& h, const std::vector<double>& err) {
  double mx = 0, my = 0;
  const auto n = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    mx += std::log(h[i]) / n;
    my += std::log(err[i]) / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    sxy += (std::log(h[i]) - mx) * (std::log(err[i]) - my);
    sxx += (std::log(h[i]) - mx) * (std::log(h[i]) - mx);
  }
  return sxy / sxx;
}

/// Corollary 1 / Example 5: x(t) = x0 exp(tA) exp(tB) is a Riemannian cubic iff <A, B> = 0. Its
/// Lie reduction is V(t) = exp(-t hat(B)) A + B, so V(0) = A + B, V'(0) = A x B,
/// V''(0) = B x (B x A). Binary fractions make <A, B> = 0 exact in every precision. V' x V is
/// not zero here, so the dexp^{-1} bracket terms matter (unlike for a geodesic).
template <class S>
struct Corollary1 {
  Vec3<S> A{S(0.5), S(0.25), S(0)};
  Vec3<S> B{S(0.375), S(-0.75), S(0.625)};
  Vec3<S> w0{S(-0.5), S(1.0), S(0.25)};  // x0 = exp(w0)
  LieQuadratic<S> lq{S(0), A + B, rcubic::cross(A, B), rcubic::cross(B, rcubic::cross(B, A))};
  SO3<S> x0 = SO3<S>::exp(w0);

  /// The exact x(t) and V(t), evaluated in long double.
  [[nodiscard]] SO3<LD> x(S t) const {
    const LD tl = t;
    return SO3<LD>::exp(Vec3<LD>::cast(w0)) * SO3<LD>::exp(tl * Vec3<LD>::cast(A)) *
           SO3<LD>::exp(tl * Vec3<LD>::cast(B));
  }
  [[nodiscard]] Vec3<LD> V(S t) const {
    const LD tl = t;
    return SO3<LD>::exp(-tl * Vec3<LD>::cast(B)) * Vec3<LD>::cast(A) + Vec3<LD>::cast(B);
  }

  /// Max over the samples of the error in x and in V.
  [[nodiscard]] std::pair<LD, LD> errors(const GeometricSolution<S>& sol) const {
    LD ex = 0, ev = 0;
    for (const auto& s : sol.samples) {
      ex = std::max(ex, max_abs_diff(s.x.matrix(), x(s.t).matrix()));
      ev = std::max(ev, max_abs_diff(s.V, V(s.t)));
    }
    return {ex, ev};
  }
};

/// V(t) = q(t) a with q quadratic: x(t) = x(t0) exp((Q(t) - Q(t0)) hat(a)), Q' = q
/// (docs/conventions.md, "Exact special cases").
template <class S>
struct Geodesic {
  S t0 = S(1.5);
  Vec3<S> a{S(0.48), S(-0.6), S(0.64)};      // unit
  S q0 = S(0.8), q1 = S(-0.3), q2 = S(0.1);  // q(t) = q0 + q1 (t - t0) + q2 (t - t0)^2
  Vec3<S> w0{S(0.3), S(0.2), S(-1.0)};
  LieQuadratic<S> lq{t0, q0* a, q1* a, (S(2) * q2) * a};
  SO3<S> x0 = SO3<S>::exp(w0);

  /// Max over the samples of the errors in x, V and V' (exact values in long double).
  [[nodiscard]] LD error(const GeometricSolution<S>& sol) const {
    const Vec3<LD> al = Vec3<LD>::cast(a);
    LD worst = 0;
    for (const auto& s : sol.samples) {
      const LD tau = static_cast<LD>(s.t) - static_cast<LD>(t0);
      const LD Q = q0 * tau + q1 * tau * tau / 2 + q2 * tau * tau * tau / 3;
      const SO3<LD> exact = SO3<LD>::exp(Vec3<LD>::cast(w0)) * SO3<LD>::exp(Q * al);
      worst = std::max(worst, max_abs_diff(s.x.matrix(), exact.matrix()));
      worst = std::max(worst, max_abs_diff(s.V, (q0 + q1 * tau + q2 * tau * tau) * al));
      worst = std::max(worst, max_abs_diff(s.dV, (q1 + 2 * q2 * tau) * al));
    }
    return worst;
  }
};

template <class S>
GeometricFixedOptions<S> per_unit(S n) {
  GeometricFixedOptions<S> o;
  o.steps_per_unit = n;
  return o;
}

GeometricAdaptiveOptions<double> tolerance(double rtol, double atol) {
  GeometricAdaptiveOptions<double> o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

}  // namespace

TEMPLATE_TEST_CASE("observed order 4 in x and in V on Corollary 1 (halving h)",
                   "[geometric][order]", float, double, long double) {
  using S = TestType;
  const Corollary1<S> c;
  // Step ladders whose finest error is still >= 100 eps, so that rounding does not bend the
  // slope: h = 1/4 .. 1/64 (double, long double), 1/1 .. 1/8 (float), over [0, 4].
  const std::vector<S> ladder = std::numeric_limits<S>::digits < 53
                                    ? std::vector<S>{1, 2, 4, 8}
                                    : std::vector<S>{4, 8, 16, 32, 64};
  std::vector<double> h, ex, ev;
  for (S n : ladder) {
    const auto sol = rcubic::solve_geometric_fixed(c.lq, c.x0, std::vector<S>{S(4)}, per_unit(n));
    REQUIRE(sol.stats.steps == static_cast<long>(4 * n));
    const auto [e_x, e_v] = c.errors(sol);
    h.push_back(1.0 / static_cast<double>(n));
    ex.push_back(static_cast<double>(e_x));
    ev.push_back(static_cast<double>(e_v));
    INFO("h = 1/" << static_cast<double>(n) << ": |x - exact| = " << ex.back()
                  << ", |V - exact| = " << ev.back());
    CHECK(e_x >= 100 * eps<S>());
  }
  const double px = observed_order(h, ex), pv = observed_order(h, ev);
  INFO("observed order: x " << px << ", V " << pv);
  CHECK(std::abs(px - 4) <= 0.3);
  CHECK(std::abs(pv - 4) <= 0.3);
}

#if defined(RCUBIC_WITH_CVODE)
TEST_CASE("observed order 4 in x and in V on Example 9 against CVODE", "[geometric][order]") {
  const auto times = grid(0.0, 25.0, 50);
  rcubic::CvodeOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto ref = rcubic::solve_cvode(kExample9, SO3<double>(), times, tight);
  std::vector<double> h, ex, ev;
  for (double n : {4.0, 8.0, 16.0, 32.0}) {  // errors 1e-4 .. 1e-8, far above CVODE's ~1e-11
    const auto sol = rcubic::solve_geometric_fixed(kExample9, SO3<double>(), times, per_unit(n));
    double e_x = 0, e_v = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      e_x = std::max(e_x, static_cast<double>(
                              max_abs_diff(sol.samples[i].x.matrix(), ref.samples[i].x.matrix())));
      e_v = std::max(e_v, static_cast<double>(max_abs_diff(sol.samples[i].V, ref.samples[i].V)));
    }
    h.push_back(1 / n);
    ex.push_back(e_x);
    ev.push_back(e_v);
    INFO("h = 1/" << n << ": |x - CVODE| = " << e_x << ", |V - CVODE| = " << e_v);
  }
  const double px = observed_order(h, ex), pv = observed_order(h, ev);
  INFO("observed order: x " << px << ", V " << pv);
  CHECK(std::abs(px - 4) <= 0.3);
  CHECK(std::abs(pv - 4) <= 0.3);
}
#endif

TEST_CASE("x stays on SO(3): ||x^T x - I||_F <= 1e-13 after 1e4 steps", "[geometric][so3]") {
  const auto times = grid(0.0, 100.0, 100);
  const auto sol = rcubic::solve_geometric_fixed(kExample9, SO3<double>(), times, per_unit(100.0));
  REQUIRE(sol.stats.steps == 10000);
  double worst = 0;
  for (const auto& s : sol.samples)
    worst = std::max(worst, SO3<double>::orthonormality_error(s.x.matrix()));
  INFO("max ||x^T x - I||_F = " << worst);
  CHECK(worst <= 1e-13);
}

TEMPLATE_TEST_CASE("x stays on SO(3) like a random walk of rounding errors", "[geometric][so3]",
                   float, double, long double) {
  // 1e4 short steps (h = 4e-4). Forming I + (small) and multiplying would repeat nearly the
  // same rounding error in every step: measured 2361 eps in float here, against about 50 eps
  // for the x + x (exp(Omega) - I) update, in every precision.
  using S = TestType;
  const Corollary1<S> c;
  const auto sol =
      rcubic::solve_geometric_fixed(c.lq, c.x0, grid(S(0), S(4), 100), per_unit(S(2500)));
  REQUIRE(sol.stats.steps == 10000);
  S worst = 0;
  for (const auto& s : sol.samples)
    worst = std::max(worst, SO3<S>::orthonormality_error(s.x.matrix()));
  INFO("max ||x^T x - I||_F = " << static_cast<double>(worst / eps<S>()) << " eps");
  CHECK(worst <= 4 * eps<S>() * std::sqrt(S(10000)));
}

TEST_CASE("Examples 9 and 10 match CVODE and the scipy reference to 1e-9",
          "[geometric][reference]") {
  // Fixed step: 100 steps per unit time (2500 steps on Example 9). Adaptive: rtol 1e-11.
  struct Case {
    const char* file;
    const LieQuadratic<double>* lq;
  };
  for (const Case& c : {Case{"example9.csv", &kExample9}, Case{"example10.csv", &kExample10}}) {
    const auto ref = rcubic::test::read_reference(c.file);
    REQUIRE(ref.size() > 40);
    CHECK(rcubic::max_abs(ref.front().V - c.lq->V0()) == 0.0);
    CHECK(rcubic::max_abs(ref.front().ddV - c.lq->ddV0()) == 0.0);
    std::vector<double> times;
    for (const auto& r : ref)
      times.push_back(r.t);
#if defined(RCUBIC_WITH_CVODE)
    rcubic::CvodeOptions tight;
    tight.rtol = 1e-12;
    tight.atol = 1e-15;
    const auto cvode = rcubic::solve_cvode(*c.lq, SO3<double>(), times, tight);
#endif
    const auto fixed = rcubic::solve_geometric_fixed(*c.lq, SO3<double>(), times, per_unit(100.0));
    const auto adaptive =
        rcubic::solve_geometric_adaptive(*c.lq, SO3<double>(), times, tolerance(1e-11, 1e-14));
    for (const auto* sol : {&fixed, &adaptive}) {
      const char* name = sol == &fixed ? "fixed (100 steps per unit)" : "adaptive (rtol 1e-11)";
      REQUIRE(sol->samples.size() == ref.size());
      double vs_ref_v = 0, vs_ref_x = 0, vs_cvode_v = 0, vs_cvode_x = 0;
      for (std::size_t i = 0; i < ref.size(); ++i) {
        const auto& s = sol->samples[i];
        CHECK(s.t == times[i]);
        vs_ref_v = std::max({vs_ref_v, static_cast<double>(max_abs_diff(s.V, ref[i].V)),
                             static_cast<double>(max_abs_diff(s.dV, ref[i].dV)),
                             static_cast<double>(max_abs_diff(s.ddV, ref[i].ddV))});
        vs_ref_x = std::max(vs_ref_x, static_cast<double>(max_abs_diff(s.x.matrix(), ref[i].x)));
#if defined(RCUBIC_WITH_CVODE)
        const auto& r = cvode.samples[i];
        vs_cvode_v = std::max({vs_cvode_v, static_cast<double>(max_abs_diff(s.V, r.V)),
                               static_cast<double>(max_abs_diff(s.dV, r.dV)),
                               static_cast<double>(max_abs_diff(s.ddV, r.ddV)),
                               static_cast<double>(max_abs_diff(s.dddV, r.dddV))});
        vs_cvode_x =
            std::max(vs_cvode_x, static_cast<double>(max_abs_diff(s.x.matrix(), r.x.matrix())));
#endif
      }
      INFO(c.file << ", " << name << ", " << sol->stats.steps
                  << " steps: max |V - ref| = " << vs_ref_v << ", max |x - ref| = " << vs_ref_x
                  << ", max |V - CVODE| = " << vs_cvode_v << ", max |x - CVODE| = " << vs_cvode_x);
      CHECK(vs_ref_v <= 1e-9);
      CHECK(vs_ref_x <= 1e-9);
      CHECK(vs_cvode_v <= 1e-9);
      CHECK(vs_cvode_x <= 1e-9);
    }
  }
}

TEMPLATE_TEST_CASE("a cubically reparameterised geodesic is exact to rounding",
                   "[geometric][exact]", float, double, long double) {
  // V' x V = 0 here, so (V, V', V'', Omega) obeys a linear ODE with a nilpotent matrix M
  // (M^4 = 0): one RK4 step is exactly exp(h M). Only rounding is left, in every precision.
  using S = TestType;
  const Geodesic<S> g;
  const auto times = grid(g.t0, g.t0 + S(10), 40);
  const auto fixed = rcubic::solve_geometric_fixed(g.lq, g.x0, times, per_unit(S(10)));
  const auto adaptive = rcubic::solve_geometric_adaptive(g.lq, g.x0, times);
  for (const auto* sol : {&fixed, &adaptive}) {
    const LD err = g.error(*sol);
    const auto steps = static_cast<LD>(sol->stats.steps);
    INFO((sol == &fixed ? "fixed" : "adaptive")
         << ", " << sol->stats.steps
         << " steps: max error = " << static_cast<double>(err / eps<S>()) << " eps");
    CHECK(err <= 16 * eps<S>() * std::sqrt(steps));
  }
  // The adaptive driver sees the (rounding-level) error estimate and takes long steps.
  CHECK(adaptive.stats.steps <= 60);
}

TEMPLATE_TEST_CASE("Corollary 1: exp(tA) exp(tB) is reproduced to rounding", "[geometric][exact]",
                   float, double, long double) {
  // Steps small enough that the truncation error (0.06 h^4 on [0, 4], from the order test) is
  // below eps; what is left is rounding, a random walk of about eps sqrt(n).
  using S = TestType;
  const Corollary1<S> c;
  const S n = std::numeric_limits<S>::digits < 53    ? S(32)
              : std::numeric_limits<S>::digits == 53 ? S(4096)
                                                     : S(32768);
  const auto sol = rcubic::solve_geometric_fixed(c.lq, c.x0, grid(S(0), S(4), 8), per_unit(n));
  const auto [ex, ev] = c.errors(sol);
  const auto steps = static_cast<LD>(sol.stats.steps);
  INFO(sol.stats.steps << " steps: |x - exact| = " << static_cast<double>(ex / eps<S>())
                       << " eps, |V - exact| = " << static_cast<double>(ev / eps<S>()) << " eps");
  CHECK(ex <= 4 * eps<S>() * std::sqrt(steps));
  CHECK(ev <= 4 * eps<S>() * std::sqrt(steps));
}

TEMPLATE_TEST_CASE("the adaptive driver meets its default tolerance on Corollary 1",
                   "[geometric][adaptive]", float, double, long double) {
  using S = TestType;
  const Corollary1<S> c;
  const GeometricAdaptiveOptions<S> o;
  const auto sol = rcubic::solve_geometric_adaptive(c.lq, c.x0, grid(S(0), S(10), 50), o);
  const auto [ex, ev] = c.errors(sol);
  INFO("rtol = " << static_cast<double>(o.rtol) << ", " << sol.stats.steps
                 << " steps: |x - exact| = " << static_cast<double>(ex)
                 << ", |V - exact| = " << static_cast<double>(ev));
  CHECK(ex <= 10 * o.rtol);
  CHECK(ev <= 10 * o.rtol);
}

TEST_CASE("the adaptive driver honours a ladder of tolerances", "[geometric][adaptive]") {
  // Global error over [0, 10] against the exact solution, rtol = tol, atol = tol / 1000.
  // Measured: the error is 0.1 to 1 times tol; steps grow like tol^(-1/4) (order 4). With 1000
  // outputs the steps cut short to land on them are taken without the estimate wherever the
  // proposal spans two output gaps or more (GeometricAdaptiveOptions): the same bound holds.
  const Corollary1<double> c;
  for (const int outputs : {50, 1000}) {
    const auto times = grid(0.0, 10.0, outputs);
    double previous_err = 0;
    long previous_steps = 0;
    for (double tol : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
      const auto sol =
          rcubic::solve_geometric_adaptive(c.lq, c.x0, times, tolerance(tol, tol / 1000));
      const auto [ex, ev] = c.errors(sol);
      const double err = static_cast<double>(std::max(ex, ev));
      INFO(outputs << " outputs, tol " << tol << ": " << sol.stats.steps << " steps, "
                   << sol.stats.rejected_steps << " rejected, max error " << err << " = "
                   << err / tol << " tol");
      REQUIRE(sol.samples.size() == times.size());
      CHECK(err <= 10 * tol);
      // One evaluation of eq. (3) at t0, one for the first trial step, four per attempt.
      CHECK(sol.stats.rhs_evals == 2 + 4 * (sol.stats.steps + sol.stats.rejected_steps));
      if (outputs == 50 && previous_steps != 0) {
        CHECK(err <= previous_err / 10);  // tolerance 100x tighter: error at least 10x smaller
        const double growth =
            static_cast<double>(sol.stats.steps) / static_cast<double>(previous_steps);
        CHECK(growth >= 2.0);  // 100^(1/4) = 3.16 for order 4
        CHECK(growth <= 5.0);
      }
      previous_err = err;
      previous_steps = sol.stats.steps;
    }
  }
}

#if defined(RCUBIC_WITH_CVODE)
TEST_CASE("the adaptive driver honours a ladder of tolerances on Example 9 (vs CVODE)",
          "[geometric][adaptive]") {
  const auto times = grid(0.0, 25.0, 50);
  rcubic::CvodeOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto ref = rcubic::solve_cvode(kExample9, SO3<double>(), times, tight);
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {  // CVODE's own error is ~1e-11
    const auto sol = rcubic::solve_geometric_adaptive(kExample9, SO3<double>(), times,
                                                      tolerance(tol, tol / 1000));
    double err = 0;
    for (std::size_t i = 0; i < times.size(); ++i) {
      const auto& s = sol.samples[i];
      const auto& r = ref.samples[i];
      err = std::max({err, static_cast<double>(max_abs_diff(s.x.matrix(), r.x.matrix())),
                      static_cast<double>(max_abs_diff(s.V, r.V)),
                      static_cast<double>(max_abs_diff(s.dV, r.dV)),
                      static_cast<double>(max_abs_diff(s.ddV, r.ddV))});
    }
    INFO("tol " << tol << ": " << sol.stats.steps << " steps, max |. - CVODE| = " << err << " = "
                << err / tol << " tol");
    CHECK(err <= 10 * tol);
  }
}
#endif

TEST_CASE("fixed steps land on every output time; counts follow ceil(N L)", "[geometric]") {
  // 0.25 * 10 -> 3 steps, 0.75 * 10 -> 8, 24 * 10 -> 240.
  auto sol = rcubic::solve_geometric_fixed(kExample9, SO3<double>(),
                                           std::vector<double>{0.25, 1, 25}, per_unit(10.0));
  CHECK(sol.stats.steps == 3 + 8 + 240);
  CHECK(sol.stats.rhs_evals == 4 * sol.stats.steps);
  CHECK(sol.samples[0].t == 0.25);
  CHECK(sol.samples[2].t == 25.0);
  // Grids with rounded spacing do not gain extra steps: 0:0.1:25 at 10 per unit is 250 steps,
  // 0:0.5:25 at 40 per unit is 1000.
  std::vector<double> tenths, halves;
  for (int i = 0; i <= 250; ++i)
    tenths.push_back(0.1 * i);
  for (int i = 0; i <= 50; ++i)
    halves.push_back(0.5 * i);
  CHECK(
      rcubic::solve_geometric_fixed(kExample9, SO3<double>(), tenths, per_unit(10.0)).stats.steps ==
      250);
  CHECK(
      rcubic::solve_geometric_fixed(kExample9, SO3<double>(), halves, per_unit(40.0)).stats.steps ==
      1000);
  // A time equal to t0 returns the initial data untouched, in both drivers.
  const SO3<double> x0 = SO3<double>::exp(V3{0.1, -0.2, 0.3});
  for (const auto& s :
       {rcubic::solve_geometric_fixed(kExample10, x0, std::vector<double>{0, 1}).samples.front(),
        rcubic::solve_geometric_adaptive(kExample10, x0, std::vector<double>{0, 1})
            .samples.front()}) {
    CHECK(s.V == kExample10.V0());
    CHECK(s.dV == kExample10.dV0());
    CHECK(s.ddV == kExample10.ddV0());
    CHECK(s.dddV == kExample10.dddV0());
    CHECK(s.x.matrix() == x0.matrix());
  }
}

TEST_CASE("bad input throws rcubic::invalid_argument naming the argument", "[geometric][errors]") {
  const SO3<double> I;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto message_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const rcubic::invalid_argument& e) {
      return e.what();
    }
    return "(no rcubic::invalid_argument thrown)";
  };
  const auto fixed = [&](std::vector<double> t, GeometricFixedOptions<double> o = {}) {
    return [&I, t, o] { (void)rcubic::solve_geometric_fixed(kExample9, I, t, o); };
  };
  const auto adaptive = [&](std::vector<double> t, GeometricAdaptiveOptions<double> o = {}) {
    return [&I, t, o] { (void)rcubic::solve_geometric_adaptive(kExample9, I, t, o); };
  };
  const LieQuadratic<double> later(2.0, kExample9.V0(), kExample9.dV0(), kExample9.ddV0());
  for (const auto& times :
       {std::vector<double>{}, std::vector<double>{1, 2, 2}, std::vector<double>{1, 3, 2},
        std::vector<double>{-1, 2}, std::vector<double>{1, nan}, std::vector<double>{1, inf}}) {
    CHECK_THROWS_AS(fixed(times)(), rcubic::invalid_argument);
    CHECK_THROWS_AS(adaptive(times)(), rcubic::invalid_argument);
  }
  CHECK_THROWS_AS(rcubic::solve_geometric_fixed(later, I, std::vector<double>{1.0, 3.0}),
                  rcubic::invalid_argument);
  CHECK(message_of(fixed({1, 3, 2})).find("times[2]") != std::string::npos);
  CHECK(message_of(adaptive({-1, 2})).find("before t0") != std::string::npos);

  for (double n : {0.0, -1.0, nan, inf}) {
    INFO("steps_per_unit = " << n);
    CHECK(message_of(fixed({1}, per_unit(n))).find("steps_per_unit") != std::string::npos);
  }
  GeometricFixedOptions<double> no_steps;
  no_steps.max_steps_between_outputs = 0;
  CHECK(message_of(fixed({1}, no_steps)).find("max_steps") != std::string::npos);

  for (double r : {0.0, -1e-8, nan, inf, 1e-17}) {  // 1e-17 is below double's epsilon
    INFO("rtol = " << r);
    CHECK(message_of(adaptive({1}, tolerance(r, 1e-14))).find("rtol") != std::string::npos);
  }
  for (double a : {0.0, -1e-8, nan, inf}) {
    INFO("atol = " << a);
    CHECK(message_of(adaptive({1}, tolerance(1e-8, a))).find("atol") != std::string::npos);
  }
  GeometricAdaptiveOptions<double> o;
  o.max_attempts_between_outputs = -3;
  CHECK(message_of(adaptive({1}, o)).find("max_attempts_between_outputs") != std::string::npos);
  for (double h : {-0.1, nan, inf}) {
    o = GeometricAdaptiveOptions<double>{};
    o.initial_step = h;
    CHECK(message_of(adaptive({1}, o)).find("initial_step") != std::string::npos);
  }
  // Non-finite initial data cannot even be formed.
  CHECK_THROWS_AS(LieQuadratic<double>(0, V3{nan, 0, 0}, V3{}, V3{}), rcubic::invalid_argument);
}

TEST_CASE("integration failures throw rcubic::integration_error with the reason",
          "[geometric][errors]") {
  const SO3<double> I;
  const auto failure_of = [](auto&& f) {
    try {
      f();
    } catch (const rcubic::integration_error& e) {
      return std::pair{e.failure(), e.t_reached()};
    }
    FAIL("expected rcubic::integration_error");
    return std::pair{rcubic::IntegrationFailure::non_finite_state, -1.0};
  };
  // Too many steps: fixed (detected before integrating) and adaptive (part way).
  auto [why, t] = failure_of([&] {
    (void)rcubic::solve_geometric_fixed(kExample9, I, std::vector<double>{1, 25}, per_unit(1e9));
  });
  CHECK(why == rcubic::IntegrationFailure::too_many_steps);
  CHECK(t == 0.0);
  GeometricAdaptiveOptions<double> few;
  few.max_attempts_between_outputs = 5;
  std::tie(why, t) = failure_of(
      [&] { (void)rcubic::solve_geometric_adaptive(kExample9, I, std::vector<double>{25}, few); });
  CHECK(why == rcubic::IntegrationFailure::too_many_steps);
  CHECK(t > 0.0);
  CHECK(t < 25.0);
  // Overflow: |V| = 1e150 makes V'' x V and the stages overflow.
  const LieQuadratic<double> huge(0.0, V3{1e150, 1e150, 0}, V3{0, 1e150, 1e150},
                                  V3{1e150, 0, 1e150});
  std::tie(why, t) =
      failure_of([&] { (void)rcubic::solve_geometric_fixed(huge, I, std::vector<double>{1}); });
  CHECK(why == rcubic::IntegrationFailure::non_finite_state);
  std::tie(why, t) =
      failure_of([&] { (void)rcubic::solve_geometric_adaptive(huge, I, std::vector<double>{1}); });
  CHECK(why == rcubic::IntegrationFailure::non_finite_state);
  // At t = 1e9, |V| = 1e4 at rtol 1e-10 needs steps of ~1e-7, below 16 eps |t| = 3.6e-6.
  const LieQuadratic<double> late_and_fast(1e9, V3{1e4, 0, 0}, V3{0, 1e4, 0}, V3{0, 0, 1e4});
  std::tie(why, t) = failure_of([&] {
    (void)rcubic::solve_geometric_adaptive(late_and_fast, I, std::vector<double>{1e9 + 1});
  });
  CHECK(why == rcubic::IntegrationFailure::step_size_underflow);
  CHECK(t == 1e9);
  // The message says what happened; the type is an rcubic::error.
  try {
    (void)rcubic::solve_geometric_adaptive(kExample9, I, std::vector<double>{25}, few);
  } catch (const rcubic::error& e) {
    CHECK(std::string(e.what()).find("too many steps") != std::string::npos);
  }
}

TEMPLATE_TEST_CASE("float and long double fail cleanly on data their range cannot hold",
                   "[geometric][errors]", float, long double) {
  using S = TestType;
  const S big = std::sqrt(std::numeric_limits<S>::max());  // V'' x V ~ max: stages overflow
  const LieQuadratic<S> huge(S(0), Vec3<S>{big, big, 0}, Vec3<S>{0, big, big},
                             Vec3<S>{big, 0, big});
  CHECK_THROWS_AS(rcubic::solve_geometric_fixed(huge, SO3<S>(), std::vector<S>{S(1)}),
                  rcubic::integration_error);
  CHECK_THROWS_AS(rcubic::solve_geometric_adaptive(huge, SO3<S>(), std::vector<S>{S(1)}),
                  rcubic::integration_error);
}
