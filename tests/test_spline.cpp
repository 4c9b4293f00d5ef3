// Riemannian cubic splines and Hermite segments (rcubic/spline.hpp) against independent
// values: the keyframes, CVODE integrations of the returned knot data, the scipy reference
// solution of Example 10, exact special cases, the first variation of J, and the C^2
// rotation-vector baseline as a non-critical interpolant.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/spline.hpp>
#include <thread>
#include <type_traits>
#include <vector>

#include "../support/rotvec_spline_baseline.hpp"
#include "support/cvode_reference.hpp"
#include "support/exact_residual.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/random.hpp"
#include "support/random_keyframes.hpp"
#include "support/reference_data.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::HermiteSegment;
using rcubic::Keyframe;
using rcubic::LieQuadratic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

using rcubic::test::cvode_segment;
using rcubic::test::random_walk;

rcubic::CvodeOptions tight() {
  return rcubic::test::reference_cvode_options();
}

double dist(const SO3<double>& a, const SO3<double>& b) {
  return rcubic::frobenius_norm(a.matrix() - b.matrix());
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, independent of the library).
struct Gauss {
  std::vector<double> x, w;
  explicit Gauss(int n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x.push_back(z);
      w.push_back(2 / ((1 - z * z) * dp * dp));
    }
  }
};

// --- The perturbation x_eps = x exp(eps hat(w)) and its J, with forward-mode derivatives ---
struct D {  // a number with its time derivative
  double v = 0, d = 0;
};
D operator+(D a, D b) {
  return {a.v + b.v, a.d + b.d};
}
D operator-(D a, D b) {
  return {a.v - b.v, a.d - b.d};
}
D operator*(D a, D b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
D operator*(double s, D a) {
  return {s * a.v, s * a.d};
}
using DV = std::array<D, 3>;
DV operator+(const DV& a, const DV& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
DV operator-(const DV& a, const DV& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
DV operator*(D s, const DV& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
DV crossD(const DV& a, const DV& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
D dotD(const DV& a, const DV& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
DV make(const V3& v, const V3& d) {
  return {D{v[0], d[0]}, D{v[1], d[1]}, D{v[2], d[2]}};
}
/// sum_m (-1)^m x^m / (2m + k)!, for the Rodrigues coefficients as functions of theta^2.
D coef(D x, int k) {
  D sum{0, 0}, p{1, 0};
  double f = 1;
  for (int i = 2; i <= k; ++i)
    f *= i;
  for (int m = 0; m < 10; ++m) {
    sum = sum + ((m % 2 ? -1.0 : 1.0) / f) * p;
    p = p * x;
    f *= (2 * m + k + 1) * (2 * m + k + 2);
  }
  return sum;
}

/// w, w', w'' of a perturbation at t.
struct Wave {
  V3 w, dw, ddw;
};

/// V_eps' at t for x_eps = x exp(eps hat(w)):
/// V_eps = exp(-eps hat(w)) V + J_r(eps w) eps w', differentiated in t by dual numbers.
V3 perturbed_acceleration(const V3& V, const V3& dV, const Wave& p, double eps) {
  const DV u = make(eps * p.w, eps * p.dw), du = make(eps * p.dw, eps * p.ddw);
  const D x = dotD(u, u);
  const D a = coef(x, 1), b = coef(x, 2), c = coef(x, 3);  // sin/th, (1-cos)/th^2, (th-sin)/th^3
  const DV Vd = make(V, dV);
  const DV uV = crossD(u, Vd);
  const DV RtV = Vd - a * uV + b * crossD(u, uV);  // exp(-hat(u)) V
  const DV udu = crossD(u, du);
  const DV Jdu = du - b * udu + c * crossD(u, udu);  // J_r(u) u'
  const DV Ve = RtV + Jdu;
  return V3{Ve[0].d, Ve[1].d, Ve[2].d};
}

/// J(eps) = int |V_eps'|^2 for an interpolant given by `sample(t) -> (V, V')`, with 20-point
/// Gauss-Legendre on each segment, where everything is smooth.
template <class Sample, class Perturbation>
double perturbed_energy(const std::vector<Keyframe>& keys, Sample sample, Perturbation pert,
                        double eps) {
  static const Gauss g(20);
  double J = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const double a = keys[k].t, h = keys[k + 1].t - a;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const double t = a + 0.5 * h * (1 + g.x[i]);
      const auto [V, dV] = sample(t);
      J += 0.5 * h * g.w[i] * rcubic::squared_norm(perturbed_acceleration(V, dV, pert(k, t), eps));
    }
  }
  return J;
}

/// The first variation 2 int <V', w'' + V x w'> (derived in docs/architecture.md, "Splines").
template <class Sample, class Perturbation>
double first_variation(const std::vector<Keyframe>& keys, Sample sample, Perturbation pert) {
  static const Gauss g(20);
  double dJ = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    const double a = keys[k].t, h = keys[k + 1].t - a;
    for (std::size_t i = 0; i < g.x.size(); ++i) {
      const double t = a + 0.5 * h * (1 + g.x[i]);
      const auto [V, dV] = sample(t);
      const Wave p = pert(k, t);
      dJ += 0.5 * h * g.w[i] * 2 * rcubic::dot(dV, p.ddw + rcubic::cross(V, p.dw));
    }
  }
  return dJ;
}

}  // namespace

TEST_CASE("splines interpolate and are C^2 and meet their end conditions (CVODE on the knot data)",
          "[spline][cvode]") {
  struct Case {
    const char* name;
    EndCondition start, end;
  };
  const V3 w0{0.3, -0.2, 0.4}, w1{-0.5, 0.1, 0.2};
  const std::vector<Case> cases{
      {"natural", EndCondition::natural(), EndCondition::natural()},
      {"clamped", EndCondition::clamped(w0), EndCondition::clamped(w1)},
      {"natural-clamped", EndCondition::natural(), EndCondition::clamped(w1)},
      {"clamped-natural", EndCondition::clamped(w0), EndCondition::natural()}};
  for (double step : {0.1, 0.5, 1.0}) {
    for (const Case& c : cases) {
      const auto keys = random_walk(12, step, 1000 + static_cast<std::uint32_t>(step * 10));
      const CubicSpline s(keys, c.start, c.end);
      double interp = 0, jump = 0, eval = 0;
      for (std::size_t i = 0; i < keys.size(); ++i)
        interp = std::max(interp, dist(s.evaluate(keys[i].t).x, keys[i].R));
      for (std::size_t i = 0; i < s.segments(); ++i) {
        const auto sol = cvode_segment(s, i, 5);
        const auto& e = sol.samples.back();
        interp = std::max(interp, dist(e.x, keys[i + 1].R));
        if (i + 1 < s.segments()) {  // V, V' at t_{i+1}^- (CVODE) against segment i + 1's data
          const auto next = s.segment_data(i + 1);
          jump = std::max({jump, rcubic::norm(e.V - next.V0()), rcubic::norm(e.dV - next.dV0())});
        }
        for (std::size_t j = 0; j + 1 < sol.samples.size(); ++j) {
          const auto& r = sol.samples[j];
          const auto p = s.evaluate(r.t);
          eval = std::max({eval, dist(p.x, r.x), rcubic::norm(p.V - r.V), rcubic::norm(p.dV - r.dV),
                           rcubic::norm(p.ddV - r.ddV)});
        }
      }
      const auto first = s.evaluate(keys.front().t), last = s.evaluate(keys.back().t);
      const auto end_cvode = cvode_segment(s, s.segments() - 1, 0).samples.back();
      const double start_err = c.start.kind == EndCondition::Kind::natural
                                   ? rcubic::norm(first.dV)
                                   : rcubic::norm(first.V - w0);
      const double end_err =
          c.end.kind == EndCondition::Kind::natural
              ? std::max(rcubic::norm(last.dV), rcubic::norm(end_cvode.dV))
              : std::max(rcubic::norm(last.V - w1), rcubic::norm(end_cvode.V - w1));
      INFO(c.name << ", " << step << " rad steps: " << s.iterations() << " iterations, residual "
                  << s.residual() << "; keyframe error " << interp << ", V/V' jump " << jump
                  << ", evaluate vs CVODE " << eval << ", ends " << start_err << ", " << end_err);
      CHECK(s.residual() <= 1e-10);
      CHECK(s.iterations() >= 1);
      CHECK(interp <= 1e-10);
      CHECK(jump <= 1e-9);
      CHECK(eval <= 1e-9);
      CHECK(start_err <= 1e-9);
      CHECK(end_err <= 1e-9);
    }
  }
}

TEST_CASE("each segment satisfies the Lie quadratic equation inside", "[spline]") {
  const auto keys = random_walk(8, 0.8, 77);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::clamped(V3{0.2, 0.1, -0.3}));
  double worst_C = 0, worst_fd = 0, worst_c = 0;
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double a = s.times()[i], b = s.times()[i + 1];
    const LieQuadratic<double> lq = s.segment_data(i);
    const V3 C = lq.C();  // eq. (2): V'' - V' x V is constant on a segment
    for (int j = 1; j < 20; ++j) {
      const double t = a + (b - a) * j / 20;
      const auto p = s.evaluate(t);
      worst_C = std::max(worst_C, rcubic::norm(p.ddV - rcubic::cross(p.dV, p.V) - C));
      worst_c = std::max(worst_c, std::abs(rcubic::squared_norm(p.ddV) - lq.c()));
      // eq. (3) by a central difference of V'': V''' = V'' x V.
      const double d = 1e-4;
      const V3 dddV = (s.evaluate(t + d).ddV - s.evaluate(t - d).ddV) / (2 * d);
      worst_fd = std::max(worst_fd, rcubic::norm(dddV - rcubic::cross(p.ddV, p.V)));
    }
  }
  // The evaluated curve is the integrated cubic with the knot correction, which changes V''
  // by at most (120 |E0| + 60 |E1| + 12 |E2|) / h^3 <= 192 residual / h^3 (h = 1 here;
  // spline/detail/knot_correction.hpp), and so |V''|^2 by twice |V''| times that.
  double max_ddV = 0;
  for (std::size_t i = 0; i < s.segments(); ++i)
    max_ddV = std::max(max_ddV, rcubic::norm(s.segment_data(i).ddV0()));
  const double correction = 192 * s.residual();
  INFO("max |V'' - V' x V - C| = " << worst_C << ", max ||V''|^2 - c| = " << worst_c
                                   << ", max |V'''(central difference) - V'' x V| = " << worst_fd
                                   << "; residual " << s.residual());
  CHECK(worst_C <= 1e-10 + 2 * correction);
  CHECK(worst_c <= 1e-10 + 2 * (max_ddV + correction) * correction);

  CHECK(worst_fd <= 1e-7);  // the difference quotient's own error is ~ d^2 |V^(5)| / 6
}

