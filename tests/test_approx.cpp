// Theorems 2 and 3: the closed forms against the ODEs that define them, the paper's printed
// parameters and formulas (eqs. 11-15), degenerate input, and the scalar types.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/approx.hpp>
#include <vector>

#include "support/perturbation_taylor.hpp"
#include "support/random.hpp"

using rcubic::LieQuadratic;
using rcubic::NearlyGeodesic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;
using VL = rcubic::Vec3<long double>;

namespace {

struct Case {
  const char* name;
  double t0;
  V3 D, V, dV, ddV;
  std::vector<double> taus;  // where to compare, tau = t - t0
};

/// Data sets spanning small and large u = d tau on both sides of the Phi series switch (u = 2),
/// d from 1e-6 to 1e3, D on and off the axes, t0 = 0 and t0 != 0.
std::vector<Case> cases() {
  const double delta = 0.05;
  std::vector<Case> c;
  c.push_back({"Example 10",
               0.0,
               V3{1, 0, 0},
               V3{1, delta, 0},
               V3{0, 0, delta / 2},
               V3{delta / 4, delta / 4, delta / 4},
               {1e-3, 0.5, 1.999, 2.001, 3, 7, 10}});
  c.push_back({"Example 9",
               0.0,
               V3{1, 0, 0},
               V3{1.005, 0.006, -0.01},
               V3{-0.005, -0.00449, 0},
               V3{0.001, -0.005, 0.005},
               {0.3, 1.9, 2.1, 5, 12, 25}});
  const V3 Dob = 1.7 * V3{0.3, -0.8, 0.5};
  c.push_back({"oblique",
               0.7,
               Dob,
               Dob + V3{0.04, -0.03, 0.05},
               V3{0.02, 0.01, -0.03},
               V3{-0.01, 0.02, 0.015},
               {0.05, 1.0, 1.17, 1.2, 2.5, 6}});
  // Tiny d: u stays far below the switch; the data scale like d^k (a nearly geodesic cubic).
  const double ds = 1e-6;
  c.push_back({"d = 1e-6",
               -2.0,
               V3{0, 0, ds},
               V3{0.01 * ds, 0.02 * ds, ds},
               V3{0.03 * ds * ds, -0.01 * ds * ds, 0.02 * ds * ds},
               V3{0.02 * ds * ds * ds, 0.01 * ds * ds * ds, -0.03 * ds * ds * ds},
               {1, 100, 1e4}});
  // Large d: u = d tau crosses the switch at tau = 2e-3.
  const double dl = 1e3;
  c.push_back({"d = 1e3",
               3.0,
               V3{dl, 0, 0} * 0.6 + V3{0, dl, 0} * 0.8,
               V3{0.6 * dl + 0.02 * dl, 0.8 * dl, 0.03 * dl},
               V3{0.01 * dl * dl, -0.02 * dl * dl, 0.015 * dl * dl},
               V3{0.02 * dl * dl * dl, 0.01 * dl * dl * dl, -0.01 * dl * dl * dl},
               {1e-4, 1.99e-3, 2.01e-3, 5e-3, 1e-2}});
  return c;
}

VL to_l(const V3& v) {
  return VL::cast(v);
}

double rel_err(const V3& got, const VL& ref, long double scale) {
  return static_cast<double>(rcubic::norm(VL::cast(got) - ref) / scale);
}

}  // namespace

