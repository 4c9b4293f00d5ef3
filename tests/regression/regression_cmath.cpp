// Regressions of the constant-evaluation kernels (rcubic/math/cmath.hpp) found by static
// analysis (clang-tidy, .clang-tidy).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/math/cmath.hpp>

// clang-tidy bugprone-branch-clone: the special-value branch of ce::sqrt was
// `return x == 0.0L ? x : x;`, so the constant-evaluated sqrt of a negative number returned the
// number itself (sqrt(-4) = -4) instead of NaN; a constexpr norm of a bad value could then pass
// as a real one.
TEST_CASE("regression: constexpr sqrt of a negative number is NaN", "[regression][cmath]") {
  constexpr long double minus_four = rcubic::detail::ce::sqrt(-4.0L);
  CHECK(std::isnan(minus_four));
  constexpr double via_dispatch = rcubic::detail::sqrt(-1.0);
  CHECK(std::isnan(via_dispatch));
  // The other special values and an ordinary one are unchanged.
  constexpr long double inf = std::numeric_limits<long double>::infinity();
  STATIC_REQUIRE(rcubic::detail::ce::sqrt(0.0L) == 0.0L);
  STATIC_REQUIRE(rcubic::detail::ce::sqrt(inf) == inf);
  STATIC_REQUIRE(rcubic::detail::ce::sqrt(4.0L) == 2.0L);
  CHECK(std::signbit(rcubic::detail::ce::sqrt(-0.0L)));
  constexpr long double nan =
      rcubic::detail::ce::sqrt(std::numeric_limits<long double>::quiet_NaN());
  CHECK(std::isnan(nan));
}