TEST_CASE("the spline is a critical point of J but the rotation-vector baseline is not",
          "[spline][critical]") {
  const auto keys = random_walk(8, 0.5, 4242);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
  auto spline_sample = [&](double t) {
    const auto p = s.evaluate(t);
    return std::pair<V3, V3>{p.V, p.dV};
  };
  auto base_sample = [&](double t) {
    const auto p = base.evaluate(t);
    return std::pair<V3, V3>{p.V, p.dV};
  };
  rcubic::test::Random rng(9);
  std::vector<V3> amp;
  for (std::size_t k = 0; k < keys.size(); ++k)
    amp.push_back(rng.vec(1.0));
  const double h = 1.0;
  // Interior: w = c_k sin^3(pi s / h) on segment k; w, w', w'' vanish at every knot, so
  // x_eps interpolates the keyframes, is C^2, and keeps clamped velocities too.
  auto interior = [&](std::size_t k, double t) {
    const double u = M_PI * (t - keys[k].t) / h, sn = std::sin(u), cs = std::cos(u);
    const double f = M_PI / h;
    return Wave{amp[k] * (sn * sn * sn), amp[k] * (3 * sn * sn * cs * f),
                amp[k] * ((6 * sn * cs * cs - 3 * sn * sn * sn) * f * f)};
  };
  // Free ends: w = c (s/h)(1 - s/h)^3 on the first segment, its mirror on the last: w = 0 at
  // every knot but w' != 0 at t_0 and t_n, which a natural end allows.
  const std::size_t n = keys.size() - 1;
  auto ends = [&](std::size_t k, double t) {
    if (k != 0 && k != n - 1) return Wave{};
    const bool first = k == 0;
    const double u = first ? (t - keys[0].t) / h : (keys[n].t - t) / h;  // 0 at the free end
    const double sg = first ? 1.0 : -1.0;                                // du/dt
    const double g = u * std::pow(1 - u, 3);
    const double dg = std::pow(1 - u, 3) - 3 * u * std::pow(1 - u, 2);
    const double ddg = -6 * std::pow(1 - u, 2) + 6 * u * (1 - u);
    const V3 c = first ? amp[0] : amp[n];
    return Wave{c * g, c * (dg * sg / h), c * (ddg / (h * h))};
  };
  // Across knots: w = c sin(pi (t - t_0) / h), smooth on [t_0, t_n], zero at every knot but
  // with w' != 0 there, so it probes the knot terms <V', w'> (continuity of V') as well.
  const V3 c_knots = rng.vec(1.0);
  auto across = [&](std::size_t, double t) {
    const double f = M_PI / h, u = f * (t - keys[0].t);
    return Wave{c_knots * std::sin(u), c_knots * (f * std::cos(u)),
                c_knots * (-f * f * std::sin(u))};
  };
  const double eps = 1e-4;
  auto measure = [&](auto sample, auto pert, double& dJ, double& d2J, double& fv) {
    const double Jp = perturbed_energy(keys, sample, pert, eps);
    const double Jm = perturbed_energy(keys, sample, pert, -eps);
    const double J0 = perturbed_energy(keys, sample, pert, 0.0);
    dJ = (Jp - Jm) / (2 * eps);
    d2J = (Jp + Jm - 2 * J0) / (eps * eps);
    fv = first_variation(keys, sample, pert);
    return J0;
  };
  double dJs = 0, d2Js = 0, fvs = 0, dJb = 0, d2Jb = 0, fvb = 0;
  const double Js = measure(spline_sample, interior, dJs, d2Js, fvs);
  const double Jb = measure(base_sample, interior, dJb, d2Jb, fvb);
  double dJe = 0, d2Je = 0, fve = 0, dJbe = 0, d2Jbe = 0, fvbe = 0;
  measure(spline_sample, ends, dJe, d2Je, fve);
  measure(base_sample, ends, dJbe, d2Jbe, fvbe);
  double dJk = 0, d2Jk = 0, fvk = 0, dJbk = 0, d2Jbk = 0, fvbk = 0;
  measure(spline_sample, across, dJk, d2Jk, fvk);
  measure(base_sample, across, dJbk, d2Jbk, fvbk);
  INFO("J: spline " << Js << " (energy() " << s.energy() << "), baseline " << Jb);
  INFO("interior: spline dJ/deps " << dJs << " (first variation " << fvs << "), d2J " << d2Js
                                   << "; baseline dJ/deps " << dJb << " (" << fvb << "), d2J "
                                   << d2Jb);
  INFO("free ends: spline dJ/deps " << dJe << " (" << fve << "), d2J " << d2Je
                                    << "; baseline dJ/deps " << dJbe << " (" << fvbe << ")");
  INFO("across knots: spline dJ/deps " << dJk << " (" << fvk << "), d2J " << d2Jk
                                       << "; baseline dJ/deps " << dJbk << " (" << fvbk << ")");
  // J is the spline's own energy, computed independently here.
  CHECK(std::abs(Js - s.energy()) <= 1e-12 * Js);
  // Critical: the first variation, made scale-free by Cauchy-Schwarz
  // (|dJ| <= 2 sqrt(J) sqrt(int |dV'|^2) and d2J ~ 2 int |dV'|^2), is zero up to the Newton
  // residual (1e-10) and the quadrature's rounding (J ~ 6, eps = 1e-4: 1e-11 in dJ, 1e-13
  // relative). J is not decreased to second order (d2J > 0) in either family.
  auto relative = [](double dJ, double J, double d2J) { return std::abs(dJ) / std::sqrt(J * d2J); };
  constexpr double kCritical = 1e-8;
  CHECK(relative(dJs, Js, d2Js) <= kCritical);
  CHECK(relative(fvs, Js, d2Js) <= kCritical);
  CHECK(d2Js > 0);
  CHECK(relative(dJe, Js, d2Je) <= kCritical);
  CHECK(relative(fve, Js, d2Je) <= kCritical);
  CHECK(d2Je > 0);
  CHECK(relative(dJk, Js, d2Jk) <= kCritical);
  CHECK(relative(fvk, Js, d2Jk) <= kCritical);
  CHECK(d2Jk > 0);
  // The same check fails for the baseline, by orders of magnitude: it is C^2 and interpolates,
  // but J decreases to first order along -w, so it is not a critical point.
  CHECK(relative(dJb, Jb, d2Jb) > 1000 * kCritical);
  CHECK(relative(fvb, Jb, d2Jb) > 1000 * kCritical);
  CHECK(relative(dJbe, Jb, d2Jbe) > 1000 * kCritical);
  CHECK(relative(dJbk, Jb, d2Jbk) > 1000 * kCritical);
  CHECK(Jb > Js);
}

