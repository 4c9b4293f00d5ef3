// approx/detail/phi_functions.hpp against an independent long-double quadrature, on both sides of
// the series switch u = 2, for float, double and long double.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/approx/detail/phi_functions.hpp>

namespace {

/// Phi_k(tau) = int_0^tau (tau - s)^{k-1}/(k-1)! e^{-i d s} ds by composite 10-point
/// Gauss-Legendre in long double (k >= 1), independent of the recurrences under test.
std::pair<long double, long double> phi_by_quadrature(int k, long double tau, long double d) {
  static const long double x[5] = {
      0.148874338981631210884826001129719985L, 0.433395394129247190799265943165784162L,
      0.679409568299024406234327365114873576L, 0.865063366688984510732096688423493049L,
      0.973906528517171720077964012084452053L};
  static const long double w[5] = {
      0.295524224714752870173892994651338329L, 0.269266719309996355091226921569469353L,
      0.219086362515982043995534934228163192L, 0.149451349150580593145776339657697332L,
      0.066671344308688137593568809893331793L};
  long double fact = 1;
  for (int m = 2; m < k; ++m)
    fact *= m;
  const int panels = 8 + static_cast<int>(std::abs(d * tau));
  const long double h = tau / panels;
  long double re = 0, im = 0;
  for (int p = 0; p < panels; ++p) {
    const long double mid = (p + 0.5L) * h;
    for (int j = 0; j < 10; ++j) {
      const long double s = mid + (j < 5 ? -1 : 1) * x[j % 5] * h / 2;
      const long double weight = w[j % 5] * h / 2 * std::pow(tau - s, k - 1) / fact;
      re += weight * std::cos(d * s);
      im -= weight * std::sin(d * s);
    }
  }
  return {re, im};
}

}  // namespace

TEMPLATE_TEST_CASE("Phi_k on both sides of the series switch", "[phi][series]", float, double,
                   long double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  const S sw = rcubic::detail::kPhiSeriesSwitch<S>;
  for (double d : {1e-6, 0.37, 1.0, 25.0, 1e3}) {
    for (double u : {1e-9, 1e-3, 0.5, 1.0, 1.9, 1.999, 2.001, 2.1, 3.0, 6.2831853, 10.0, 40.0}) {
      const S tau = static_cast<S>(u / d);
      const auto t = rcubic::detail::phi_table<S>(tau, static_cast<S>(d));
      INFO("d = " << d << ", u = " << u << " ("
                  << (u < static_cast<double>(sw) ? "series" : "forward") << ")");
      // Phi_0 = e^{-iu} exactly.
      CHECK(std::abs(static_cast<long double>(t.P[0].re) -
                     std::cos(static_cast<long double>(d * tau))) <= 4 * eps * (1 + u));
      long double prev_mag = 1;  // |Phi_0|
      for (int k = 1; k <= rcubic::detail::kPhiMax; ++k) {
        const auto [re, im] =
            phi_by_quadrature(k, static_cast<long double>(tau), static_cast<long double>(d));
        const long double mag = std::hypot(re, im);
        const long double err = std::hypot(t.P[k].re - re, t.P[k].im - im);
        // Conditioning: u = d tau is rounded to S, and u dPhi_k/du = tau Phi_{k-1}, so the
        // attainable accuracy is eps (|Phi_k| + tau |Phi_{k-1}|) (this matters where Phi_1
        // vanishes, u = 2 pi n). The long-double quadrature carries ~4 eps_L (1 + u) itself.
        const long double scale = mag + std::abs(static_cast<long double>(tau)) * prev_mag;
        const long double tol =
            16 * (eps + 4 * std::numeric_limits<long double>::epsilon() * (1 + u));
        prev_mag = mag;
        if (std::pow(std::abs(static_cast<long double>(tau)), k) <
            1e6L * std::numeric_limits<S>::min()) {
          continue;  // Phi_k underflows in S
        }
        INFO("k = " << k << ": |Phi_k| = " << static_cast<double>(mag) << ", error / scale "
                    << static_cast<double>(err / scale));
        CHECK(err <= tol * scale);
      }
    }
  }
}

TEST_CASE("Phi_k at tau = 0 and negative tau", "[phi]") {
  const auto zero = rcubic::detail::phi_table(0.0, 1.3);
  CHECK(zero.P[0].re == 1.0);
  for (int k = 1; k <= rcubic::detail::kPhiMax; ++k) {
    CHECK(zero.P[k].re == 0.0);
    CHECK(zero.P[k].im == 0.0);
  }
  // Phi_k(-tau) for d: the integral runs backward; compare with the quadrature.
  for (double tau : {-0.4, -3.0}) {
    const auto t = rcubic::detail::phi_table(tau, 1.3);
    for (int k = 1; k <= rcubic::detail::kPhiMax; ++k) {
      const auto [re, im] = phi_by_quadrature(k, tau, 1.3L);
      CHECK(std::hypot(t.P[k].re - re, t.P[k].im - im) <= 1e-14 * std::hypot(re, im));
    }
  }
}

TEST_CASE("the lane mode of the Phi table equals the scalar mode on both sides of the switch",
          "[phi][batch]") {
  // PhiMode::lanes computes both branches and selects; it must pick the branch the scalar mode
  // takes, including at |u| = 2 exactly and for negative u, and agree to rounding (the same
  // formulas; only FMA contraction in a -march=native build may differ).
  const double d = 1.3;
  for (double u : {0.0, 1e-8, 0.5, 1.999999, 2.0, 2.000001, 7.5, 40.0, -1.5, -2.0, -9.0}) {
    const double tau = u / d;
    const auto s = rcubic::detail::phi_table(tau, d);
    const auto l = rcubic::detail::phi_table<double, rcubic::detail::PhiMode::lanes>(tau, d);
    for (int k = 0; k <= rcubic::detail::kPhiMax; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const double scale = std::hypot(s.P[uk].re, s.P[uk].im);
      INFO("u = " << u << " k = " << k);
      CHECK(std::hypot(l.P[uk].re - s.P[uk].re, l.P[uk].im - s.P[uk].im) <= 4e-16 * scale);
    }
  }
}
