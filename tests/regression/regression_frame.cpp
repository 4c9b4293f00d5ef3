// Regressions of the frame S(X1, X2) of Definition 3 (rcubic/frame.hpp), found by
// tests/fuzz/fuzz_approx ("x(t) is not a rotation", ||x^T x - I||_F = 2.1e-12).
#include <catch2/catch.hpp>

#include <limits>
#include <rcubic/frame.hpp>

#include "support/random.hpp"

// try_frame accepts X2 whose part orthogonal to X1 is down to sqrt(eps) |X2|. One Gram-Schmidt
// pass N = X2 - <X2, W3> W3 leaves an error of about eps |X2| in N, so <W1, W3> was up to
// eps |X2| / |N| ~ sqrt(eps): S was orthonormal only to 6e-8 in double (2.7e8 eps), and so was
// NearlyGeodesic::x(t), against the SO3 invariant (orthonormal to a few ulps). A second pass
// ("twice is enough") restores orthogonality to rounding.
TEMPLATE_TEST_CASE(
    "regression: the frame S is orthonormal to rounding when X2 is nearly parallel to X1",
    "[regression][frame]", float, double, long double) {
  using S = TestType;
  constexpr S eps = std::numeric_limits<S>::epsilon();
  rcubic::test::Random rng(20260613);
  S worst = 0;
  int frames = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto X1 = rng.vec<S>(1.0);
    const auto p = rng.vec<S>(1.0);
    // Just above the acceptance threshold sqrt(eps) |X2|, where the loss was largest.
    const S rel = S(rng.uniform(1.0, 8.0)) * rcubic::frame_tolerance<S>();
    const auto X2 = S(rng.uniform(-3.0, 3.0)) * X1 + rel * rcubic::norm(X1) * p;
    const auto f = rcubic::try_frame(X1, X2);
    if (!f) continue;
    ++frames;
    worst = std::max(worst, rcubic::SO3<S>::orthonormality_error(f->matrix()));
  }
  CHECK(frames > 1000);
  CHECK(worst <= 8 * eps);
}

// fuzz_approx: x(t0) with ||x^T x - I||_F = 0.03 for data of size 1e-76, where V^2''' ~ 1e-161:
// |X2|^2 was subnormal, so W1 = N / |N| was not a unit vector. S depends only on the
// directions of X1 and X2, which are now scaled to max-norm 1 when their squares would leave
// the normal range (and left alone otherwise).
TEMPLATE_TEST_CASE("regression: the frame S is orthonormal for tiny and huge X1 and X2",
                   "[regression][frame]", float, double, long double) {
  using S = TestType;
  constexpr S eps = std::numeric_limits<S>::epsilon();
  const rcubic::Vec3<S> a{S(0.3), S(-1.2), S(0.7)}, b{S(1.1), S(0.4), S(-0.2)};
  const auto reference = rcubic::try_frame(a, b);
  REQUIRE(reference);
  const S tiny = std::numeric_limits<S>::min() * S(16);  // normal, but its square underflows
  const S huge = std::numeric_limits<S>::max() / S(8);
  for (S s1 : {tiny, S(1), huge}) {
    for (S s2 : {tiny, S(1), huge}) {
      CAPTURE(s1, s2);
      const auto f = rcubic::try_frame(s1 * a, s2 * b);
      REQUIRE(f);
      CHECK(rcubic::SO3<S>::orthonormality_error(f->matrix()) <= 8 * eps);
      CHECK(rcubic::frobenius_norm(f->matrix() - reference->matrix()) <= 64 * eps);
      // |X1| and the part of X2 orthogonal to it scale with the arguments.
      CHECK(f->x1_norm / s1 == Approx(reference->x1_norm).epsilon(64 * eps));
      CHECK(f->n / s2 == Approx(reference->n).epsilon(64 * eps));
    }
  }
}