TEST_CASE("a 2-keyframe clamped spline is the Hermite segment and CVODE confirms both",
          "[spline][hermite][cvode]") {
  rcubic::test::Random rng(31);
  for (int trial = 0; trial < 4; ++trial) {
    const double t0 = rng.uniform(-1, 1), t1 = t0 + rng.uniform(0.3, 2.0);
    const SO3<double> x0 = SO3<double>::exp(rng.vec(2.0));
    const SO3<double> x1 = x0 * SO3<double>::exp(rng.vec_with_norm(0.3, 1.5));
    const V3 V0 = rng.vec(1.0), V1 = rng.vec(1.0);
    // Both solvers are accurate to their tolerance (the iteration may stop just below it), so
    // they are compared at a tolerance of 1e-12 with checks at 1e-10 and 1e-9.
    rcubic::SplineOptions o;
    o.residual_tolerance = 1e-12;
    const HermiteSegment hseg(t0, x0, V0, t1, x1, V1, o);
    const std::vector<Keyframe> keys{{t0, x0}, {t1, x1}};
    const CubicSpline s(keys, EndCondition::clamped(V0), EndCondition::clamped(V1), o);
    const LieQuadratic<double> a = hseg.initial_data(), b = s.segment_data(0);
    const double data_diff =
        std::max({rcubic::norm(a.V0() - b.V0()), rcubic::norm(a.dV0() - b.dV0()),
                  rcubic::norm(a.ddV0() - b.ddV0())});
    double eval_diff = 0;
    for (int j = 0; j <= 10; ++j) {
      const double t = j == 10 ? t1 : t0 + (t1 - t0) * j / 10;  // t0 + (t1 - t0) may pass t1
      const auto p = hseg.evaluate(t), q = s.evaluate(t);
      eval_diff =
          std::max({eval_diff, dist(p.x, q.x), rcubic::norm(p.V - q.V), rcubic::norm(p.dV - q.dV)});
    }
    const double tt[1] = {t1};
    const auto e = rcubic::solve_cvode(a, x0, tt, tight()).samples.back();
    INFO("trial " << trial << ": Hermite " << hseg.iterations() << " iterations (residual "
                  << hseg.residual() << "), spline " << s.iterations() << "; knot data differ by "
                  << data_diff << ", evaluations by " << eval_diff << "; CVODE end |x - x1| "
                  << dist(e.x, x1) << ", |V - V1| " << rcubic::norm(e.V - V1));
    CHECK(data_diff <= 1e-9);
    CHECK(eval_diff <= 1e-10);
    CHECK(rcubic::norm(a.V0() - V0) == 0.0);
    CHECK(dist(e.x, x1) <= 1e-10);
    CHECK(rcubic::norm(e.V - V1) <= 1e-9);
    CHECK(std::abs(hseg.energy() - s.energy()) <= 1e-10 * (1 + s.energy()));
  }
}

TEST_CASE("a spline through samples of one Riemannian cubic is that cubic (scipy reference)",
          "[spline][reference]") {
  // Example 10 integrated by scipy (tests/data/README.md), keyframes at t = 0, 1, ..., 10 and
  // the cubic's own V at both ends: the clamped spline must be the cubic itself.
  const auto ref = rcubic::test::read_reference("example10.csv");
  std::vector<Keyframe> keys;
  for (const auto& r : ref) {
    if (std::abs(r.t - std::round(r.t)) < 1e-12) {
      keys.push_back(Keyframe{r.t, SO3<double>::from_matrix(r.x)});
    }
  }
  REQUIRE(keys.size() == 11);
  const CubicSpline s(keys, EndCondition::clamped(ref.front().V),
                      EndCondition::clamped(ref.back().V));
  double wx = 0, wv = 0, wa = 0, wj = 0;
  for (const auto& r : ref) {
    const auto p = s.evaluate(r.t);
    wx = std::max(wx, rcubic::frobenius_norm(p.x.matrix() - r.x));
    wv = std::max(wv, rcubic::norm(p.V - r.V));
    wa = std::max(wa, rcubic::norm(p.dV - r.dV));
    wj = std::max(wj, rcubic::norm(p.ddV - r.ddV));
  }
  INFO(s.iterations() << " iterations, residual " << s.residual() << "; max |x - ref| " << wx
                      << ", |V - ref| " << wv << ", |V' - ref| " << wa << ", |V'' - ref| " << wj);
  CHECK(wx <= 1e-9);
  CHECK(wv <= 1e-9);
  CHECK(wa <= 1e-9);
  CHECK(wj <= 1e-9);  // one cubic: V'' does not jump at the knots either
}