TEST_CASE("Y1 and Y2 solve the ODEs that define them (eq. 5 and eq. 4 with n = 2)",
          "[approx][ode]") {
  // Reference: an independent long-double Taylor-series solution of the defining ODEs.
  // Errors are relative to the size of each derivative over the case. The Phi form loses
  // about u = d tau digits' worth of cancellation for large u (docs/approximants.md), so the
  // bound is 64 eps (1 + u): a statement about floating-point noise, not about the formula.
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Case& c : cases()) {
    const LieQuadratic<double> lq(c.t0, c.V, c.dV, c.ddV);
    const NearlyGeodesic<double> ng(lq, SO3<double>(), c.D);
    const rcubic::test::PerturbationTaylor ref(to_l(c.D), to_l(c.V - c.D), to_l(c.dV), to_l(c.ddV));
    std::array<long double, 4> scale1{}, scale2{};
    std::vector<rcubic::test::PerturbationDerivatives> refs;
    std::vector<double> ts;
    for (double tau : c.taus) {
      // The reference gets the tau that t - t0 really is in double, not the decimal tau.
      ts.push_back(c.t0 + tau);
      refs.push_back(ref.at(static_cast<long double>(ts.back()) - c.t0));
      for (std::size_t k = 0; k < 4; ++k) {
        scale1[k] = std::max(scale1[k], rcubic::norm(refs.back().Y1[k]));
        scale2[k] = std::max(scale2[k], rcubic::norm(refs.back().Y2[k]));
      }
    }
    double worst1 = 0, worst2 = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const auto y1 = ng.Y1_jet(ts[i]);
      const auto y2 = ng.Y2_jet(ts[i]);
      const double noise = 64 * eps * (1 + ng.d() * std::abs(ts[i] - c.t0));
      for (int k = 0; k < 4; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const double e1 = rel_err(y1[k], refs[i].Y1[uk], scale1[uk]);
        const double e2 = rel_err(y2[k], refs[i].Y2[uk], scale2[uk]);
        worst1 = std::max(worst1, e1);
        worst2 = std::max(worst2, e2);
        INFO(c.name << " tau = " << c.taus[i] << " order " << k << ": relative error of Y1 " << e1
                    << ", of Y2 " << e2 << " (bound " << noise << ")");
        CHECK(e1 <= noise);
        CHECK(e2 <= noise);
      }
    }
    UNSCOPED_INFO(c.name << ": max relative error of Y1 (orders 0-3) = " << worst1
                         << ", of Y2 = " << worst2);
  }
}

TEST_CASE("V^2 and V^1 carry the initial data exactly", "[approx]") {
  for (const Case& c : cases()) {
    const LieQuadratic<double> lq(c.t0, c.V, c.dV, c.ddV);
    const NearlyGeodesic<double> ng(lq, SO3<double>(), c.D);
    const auto v1 = ng.V1_jet(c.t0);
    const auto v2 = ng.V2_jet(c.t0);
    const double s = rcubic::norm(c.V);
    INFO(c.name);
    CHECK(rcubic::norm(v1[0] - c.V) <= 4e-16 * s);
    CHECK(rcubic::norm(v2[0] - c.V) <= 4e-16 * s);
    CHECK(rcubic::norm(v2[1] - c.dV) <= 4e-16 * rcubic::norm(c.dV));
    CHECK(rcubic::norm(v2[2] - c.ddV) <= 4e-16 * rcubic::norm(c.ddV));
    // V''' = V'' x V holds at t0 for the approximants too (Y2''' = 2 Y1'' x Y1 there).
    CHECK(rcubic::norm(v2[3] - rcubic::cross(c.ddV, c.V)) <= 1e-14 * rcubic::norm(c.ddV) * s);
  }
}

TEST_CASE("Example 10 reproduces the paper's Theorem 2 parameters", "[approx][paper]") {
  // With D = (1,0,0) and the data of eq. (17) per unit delta (docs/conventions.md): c0 = c1 = 0,
  // c2 = 1/8, a01 = 5/4, a02 = 1/4, a11 = a12 = 1/4, beta = sqrt(2)/4, gamma = 5 pi / 4.
  const LieQuadratic<double> lq(0.0, V3{1, 1, 0}, V3{0, 0, 0.5}, V3{0.25, 0.25, 0.25});
  const NearlyGeodesic<double> ng(lq, SO3<double>(), V3{1, 0, 0});
  CHECK(ng.d() == 1.0);
  CHECK(ng.F1() == V3{0, 1, 0});
  CHECK(ng.F2() == V3{0, 0, 1});
  CHECK(ng.c0() == 0.0);
  CHECK(ng.c1() == 0.0);
  CHECK(ng.c2() == 0.125);
  CHECK(rcubic::max_abs(ng.A0() - V3{0, 1.25, 0.25}) <= 1e-16);
  CHECK(rcubic::max_abs(ng.A1() - V3{0, 0.25, 0.25}) <= 1e-16);
  CHECK(ng.beta() == Approx(std::sqrt(2.0) / 4).epsilon(1e-15));
  CHECK(ng.gamma() == Approx(5 * M_PI / 4).epsilon(1e-15));
  CHECK(ng.rho() == Approx(-2 * 0.125 / (std::sqrt(2.0) / 4)).epsilon(1e-15));
  // Theorem 2's form D + q F0 + A0 + tau A1 + e~(tau) B, evaluated literally.
  for (double tau : {0.3, 1.0, 4.0}) {
    const double q = 0.125 * tau * tau;
    const V3 B = ng.B();
    const V3 eB = V3{0, std::cos(tau) * B[1] + std::sin(tau) * B[2],
                     -std::sin(tau) * B[1] + std::cos(tau) * B[2]};  // exp(-tau ad(e1)) B
    const V3 literal = V3{1, 0, 0} + q * V3{1, 0, 0} + ng.A0() + tau * ng.A1() + eB;
    CHECK(rcubic::norm(ng.V1(tau) - literal) <= 1e-15);
  }
}

