// math/cmath.hpp: the constant-evaluated kernels must agree with the C library.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <rcubic/math/cmath.hpp>

namespace ce = rcubic::detail::ce;

// Evaluated by the compiler: a few exact or well-known values.
static_assert(rcubic::detail::sqrt(4.0) == 2.0);
static_assert(rcubic::detail::abs(rcubic::detail::sin(rcubic::detail::pi<double> / 6) - 0.5) <
              1e-15);
static_assert(rcubic::detail::abs(rcubic::detail::cos(rcubic::detail::pi<double> / 3) - 0.5) <
              1e-15);
static_assert(rcubic::detail::abs(rcubic::detail::atan2(1.0, 1.0) -
                                  rcubic::detail::pi<double> / 4) < 1e-15);
static_assert(rcubic::detail::isfinite(1.0) &&
              !rcubic::detail::isfinite(std::numeric_limits<double>::infinity()));

TEST_CASE("constant-evaluation sqrt matches std::sqrt", "[cmath]") {
  for (double x : {1e-300, 1e-30, 1e-8, 0.25, 0.5, 1.0, 2.0, 3.0, 10.0, 12345.678, 1e20, 1e300}) {
    const long double r = ce::sqrt(static_cast<long double>(x));
    CHECK(static_cast<double>(r) == Approx(std::sqrt(x)).epsilon(2e-16));
  }
  CHECK(ce::sqrt(0.0L) == 0.0L);
}

TEST_CASE("constant-evaluation sin and cos match the C library", "[cmath]") {
  // Includes both sides of every quadrant boundary of the pi/2 reduction.
  double worst = 0;
  for (int i = -4000; i <= 4000; ++i) {
    const double x = i * 0.0123456789;
    long double s = 0, c = 0;
    ce::sincos(static_cast<long double>(x), s, c);
    worst = std::max({worst, std::abs(static_cast<double>(s) - std::sin(x)),
                      std::abs(static_cast<double>(c) - std::cos(x))});
  }
  CHECK(worst < 4 * std::numeric_limits<double>::epsilon());
  for (double x : {1e3, 12345.6, 1e5 + 0.3, 9.87e5}) {
    long double s = 0, c = 0;
    ce::sincos(static_cast<long double>(x), s, c);
    CHECK(std::abs(static_cast<double>(s) - std::sin(x)) < 1e-13);
    CHECK(std::abs(static_cast<double>(c) - std::cos(x)) < 1e-13);
  }
}

TEST_CASE("constant-evaluation atan2 matches std::atan2 in every quadrant", "[cmath]") {
  double worst = 0;
  for (int i = 0; i < 720; ++i) {
    const double a = -3.14159 + i * (2 * 3.14159 / 719);
    for (double r : {1e-3, 1.0, 7.5}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(static_cast<double>(ce::atan2(y, x)) - std::atan2(y, x)));
    }
  }
  CHECK(worst < 4 * std::numeric_limits<double>::epsilon());
  CHECK(ce::atan2(0.0L, 0.0L) == 0.0L);
  CHECK(static_cast<double>(ce::atan2(0.0L, -1.0L)) == Approx(M_PI).epsilon(1e-16));
}

TEST_CASE("fast_sincos is within 1 ulp of long-double sin and cos", "[cmath][sincos]") {
  // Seeded LCG over several ranges, including both sides of every quadrant boundary and of
  // the fallback limit.
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  double worst_ulp = 0;
  for (double range : {1e-8, 0.7853981633974483, 3.0, 100.0, 1e4, 9.9e4, 1e7}) {
    for (int i = 0; i < 300000; ++i) {
      const double x = (2 * next() - 1) * range;
      double s = 0, c = 0;
      rcubic::detail::fast_sincos(x, s, c);
      const long double sl = std::sin(static_cast<long double>(x));
      const long double cl = std::cos(static_cast<long double>(x));
      // error in units of the ulp of the result (at least of the ulp of 2^-1022 scale)
      const double us = std::max(
          std::abs(std::nextafter(static_cast<double>(sl), 2.0) - static_cast<double>(sl)), 1e-300);
      const double uc = std::max(
          std::abs(std::nextafter(static_cast<double>(cl), 2.0) - static_cast<double>(cl)), 1e-300);
      worst_ulp = std::max({worst_ulp, static_cast<double>(std::abs(s - sl)) / us,
                            static_cast<double>(std::abs(c - cl)) / uc});
    }
  }
  INFO("worst error = " << worst_ulp << " ulp");
  CHECK(worst_ulp <= 1.0);
  for (double x : {0.0, -0.0, 1.5707963267948966, 3.141592653589793, -4.71238898038469}) {
    double s = 0, c = 0;
    rcubic::detail::fast_sincos(x, s, c);
    CHECK(std::abs(s - std::sin(x)) <= 2.3e-16);
    CHECK(std::abs(c - std::cos(x)) <= 2.3e-16);
  }
  double s = 0, c = 0;
  rcubic::detail::fast_sincos(std::numeric_limits<double>::quiet_NaN(), s, c);
  CHECK(std::isnan(s));
}