TEST_CASE("exact cases: a geodesic and a cubically reparameterised geodesic", "[spline][exact]") {
  const V3 D{0.48, -0.6, 0.64};  // unit
  const SO3<double> x0 = SO3<double>::exp(V3{0.3, 0.2, -1.0});
  SECTION("uniform samples of a geodesic: the natural spline is the geodesic, J = 0") {
    std::vector<Keyframe> keys;
    for (int i = 0; i <= 6; ++i)
      keys.push_back(Keyframe{0.5 * i, x0 * SO3<double>::exp((0.7 * 0.5 * i) * D)});
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    double worst = 0;
    for (int j = 0; j <= 60; ++j) {
      const double t = 3.0 * j / 60;
      const auto p = s.evaluate(t);
      worst = std::max({worst, dist(p.x, x0 * SO3<double>::exp((0.7 * t) * D)),
                        rcubic::norm(p.V - 0.7 * D), rcubic::norm(p.dV)});
    }
    INFO("max error " << worst << ", J = " << s.energy() << ", iterations " << s.iterations());
    CHECK(worst <= 1e-12);
    CHECK(s.energy() <= 1e-20);
  }
  SECTION("x = x0 exp(Q(t) D), Q cubic: clamped with Q'(t_0) D and Q'(t_n) D, J = int Q''^2") {
    auto Q = [](double t) { return 0.3 * t + 0.2 * t * t - 0.05 * t * t * t; };
    auto dQ = [](double t) { return 0.3 + 0.4 * t - 0.15 * t * t; };
    auto ddQ = [](double t) { return 0.4 - 0.3 * t; };
    std::vector<Keyframe> keys;
    for (int i = 0; i <= 5; ++i)
      keys.push_back(Keyframe{0.8 * i, x0 * SO3<double>::exp(Q(0.8 * i) * D)});
    const CubicSpline s(keys, EndCondition::clamped(dQ(0) * D), EndCondition::clamped(dQ(4) * D));
    double worst = 0;
    for (int j = 0; j <= 40; ++j) {
      const double t = 4.0 * j / 40;
      const auto p = s.evaluate(t);
      worst = std::max({worst, dist(p.x, x0 * SO3<double>::exp(Q(t) * D)),
                        rcubic::norm(p.V - dQ(t) * D), rcubic::norm(p.dV - ddQ(t) * D),
                        rcubic::norm(p.ddV - (-0.3) * D)});
    }
    // int_0^4 (0.4 - 0.3 t)^2 dt = [-(0.4 - 0.3 t)^3 / 0.9]_0^4
    const double J = (std::pow(0.4, 3) - std::pow(0.4 - 1.2, 3)) / 0.9;
    INFO("max error " << worst << ", J = " << s.energy() << " (exact " << J << ")");
    CHECK(worst <= 1e-10);
    CHECK(std::abs(s.energy() - J) <= 1e-12 * J);
  }
}

TEST_CASE("J agrees with a quadrature of CVODE's V' from the knot data", "[spline][energy]") {
  const auto keys = random_walk(6, 0.7, 5);
  const CubicSpline s(keys, EndCondition::clamped(V3{0.1, 0.2, 0.3}), EndCondition::natural());
  const Gauss g(16);
  double J = 0;
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double a = s.times()[i], h = s.times()[i + 1] - a;
    std::vector<double> times;
    for (double x : g.x)
      times.push_back(a + 0.5 * h * (1 + x));
    std::sort(times.begin(), times.end());
    const auto sol = rcubic::solve_cvode(s.segment_data(i), s.keyframe(i), times, tight());
    std::vector<double> w = g.w;  // the nodes are symmetric, so sorting keeps the weights
    for (std::size_t j = 0; j < times.size(); ++j)
      J += 0.5 * h * w[j] * rcubic::squared_norm(sol.samples[j].dV);
  }
  INFO("energy() = " << s.energy() << ", quadrature of CVODE's V' = " << J);
  CHECK(std::abs(s.energy() - J) <= 1e-10 * J);
}

TEST_CASE("keyframe hygiene: q and -q and hemisphere crossings and unit tolerance",
          "[spline][keys]") {
  const std::vector<double> t{0, 1, 2, 3, 4, 5};
  std::vector<std::array<double, 4>> q, flipped;
  rcubic::test::Random rng(3);
  SO3<double> R;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto qi = R.quaternion();
    q.push_back(qi);
    const double sg = i % 2 ? -1.0 : 1.0;
    flipped.push_back({sg * qi[0], sg * qi[1], sg * qi[2], sg * qi[3]});
    R = R * SO3<double>::exp(rng.vec_with_norm(0.6, 0.6));
  }
  SECTION("q and -q give the same spline") {
    const auto k1 = rcubic::keyframes_from_quaternions(t, q);
    const auto k2 = rcubic::keyframes_from_quaternions(t, flipped);
    const CubicSpline a(k1, EndCondition::natural(), EndCondition::natural());
    const CubicSpline b(k2, EndCondition::natural(), EndCondition::natural());
    double diff = 0;
    for (int j = 0; j <= 50; ++j) {
      const auto p = a.evaluate(5.0 * j / 50), r = b.evaluate(5.0 * j / 50);
      diff = std::max({diff, dist(p.x, r.x), rcubic::norm(p.V - r.V)});
    }
    CHECK(diff == 0.0);
  }
  SECTION("a uniform turn through pi and beyond: quaternion signs alternate, the spline does not") {
    // x(t) = exp(0.9 t e3): keyframe quaternions (cos 0.45 t, 0, 0, sin 0.45 t) cross w = 0 at
    // t = pi / 0.9; given in the w >= 0 hemisphere they jump sign there.
    std::vector<double> tt;
    std::vector<std::array<double, 4>> qq;
    for (int i = 0; i <= 8; ++i) {
      const double a = 0.45 * i;
      const double sg = std::cos(a) < 0 ? -1.0 : 1.0;
      tt.push_back(i);
      qq.push_back({sg * std::cos(a), 0, 0, sg * std::sin(a)});
    }
    const CubicSpline s(rcubic::keyframes_from_quaternions(tt, qq), EndCondition::natural(),
                        EndCondition::natural());
    double worst = 0;
    for (int j = 0; j <= 80; ++j) {
      const double ti = 8.0 * j / 80;
      worst = std::max(worst, rcubic::norm(s.evaluate(ti).V - V3{0, 0, 0.9}));
    }
    CHECK(worst <= 1e-12);
  }
  SECTION("quaternions within 1e-6 of unit are accepted, beyond are rejected naming the key") {
    auto scaled = q;
    for (double& c : scaled[2])
      c *= 1 + 5e-7;
    CHECK_NOTHROW(rcubic::keyframes_from_quaternions(t, scaled));
    for (double& c : scaled[2])
      c *= 1 + 2e-6;
    try {
      (void)rcubic::keyframes_from_quaternions(t, scaled);
      FAIL("no exception");
    } catch (const rcubic::not_a_rotation& e) {
      CHECK_THAT(e.what(), Catch::Contains("keyframe 2"));
    }
    scaled[2] = {std::nan(""), 0, 0, 1};
    CHECK_THROWS_AS(rcubic::keyframes_from_quaternions(t, scaled), rcubic::not_a_rotation);
    CHECK_THROWS_AS(rcubic::keyframes_from_quaternions(std::vector<double>{0, 1}, q),
                    rcubic::invalid_argument);
  }
}