TEST_CASE("the printed eqs. (11)-(15) agree with the closed form of Y2", "[approx][paper]") {
  // Literal evaluation of f2 = -2 <[A0, L0 B] + [A1, L1 B], F0> and
  // v2 = 2 q'' (M0 A0 + M1 A1 - M_B B) + 2 d^2 i~ I^2(I(q) e~)(B), in long double, with the
  // unevaluated I^2(I(q) e~)(B) = int_0^tau (tau - s) Q(s) e~(s) B ds by Gauss-Legendre
  // quadrature. At moderate u the 1/d^k cancellation of eqs. (11)-(15) costs little there.
  using L = long double;
  struct Cx {
    L re, im;
  };
  auto mul = [](Cx a, Cx b) { return Cx{a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; };
  auto add = [](Cx a, Cx b) { return Cx{a.re + b.re, a.im + b.im}; };
  auto scale = [](L s, Cx a) { return Cx{s * a.re, s * a.im}; };
  const Cx I{0, 1};
  for (const Case& c : cases()) {
    if (std::string(c.name).rfind("d = ", 0) == 0) continue;  // (11)-(15) cancel there
    const LieQuadratic<double> lq(c.t0, c.V, c.dV, c.ddV);
    const NearlyGeodesic<double> ng(lq, SO3<double>(), c.D);
    const L d = ng.d();
    auto perp = [&](const V3& v) {
      return Cx{static_cast<L>(rcubic::dot(v, ng.F1())), static_cast<L>(rcubic::dot(v, ng.F2()))};
    };
    const Cx a0 = perp(ng.A0()), a1 = perp(ng.A1()), b = perp(ng.B());
    const L c0 = ng.c0(), c1 = ng.c1(), c2 = ng.c2();
    for (double tau_in : c.taus) {
      // Eqs. (11)-(15) cancel like u^-4 as u -> 0 (the reason rcubic uses the Phi form): in
      // long double they are meaningful to 1e-11 only for u >= 0.1.
      if (d * tau_in < 0.1) continue;
      const double t = c.t0 + tau_in;
      const double tau_d = t - c.t0;
      const L tau = tau_d, u = d * tau;
      const Cx e{std::cos(u), -std::sin(u)};
      const Cx ie = mul(I, e);
      const Cx L0 = scale(1 / d, add(add(Cx{-u, 0}, Cx{0, u * u / 2 - 1}), ie));
      const Cx L1 =
          scale(1 / (d * d), add(add(Cx{u * u / 2 - 3, 2 * u}, scale(3, e)), scale(u, ie)));
      const Cx M0 = scale(1 / (d * d * d), add(Cx{u * u / 2 - 1, u}, e));
      const Cx M1 = scale(1 / (d * d * d * d), add(Cx{u * u * u / 6 - u, u * u / 2 - 1}, ie));
      const Cx MB = scale(1 / (d * d * d),
                          add(scale(2, add(e, Cx{-1, 0})), scale(u, mul(I, add(e, Cx{1, 0})))));
      // [a, b] for perpendicular a, b is Im(conj(a) b) F0.
      auto bracket_f0 = [](Cx x, Cx y) { return x.re * y.im - x.im * y.re; };
      const L f2 = -2 * (bracket_f0(a0, mul(L0, b)) + bracket_f0(a1, mul(L1, b)));
      // I^2(I(q) e~)(B): 20 panels of 10-point Gauss-Legendre.
      static const L xg[5] = {
          0.148874338981631210884826001129719985L, 0.433395394129247190799265943165784162L,
          0.679409568299024406234327365114873576L, 0.865063366688984510732096688423493049L,
          0.973906528517171720077964012084452053L};
      static const L wg[5] = {
          0.295524224714752870173892994651338329L, 0.269266719309996355091226921569469353L,
          0.219086362515982043995534934228163192L, 0.149451349150580593145776339657697332L,
          0.066671344308688137593568809893331793L};
      Cx integral{0, 0};
      const int panels = 20;
      const L h = tau / panels;
      for (int p = 0; p < panels; ++p) {
        const L mid = (p + 0.5L) * h;
        for (int k = 0; k < 10; ++k) {
          const L s = mid + (k < 5 ? -1 : 1) * xg[k % 5] * h / 2;
          const L Q = c0 * s + c1 * s * s / 2 + c2 * s * s * s / 3;
          const Cx es{std::cos(d * s), -std::sin(d * s)};
          integral = add(integral, scale(wg[k % 5] * h / 2 * (tau - s) * Q, es));
        }
      }
      integral = mul(integral, b);
      const Cx v2 = add(scale(4 * c2, add(add(mul(M0, a0), mul(M1, a1)), scale(-1, mul(MB, b)))),
                        scale(2 * d * d, mul(I, integral)));
      const V3 y2 = ng.Y2_jet(t)[0];
      const L scale_y2 = std::max(rcubic::norm(VL::cast(y2)), 1e-300L);
      const L err_f = std::abs(f2 - rcubic::dot(y2, ng.F0())) / scale_y2;
      const Cx got = perp(y2);
      const L err_v = std::hypot(v2.re - got.re, v2.im - got.im) / scale_y2;
      INFO(c.name << " tau = " << tau_d
                  << ": |f2 paper - ours| / |Y2| = " << static_cast<double>(err_f)
                  << ", |v2 paper - ours| / |Y2| = " << static_cast<double>(err_v));
      CHECK(err_f <= 1e-11);
      CHECK(err_v <= 1e-11);
    }
  }
}

TEST_CASE("degenerate and bad input get clear errors", "[approx][errors]") {
  const LieQuadratic<double> ex10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125});
  CHECK_THROWS_AS(NearlyGeodesic<double>(ex10, SO3<double>(), V3{0, 0, 0}),
                  rcubic::degenerate_input);
  CHECK_THROWS_AS(NearlyGeodesic<double>(ex10, SO3<double>(), V3{1e-200, 0, 0}),
                  rcubic::degenerate_input);
  CHECK_THROWS_AS(NearlyGeodesic<double>(ex10, SO3<double>(), V3{std::nan(""), 0, 0}),
                  rcubic::invalid_argument);
  const LieQuadratic<double> at_rest(0.0, V3{0, 0, 0}, V3{0, 0, 0.1}, V3{0.1, 0, 0});
  CHECK_THROWS_AS(NearlyGeodesic<double>(at_rest, SO3<double>()), rcubic::degenerate_input);

  const NearlyGeodesic<double> ng(ex10, SO3<double>(), V3{1, 0, 0});
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    CHECK_THROWS_AS(ng.V1(bad), rcubic::invalid_argument);
    CHECK_THROWS_AS(ng.V2_jet(bad), rcubic::invalid_argument);
    CHECK_THROWS_AS(ng.x(bad), rcubic::invalid_argument);
    CHECK_THROWS_AS(ng.phi(bad), rcubic::invalid_argument);
    CHECK_FALSE(ng.try_x(bad).has_value());
  }
  // So far from t0 that the polynomial terms overflow: an error, not inf or NaN.
  CHECK_THROWS_AS(ng.V2(1e100), rcubic::invalid_argument);

  // beta = 0 but not a reparameterised geodesic: V1, V2 exist, Theorem 4 does not.
  const LieQuadratic<double> no_beta(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0, 0});
  const NearlyGeodesic<double> nb(no_beta, SO3<double>(), V3{1, 0, 0});
  CHECK(nb.beta() == 0.0);
  CHECK_FALSE(nb.is_reparameterised_geodesic());
  CHECK(rcubic::isfinite(nb.V2(3.0)));
  CHECK_THROWS_AS(nb.x(1.0), rcubic::degenerate_input);
  CHECK_THROWS_AS(nb.phi(1.0), rcubic::degenerate_input);
  CHECK_THROWS_AS(nb.gamma(), rcubic::degenerate_input);
  CHECK_THROWS_AS(nb.rho(), rcubic::degenerate_input);
  CHECK_THROWS_AS(nb.x_angular_velocity(1.0), rcubic::degenerate_input);
  CHECK_FALSE(nb.try_x(1.0).has_value());
}