TEST_CASE("a segment at or near pi takes the principal branch", "[spline][keys][pi]") {
  // Two keyframes, natural ends: the spline is the geodesic x0 exp(t log(x0^T x1) / h), whose
  // direction is the branch taken.
  const SO3<double> x0 = SO3<double>::exp(V3{0.2, -0.4, 0.1});
  auto spline_velocity = [&](const V3& rotation) {
    const std::vector<Keyframe> keys{{0, x0}, {2, x0 * SO3<double>::exp(rotation)}};
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    return s.evaluate(1.0).V;
  };
  const V3 e3{0, 0, 1};
  // pi - 1e-3 about +e3 and about -e3: the shorter way round each time, opposite directions.
  const V3 a = spline_velocity((M_PI - 1e-3) * e3), b = spline_velocity(-(M_PI - 1e-3) * e3);
  CHECK(rcubic::norm(a - ((M_PI - 1e-3) / 2) * e3) <= 1e-12);
  CHECK(rcubic::norm(b + ((M_PI - 1e-3) / 2) * e3) <= 1e-12);
  // pi + 1e-3 about +e3 is pi - 1e-3 about -e3: the spline turns the other way.
  const V3 c = spline_velocity((M_PI + 1e-3) * e3);
  CHECK(rcubic::norm(c + ((M_PI - 1e-3) / 2) * e3) <= 1e-9);
  // Exactly pi. exp(pi n) is not exactly a half turn in double (sin(pi) = 1.2e-16 leaves a
  // skew part along n), so the half turn is built from quaternions with w = 0, whose matrix
  // 2 n n^T - I is exactly symmetric, and the first keyframe is the identity so that
  // R_0^T R_1 is that matrix. Then SO3::log's tie rule decides: the axis whose
  // largest-magnitude component (here the third) is positive, for q and for -q alike.
  const std::vector<double> tt{0, 2};
  for (double sg : {1.0, -1.0}) {
    const std::vector<std::array<double, 4>> qs{{1, 0, 0, 0}, {0, 0, sg * 0.6, -sg * 0.8}};
    const auto keys = rcubic::keyframes_from_quaternions(tt, qs);
    const V3 vee = rcubic::vee(keys[1].R.matrix());
    REQUIRE(rcubic::norm(vee) == 0.0);  // exactly a half turn: the tie rule applies
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    const V3 d = s.evaluate(1.0).V;
    INFO("sign " << sg << ": V = (" << d[0] << ", " << d[1] << ", " << d[2] << ")");
    CHECK(rcubic::norm(d - (M_PI / 2) * V3{0.0, -0.6, 0.8}) <= 1e-12);
  }
  // Within 1e-12 rad of pi on the rounded side: still the shorter way, about +n.
  const V3 n{0.0, 0.6, -0.8};
  const V3 e = spline_velocity(M_PI * n);
  CHECK(rcubic::norm(e - (M_PI / 2) * n) <= 1e-9);
}

TEST_CASE("bad input and non-convergence throw rcubic::error subtypes with clear messages",
          "[spline][errors]") {
  const auto keys = random_walk(5, 0.5, 8);
  const auto nat = EndCondition::natural();
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const rcubic::error& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  CHECK_THROWS_AS(CubicSpline(std::vector<Keyframe>{keys[0]}, nat, nat), rcubic::invalid_argument);
  CHECK_THAT(message([&] { CubicSpline(std::vector<Keyframe>{}, nat, nat); }),
             Catch::Contains("at least 2 keyframes, got 0"));
  auto repeated = keys;
  repeated[3].t = repeated[2].t;
  CHECK_THAT(message([&] { CubicSpline(repeated, nat, nat); }),
             Catch::Contains("strictly increasing: t[3] = 2 <= t[2] = 2"));
  auto backwards = keys;
  backwards[4].t = 1.5;
  CHECK_THROWS_AS(CubicSpline(backwards, nat, nat), rcubic::invalid_argument);
  auto nan_time = keys;
  nan_time[1].t = std::nan("");
  CHECK_THAT(message([&] { CubicSpline(nan_time, nat, nat); }), Catch::Contains("keyframe 1"));
  const V3 bad{1, std::numeric_limits<double>::infinity(), 0};
  CHECK_THAT(message([&] { CubicSpline(keys, EndCondition::clamped(bad), nat); }),
             Catch::Contains("clamped start velocity"));
  rcubic::SplineOptions o;
  o.residual_tolerance = 0;
  CHECK_THAT(message([&] { CubicSpline(keys, nat, nat, o); }), Catch::Contains("tolerance"));
  o.residual_tolerance = std::nan("");
  CHECK_THROWS_AS(CubicSpline(keys, nat, nat, o), rcubic::invalid_argument);
  o = {};
  o.max_iterations = 0;
  CHECK_THROWS_AS(CubicSpline(keys, nat, nat, o), rcubic::invalid_argument);
  CHECK_THROWS_AS(HermiteSegment(1, SO3<double>(), V3{}, 1, SO3<double>(), V3{}),
                  rcubic::invalid_argument);
  // Non-convergence: one iteration cannot reach 1e-10 from the start of 1 rad steps (past the
  // budget the solve goes on only while it contracts by 10 over 3 steps, and one step is not
  // 3), and no iteration count reaches a tolerance below what double precision resolves.
  const auto hard = random_walk(10, 1.0, 8);
  rcubic::SplineOptions one;
  one.max_iterations = 1;
  one.globalise = false;
  try {
    CubicSpline(hard, nat, nat, one);
    FAIL("no exception");
  } catch (const rcubic::convergence_error& e) {
    CHECK(e.iterations() == 1);
    CHECK(e.residual() > 1e-10);
    CHECK_THAT(e.what(), Catch::Contains("iteration limit"));
  }
  // globalise = false leaves out the globalisers even when the direct solve fails before
  // spending its budget (here its Newton system turns singular on a 424 s interval after two
  // steps): the error is the direct solve's, not the continuation's. (Found by the fuzzer,
  // which bounds its work so: the globalisers took 12-26 s there.)
  {
    const std::vector<std::array<double, 4>> qs{{1, 0, 0, 0}, {0, 0, 1, 0}, {-0.5, 0.5, 0.5, -0.5}};
    const auto long_gap = rcubic::keyframes_from_quaternions(std::vector<double>{0, 1, 425}, qs);
    rcubic::SplineOptions eight;
    eight.max_iterations = 8;
    eight.globalise = false;
    try {
      CubicSpline(long_gap, EndCondition::clamped(V3{0.4, -0.2, 0.1}),
                  EndCondition::clamped(V3{0, 0, 0.3}), eight);
      FAIL("no exception");
    } catch (const rcubic::convergence_error& e) {
      CHECK(e.iterations() < 8);
      CHECK_THAT(e.what(), Catch::StartsWith("CubicSpline: Newton's method stopped after"));
      CHECK_THAT(e.what(), !Catch::Contains("continued"));
    }
  }
  rcubic::SplineOptions tiny;
  tiny.residual_tolerance = 1e-300;
  try {
    CubicSpline(hard, nat, nat, tiny);
    FAIL("no exception");
  } catch (const rcubic::convergence_error& e) {
    CHECK(e.residual() > 1e-300);
    CHECK(e.residual() < 1e-12);  // it got as far as double precision allows
  }
  // Evaluation outside [t_0, t_n] is not extrapolated.
  const CubicSpline s(keys, nat, nat);
  CHECK_THROWS_AS(s.evaluate(-1e-9), rcubic::invalid_argument);
  CHECK_THROWS_AS(s.evaluate(5.0 + 1e-9), rcubic::invalid_argument);
  CHECK_THAT(message([&] { (void)s.evaluate(std::nan("")); }),
             Catch::Contains("t = nan is not a finite time"));
  // Extrapolation takes no time that is not finite either, and says so, not "no extrapolation".
  for (const double t_bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::string m =
        message([&] { (void)s.evaluate(t_bad, rcubic::Extrapolation::continue_cubic); });
    CHECK_THAT(m, Catch::Contains("is not a finite time"));
    CHECK_THAT(m, !Catch::Contains("no extrapolation"));
  }
  CHECK_NOTHROW(s.evaluate(0.0));
  CHECK_NOTHROW(s.evaluate(5.0));
}

TEST_CASE("time units do not matter: milliseconds give the same curve", "[spline][scaling]") {
  const auto keys = random_walk(10, 0.6, 12);
  auto ms = keys;
  for (auto& k : ms)
    k.t *= 1e-3;
  const V3 w0{0.2, 0.0, -0.1};
  const CubicSpline s(keys, EndCondition::clamped(w0), EndCondition::natural());
  const CubicSpline m(ms, EndCondition::clamped(1e3 * w0), EndCondition::natural());
  double dx = 0, dv = 0;
  for (int j = 0; j <= 100; ++j) {
    const double t = 10.0 * j / 100;
    const auto p = s.evaluate(t), q = m.evaluate(1e-3 * t);
    dx = std::max(dx, dist(p.x, q.x));
    dv = std::max({dv, rcubic::norm(p.V - 1e-3 * q.V), rcubic::norm(p.dV - 1e-6 * q.dV)});
  }
  INFO("iterations " << s.iterations() << " and " << m.iterations() << "; max |x - x_ms| " << dx
                     << ", scaled V, V' " << dv);
  CHECK(dx <= 1e-10);
  CHECK(dv <= 1e-10);
  // t -> 1e-3 t: V' -> 1e6 V', dt -> 1e-3 dt, so J = int |V'|^2 dt -> 1e9 J.
  CHECK(std::abs(s.energy() - 1e-9 * m.energy()) <= 1e-10 * s.energy());
}

TEST_CASE("a spline can be evaluated from several threads at once", "[spline][threads]") {
  const auto keys = random_walk(30, 0.5, 21);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  std::vector<double> times;
  for (int j = 0; j <= 3000; ++j)
    times.push_back(30.0 * j / 3000);
  std::vector<V3> serial;
  for (double t : times)
    serial.push_back(s.evaluate(t).V);
  std::vector<std::vector<V3>> out(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < out.size(); ++k) {
    threads.emplace_back([&, k] {
      for (double t : times)
        out[k].push_back(s.evaluate(t).V);
    });
  }
  for (auto& th : threads)
    th.join();
  for (const auto& o : out)
    CHECK(o == serial);
}

TEST_CASE("1 rad random walks of 60 keyframes converge and the baseline is C^2",
          "[spline][large]") {
  const auto keys = random_walk(60, 1.0, 99);
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
  CHECK(s.residual() <= 1e-10);
  CHECK(s.iterations() <= 8);
  // The baseline is checked against its own definition: it interpolates, V and V' are
  // continuous at knots, natural ends, V = x^{-1} x' and V' = dV/dt (central differences).
  const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
  double interp = 0, jump = 0, fd = 0;
  for (std::size_t i = 0; i < keys.size(); ++i)
    interp = std::max(interp, dist(base.evaluate(keys[i].t).x, keys[i].R));
  const double d = 1e-6;
  for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
    const auto l = base.evaluate(keys[i].t - d), r = base.evaluate(keys[i].t + d);
    jump = std::max({jump, rcubic::norm(l.V - r.V), rcubic::norm(l.dV - r.dV)});
  }
  for (int j = 1; j < 600; ++j) {
    const double t = 0.1 * j + 0.037;
    const auto p = base.evaluate(t), pp = base.evaluate(t + d), pm = base.evaluate(t - d);
    const V3 V = (pm.x.inverse() * pp.x).log() / (2 * d);
    fd = std::max({fd, rcubic::norm(V - p.V), rcubic::norm((pp.V - pm.V) / (2 * d) - p.dV)});
  }
  const double ends =
      std::max(rcubic::norm(base.evaluate(0).dV), rcubic::norm(base.evaluate(60).dV));
  INFO("spline: " << s.iterations() << " iterations, residual " << s.residual()
                  << "; baseline: interpolation " << interp << ", jumps " << jump
                  << ", central differences " << fd << ", end V' " << ends);
  CHECK(interp <= 1e-12);
  CHECK(jump <= 1e-4);  // 2 d |V''|: V'' jumps, V and V' do not
  CHECK(fd <= 1e-6);
  CHECK(ends <= 1e-12);
}

TEST_CASE("CubicSpline of long double reproduces the double spline and converges to 1e-15",
          "[spline][long_double]") {
  using L = long double;
  const auto keys = random_walk(12, 0.5, 4242);
  std::vector<rcubic::BasicKeyframe<L>> keys_l;
  for (const Keyframe& k : keys)
    keys_l.push_back({static_cast<L>(k.t), SO3<L>::cast(k.R)});
  const auto nat_l = rcubic::BasicEndCondition<L>::natural();
  rcubic::SplineOptions tight_options;
  tight_options.residual_tolerance = 1e-15;
  // The double spline is accurate to its tolerance: 1e-13 here, so that it can be compared
  // at 1e-12 (at the default 1e-10 the two differ by up to about 1e-10).
  rcubic::SplineOptions double_options;
  double_options.residual_tolerance = 1e-13;
  const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural(), double_options);
  const CubicSpline sl(keys_l, nat_l, nat_l, tight_options);  // deduces CubicSpline<long double>
  static_assert(std::is_same_v<decltype(sl), const CubicSpline<L>>);
  double diff = 0;
  for (int j = 0; j <= 240; ++j) {
    const double t = 12.0 * j / 240;
    const auto p = s.evaluate(t);
    const auto q = sl.evaluate(static_cast<L>(t));
    const auto m = rcubic::Mat3<double>::cast(q.x.matrix());
    diff = std::max({diff, rcubic::frobenius_norm(p.x.matrix() - m),
                     rcubic::norm(p.V - rcubic::Vec3<double>::cast(q.V)),
                     rcubic::norm(p.dV - rcubic::Vec3<double>::cast(q.dV))});
  }
  INFO("long double: " << sl.iterations() << " iterations, residual "
                       << static_cast<double>(sl.residual()) << "; largest difference from double "
                       << diff);
  CHECK(sl.residual() <= 1e-15L);
  CHECK(diff <= 1e-12);
  CHECK(std::abs(static_cast<double>(sl.energy()) - s.energy()) <= 1e-12 * s.energy());

  // Exact case in long double: keyframes on one geodesic x(t) = R0 exp(t w) at irregular
  // times. The geodesic meets every condition (V = w constant, V' = 0), so it is the spline;
  // the long double spline must match it far below double precision.
  const rcubic::Vec3<L> w{0.7L, -0.4L, 0.25L};
  const SO3<L> R0 = SO3<L>::exp(rcubic::Vec3<L>{0.3L, 0.2L, -0.1L});
  std::vector<rcubic::BasicKeyframe<L>> geo;
  L t = 0;
  for (int i = 0; i <= 8; ++i) {
    geo.push_back({t, R0 * SO3<L>::exp(t * w)});
    t += static_cast<L>(0.3 + 0.25 * (i % 3));
  }
  const CubicSpline g(geo, nat_l, nat_l, tight_options);
  L worst = 0;
  for (int j = 0; j <= 100; ++j) {
    const L tj = geo.back().t * static_cast<L>(j) / 100;
    const auto p = g.evaluate(tj);
    worst =
        std::max({worst, rcubic::frobenius_norm(p.x.matrix() - (R0 * SO3<L>::exp(tj * w)).matrix()),
                  rcubic::norm(p.V - w), rcubic::norm(p.dV)});
  }
  INFO("geodesic in long double: worst error " << static_cast<double>(worst));
  CHECK(worst <= 1e-16L);
}