TEMPLATE_TEST_CASE("float and double agree with long double to their precision", "[approx][types]",
                   float, double) {
  using S = TestType;
  const double delta = 0.05;
  const auto make = [&](auto tag) {
    using T = decltype(tag);
    using VT = rcubic::Vec3<T>;
    const LieQuadratic<T> lq(T(0.7), VT{T(1.02), T(delta), T(0.01)},
                             VT{T(0.01), T(-0.02), T(delta / 2)},
                             VT{T(delta / 4), T(-delta / 5), T(delta / 3)});
    const SO3<T> x0 = SO3<T>::exp(VT{T(0.3), T(-0.2), T(0.9)});
    return NearlyGeodesic<T>(lq, x0, VT{T(1), T(0), T(0.1)});
  };
  const auto ng = make(S{});
  const auto ref = make(0.0L);
  const long double eps = std::numeric_limits<S>::epsilon();
  for (double t : {0.7, 0.9, 1.5, 2.69, 2.71, 4.0, 8.0}) {
    INFO("t = " << t);
    const auto v = ng.V2_jet(S(t));
    const auto vr = ref.V2_jet(static_cast<long double>(t));
    // The argument u = d (t - t0) is itself rounded to S, hence the factor (1 + u).
    const long double u = ref.d() * (t - 0.7);
    for (int k = 0; k < 4; ++k) {
      const long double s = std::max(rcubic::norm(vr[k]), 1e-30L);
      CHECK(static_cast<double>(rcubic::norm(VL::cast(v[k]) - vr[k]) / s) <=
            static_cast<double>(64 * eps * (1 + u)));
    }
    const auto x = ng.x(S(t)).matrix();
    const auto xr = ref.x(static_cast<long double>(t)).matrix();
    long double dx = 0;
    for (std::size_t i = 0; i < 9; ++i)
      dx = std::max(dx, std::abs(static_cast<long double>(x.m[i]) - xr.m[i]));
    CHECK(static_cast<double>(dx) <= static_cast<double>(256 * eps * (1 + u)));
  }
}