TEST_CASE("the reported residual is the true one: long double re-integrates the knot data",
          "[spline][long_double][residual]") {
  // The spline's knot data, integrated again in long double at its exact tolerance (4.9e-18),
  // give the scaled residuals (the rotation mismatch, V's mismatch times hbar, V''s times
  // hbar^2) far below double rounding (tests/support/exact_residual.hpp). The double exact
  // pass must agree with them to 2e-12 (2 % of the default tolerance; measured here: at most
  // 5.3e-14, and 3.6e-13 on the hardest sets of BM_spline_exact_residual), so that residual()
  // and the convergence test are the true ones. Before the exact pass measured truncation in the
  // residual's units (the V' error times the segment's h^2, not the step's), walk(1.0, 10, 1)'s
  // segment ends were off by 2.2e-11; BM_spline_exact_residual has the hard walks, where it was up
  // to 3.7e-10 and one reported 2.4e-11 for a true 2.7e-10, above the tolerance.
  const std::vector<std::pair<const char*, std::vector<Keyframe>>> sets{
      {"walk(1.0, 10, 1)", rcubic::test::irregular_walk(1.0, 10, 1)},
      {"walk(0.5, 1, 1)", rcubic::test::irregular_walk(0.5, 1, 1)},
      {"smooth(0.8, 1)", rcubic::test::smooth_irregular_motion(0.8, 1)}};
  // The check needs a long double wider than double (x87's 64-bit significand here).
  REQUIRE(std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits);
  for (const auto& [name, keys] : sets) {
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    const auto c = rcubic::test::check_exact_residual(s, keys);
    INFO(name << ": residual() " << c.reported << ", its exact pass " << c.double_pass
              << ", long double " << c.long_double
              << "; largest scaled difference of the segment ends " << c.discrepancy);
    REQUIRE(c.integrated);
    CHECK(c.reported == c.double_pass);  // residual() is the exact pass's
    CHECK(c.long_double <= 1e-10);
    CHECK(std::abs(c.reported - c.long_double) <= 2e-12);
    CHECK(c.discrepancy <= 2e-12);
  }
}

TEST_CASE("irregular keyframes up to 2.5 rad per interval with speed ratios up to 3 converge",
          "[spline][hard][cvode]") {
  // Rows of issue 10's table that the continuation solves on every seed; each result is
  // checked independently: CVODE from the knot data reaches the next keyframe with the next
  // knot's V and V', and the natural ends hold.
  for (const double amax : {1.5, 2.5}) {
    for (unsigned seed = 1; seed <= 8; seed += (amax > 2 ? 1 : 3)) {
      const auto keys = rcubic::test::irregular_walk(amax, 3, seed);
      const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
      double interp = 0, jump = 0;
      for (std::size_t i = 0; i < s.segments(); ++i) {
        const auto e = cvode_segment(s, i, 0).samples.back();
        interp = std::max(interp, dist(e.x, keys[i + 1].R));
        const double hs = keys[i + 1].t - keys[i].t;
        if (i + 1 < s.segments()) {
          const auto next = s.segment_data(i + 1);
          jump = std::max({jump, rcubic::norm(e.V - next.V0()) * hs,
                           rcubic::norm(e.dV - next.dV0()) * hs * hs});
        } else {
          jump = std::max(jump, rcubic::norm(e.dV) * hs * hs);
        }
      }
      const double h0 = keys[1].t - keys[0].t;
      const double start = rcubic::norm(s.segment_data(0).dV0()) * h0 * h0;
      INFO(amax << " rad, seed " << seed << ": " << s.iterations() << " steps, residual "
                << s.residual() << "; CVODE keyframe error " << interp
                << ", scaled V/V' jumps and end V' " << jump << ", start V' " << start);
      CHECK(s.residual() <= 1e-10);
      CHECK(interp <= 1e-8);
      CHECK(jump <= 1e-8);
      CHECK(start <= 1e-10);
    }
  }
}

TEST_CASE("an unsolvable keyframe set throws convergence_error naming the blocking segment",
          "[spline][hard][convergence_error]") {
  // 0.2-2.5 rad with speed ratios up to 30, seed 8: neither the continuation in the angles
  // nor the energy descent reaches a spline (docs/architecture.md, "where the solver still
  // fails"). The continuation's step collapses without a fold there (its solutions change at
  // about the rate they did at the start), so the message names where they change fastest
  // without calling that segment the cause (include/rcubic/spline/README.md, "Budgets").
  const auto keys = rcubic::test::irregular_walk(2.5, 30, 8);
  try {
    const CubicSpline s(keys, EndCondition::natural(), EndCondition::natural());
    FAIL("expected convergence_error, got a spline with residual " << s.residual());
  } catch (const rcubic::convergence_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("CubicSpline: no spline found") == 0);
    CHECK(what.find("segment ") != std::string::npos);
    CHECK(what.find("no fold, so no one segment blocks it") != std::string::npos);
    CHECK(what.find("] blocks it") == std::string::npos);
    CHECK(what.find("respace the times") != std::string::npos);
    CHECK(e.residual() > 1e-10);
  }
}

namespace {

/// The issue-20 keyframe sets at time scale c: the 4-keyframe set (times 0, 0.2, 0.9, 2.7 through
/// the identity and the xyz Euler rotations below), its closed loop (back to the identity at
/// 3.4), and the 3-keyframe geodesic (0, 0.4, 0.8 rad about x); clamped ends get
/// w0 = (0.3, -0.2, 0.5)/c and w1 = (0, 0.4, -0.1)/c.
struct TimeUnitCase {
  const char* name;
  std::vector<double> t;
  std::vector<SO3<double>> R;
  const char* ends;  // "natural", "clamped" or "periodic"

  [[nodiscard]] EndCondition start(double c) const {
    if (std::string(ends) == "periodic") return EndCondition::periodic();
    if (std::string(ends) == "clamped") return EndCondition::clamped(V3{0.3, -0.2, 0.5} / c);
    return EndCondition::natural();
  }
  [[nodiscard]] EndCondition end(double c) const {
    if (std::string(ends) == "periodic") return EndCondition::periodic();
    if (std::string(ends) == "clamped") return EndCondition::clamped(V3{0, 0.4, -0.1} / c);
    return EndCondition::natural();
  }
  [[nodiscard]] std::vector<Keyframe> keys(double c, double t0 = 0) const {
    std::vector<Keyframe> k;
    for (std::size_t i = 0; i < t.size(); ++i)
      k.push_back(Keyframe{t0 + t[i] * c, R[i]});
    return k;
  }
  [[nodiscard]] CubicSpline<> spline(double c, double t0 = 0) const {
    return CubicSpline<>(keys(c, t0), start(c), end(c));
  }
};

SO3<double> xyz_euler(double a, double b, double c) {
  return SO3<double>::exp(V3{a, 0, 0}) * SO3<double>::exp(V3{0, b, 0}) *
         SO3<double>::exp(V3{0, 0, c});
}

std::vector<TimeUnitCase> time_unit_cases() {
  const std::vector<SO3<double>> four{SO3<double>(), xyz_euler(0.9, 0.1, 0.2),
                                      xyz_euler(0.2, 1.1, 0.5), xyz_euler(-0.4, 0.3, 1.4)};
  std::vector<SO3<double>> loop = four;
  loop.push_back(SO3<double>());
  const std::vector<SO3<double>> geodesic{SO3<double>(), SO3<double>::exp(V3{0.4, 0, 0}),
                                          SO3<double>::exp(V3{0.8, 0, 0})};
  std::vector<TimeUnitCase> cases;
  for (const char* ends : {"natural", "clamped"}) {
    cases.push_back({"4 keyframes", {0, 0.2, 0.9, 2.7}, four, ends});
    cases.push_back({"geodesic", {0, 0.4, 0.8}, geodesic, ends});
  }
  cases.push_back({"4 keyframes, closed", {0, 0.2, 0.9, 2.7, 3.4}, loop, "periodic"});
  cases.push_back({"geodesic, closed",
                   {0, 0.4, 0.8, 1.6},
                   {geodesic[0], geodesic[1], geodesic[2], SO3<double>()},
                   "periodic"});
  return cases;
}

/// The largest difference of `s` (time scale c) from `ref` (c = 1) at 33 corresponding
/// times: the attitude (rad), and V c, V' c^2, V'' c^3 relative to ref's largest |V|, |V'|,
/// |V''|; and J c^3 relative to J (or, for a J of rounding size, to the size of J a rate of
/// the keyframe angles would have, (angle / duration)^2 / duration).
struct UnitDifference {
  double attitude = 0, V = 0, dV = 0, ddV = 0, J = 0;
};

UnitDifference unit_difference(const CubicSpline<>& ref, const CubicSpline<>& s, double c) {
  UnitDifference d;
  double V = 0, dV = 0, ddV = 0;
  const double t0 = ref.times().front(), tn = ref.times().back();
  for (int j = 0; j <= 32; ++j) {
    const double u = t0 + (tn - t0) * j / 32;
    const auto a = ref.evaluate(u);
    const auto b = s.evaluate(j == 32 ? s.times().back() : s.times().front() + (u - t0) * c);
    d.attitude = std::max(d.attitude, rcubic::norm((a.x.inverse() * b.x).log()));
    d.V = std::max(d.V, rcubic::norm(b.V * c - a.V));
    d.dV = std::max(d.dV, rcubic::norm(b.dV * (c * c) - a.dV));
    d.ddV = std::max(d.ddV, rcubic::norm(b.ddV * (c * c * c) - a.ddV));
    V = std::max(V, rcubic::norm(a.V));
    dV = std::max(dV, rcubic::norm(a.dV));
    ddV = std::max(ddV, rcubic::norm(a.ddV));
  }
  d.V /= V;
  d.dV /= std::max(dV, V / (tn - t0));
  d.ddV /= std::max(ddV, V / ((tn - t0) * (tn - t0)));
  const double J_scale = std::max(ref.energy(), V * V / (tn - t0));
  d.J = std::abs(s.energy() * (c * c * c) - ref.energy()) / J_scale;
  return d;
}

}  // namespace

TEST_CASE("the same spline in any time unit: c = 1e-100 to 1e100, every end condition",
          "[spline][time_unit]") {
  // A Riemannian cubic spline is invariant under t -> c t (V/c, V'/c^2, V''/c^3, J/c^3). The
  // solver works in tau = (t - t_0) / T, T the power of two nearest the mean interval
  // (spline/detail/time_scale.hpp), so that every tolerance is relative: the spline at c must
  // be the one at c = 1 to rounding, with the same Newton steps. (Solved in the keyframes'
  // units, the 4-keyframe set was 2.7e-9 rad off at 1e9, 6.7e-3 at 1e50 with natural ends,
  // 0.16 rad with clamped ends at 1e50, and failed at c <= 1e-9 and c >= 1e90 blaming a
  // segment.) From 1e-100 to 1e100 V'' / c^3 and J / c^3 are representable in double.
  std::vector<int> exponents{-10, -9, 9, 20, 50, 90};
  for (int k = -100; k <= 100; k += 10)
    exponents.push_back(k);
  for (const TimeUnitCase& tc : time_unit_cases()) {
    const CubicSpline<> ref = tc.spline(1);
    for (const int k : exponents) {
      const double c = std::pow(10.0, k);
      INFO(tc.name << ", " << tc.ends << " ends, c = 1e" << k);
      const CubicSpline<> s = tc.spline(c);
      const UnitDifference d = unit_difference(ref, s, c);
      INFO("attitude " << d.attitude << " rad, V " << d.V << ", V' " << d.dV << ", V'' " << d.ddV
                       << ", J " << d.J);
      CHECK(d.attitude <= 1e-12);
      CHECK(d.V <= 1e-10);
      CHECK(d.dV <= 1e-10);
      CHECK(d.ddV <= 1e-10);
      CHECK(d.J <= 1e-10);
      CHECK(s.iterations() == ref.iterations());
      CHECK(s.residual() <= 1e-10);
    }
  }
}

TEST_CASE("time units beyond what double represents are rejected, not blamed on a segment",
          "[spline][time_unit][errors]") {
  // At c = 1e-150 V'' / c^3 and J / c^3 (about 1e450) are not representable: an
  // invalid_argument saying so, not a convergence_error naming a segment. At c = 1e150 they
  // underflow, and the attitude is still the c = 1 spline's.
  for (const TimeUnitCase& tc : time_unit_cases()) {
    INFO(tc.name << ", " << tc.ends << " ends");
    try {
      (void)tc.spline(1e-150);
      FAIL("no exception");
    } catch (const rcubic::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains("not representable"));
    }
    const CubicSpline<> ref = tc.spline(1);
    const CubicSpline<> s = tc.spline(1e150);
    CHECK(unit_difference(ref, s, 1e150).attitude <= 1e-12);
    CHECK(s.iterations() == ref.iterations());
  }
}

TEST_CASE("time offsets: keyframes at Unix time stamps give the spline at t_0 = 0",
          "[spline][time_unit]") {
  // Times 1.7e9 + (0, 0.25, 0.875, 2.75) s are exact in double, so t - t_0 is too, and the
  // solver's problem is the one at t_0 = 0: the same spline, evaluated at the same offsets.
  TimeUnitCase tc = time_unit_cases()[0];
  tc.t = {0, 0.25, 0.875, 2.75};
  for (const char* ends : {"natural", "clamped"}) {
    tc.ends = ends;
    const CubicSpline<> ref = tc.spline(1), s = tc.spline(1, 1.7e9);
    INFO(ends);
    for (int j = 0; j <= 22; ++j) {
      const double u = 0.125 * j;
      const auto a = ref.evaluate(u), b = s.evaluate(1.7e9 + u);
      CHECK(rcubic::norm((a.x.inverse() * b.x).log()) <= 1e-12);
      CHECK(rcubic::norm(a.V - b.V) <= 1e-10 * rcubic::norm(a.V));
      CHECK(b.t == 1.7e9 + u);
    }
    CHECK(s.iterations() == ref.iterations());
    CHECK(std::abs(s.energy() - ref.energy()) <= 1e-10 * ref.energy());
    // The end slack is physical: 4 epsilon |t_n| past t_n is clamped to t_n.
    const double tn = s.times().back();
    CHECK(s.evaluate(std::nextafter(tn, 2 * tn)).t == tn);
  }
}

TEST_CASE(
    "a spline reported converged is right in any time unit: long double re-integrates "
    "its knot data in the keyframes' units",
    "[spline][time_unit][long_double][residual]") {
  // The knot data segment_data() returns (physical units), integrated again in long double on
  // the keyframe times themselves (not the solver's tau), must meet every condition to the
  // solver's tolerance: the rotation mismatches, V's and V''s times the knot's time scale, the
  // end conditions and the wrap. (Long double, because its exponent range holds the powers of
  // the step length these units take: in double, s^40 underflows at s = 2e-10. Solved in the
  // keyframes' units, the 4-keyframe set with clamped ends at c = 1e9 was reported converged
  // while 4e-6 rad away from the spline at c = 1.)
  REQUIRE(std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits);
  for (const TimeUnitCase& tc : time_unit_cases()) {
    if (std::string(tc.name).find("4 keyframes") == std::string::npos) continue;
    for (const double c : {1e-9, 1.0, 1e9}) {
      const CubicSpline<> s = tc.spline(c);
      std::vector<long double> hbar;
      const auto pass = rcubic::test::exact_pass<long double>(s, tc.keys(c), hbar,
                                                              rcubic::test::PassTime::physical);
      const auto true_residual = static_cast<double>(pass.max_residual);
      INFO(tc.name << ", " << tc.ends << " ends, c = " << c << ": residual() " << s.residual()
                   << ", long double in the keyframes' units " << true_residual);
      REQUIRE(pass.ok);
      CHECK(true_residual <= 1e-10);
      CHECK(std::abs(s.residual() - true_residual) <= 2e-12);
    }
  }
}