TEST_CASE("long double: Y1 and Y2 solve their ODEs to long-double rounding",
          "[approx][ode][types]") {
  // The same independent Taylor solver, against NearlyGeodesic<long double>: the bound is the
  // long-double version of the double test's 64 eps (1 + u).
  using L = long double;
  const L eps = std::numeric_limits<L>::epsilon();
  for (const Case& c : cases()) {
    const LieQuadratic<L> lq(c.t0, VL::cast(c.V), VL::cast(c.dV), VL::cast(c.ddV));
    const NearlyGeodesic<L> ng(lq, SO3<L>(), VL::cast(c.D));
    const rcubic::test::PerturbationTaylor ref(to_l(c.D), to_l(c.V - c.D), to_l(c.dV), to_l(c.ddV));
    for (double tau_d : c.taus) {
      const L tau = tau_d;
      const auto y1 = ng.Y1_jet(static_cast<L>(c.t0) + tau);
      const auto y2 = ng.Y2_jet(static_cast<L>(c.t0) + tau);
      // tau as the solver sees it: (t0 + tau) - t0 in long double
      const L tau_seen = (static_cast<L>(c.t0) + tau) - static_cast<L>(c.t0);
      const auto rs = ref.at(tau_seen);
      // plus the reference's own rounding, which grows with its number of Taylor steps
      // (d h <= 1/4, h <= 1/4): 40000 steps at d = 1e-6, tau = 1e4.
      const L steps = std::ceil(tau_seen / std::min(0.25L, 0.25L / ng.d()));
      const L noise = 256 * eps * (1 + ng.d() * std::abs(tau_seen)) + 4 * eps * steps;
      for (int k = 0; k < 4; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        const L s1 = std::max(rcubic::norm(rs.Y1[uk]), 1e-300L),
                s2 = std::max(rcubic::norm(rs.Y2[uk]), 1e-300L);
        const L e1 = rcubic::norm(y1[k] - rs.Y1[uk]) / s1,
                e2 = rcubic::norm(y2[k] - rs.Y2[uk]) / s2;
        INFO(c.name << " tau = " << tau_d << " order " << k << ": " << static_cast<double>(e1)
                    << ", " << static_cast<double>(e2) << " (bound " << static_cast<double>(noise)
                    << ")");
        CHECK(e1 <= noise);
        CHECK(e2 <= noise);
      }
    }
  }
}
