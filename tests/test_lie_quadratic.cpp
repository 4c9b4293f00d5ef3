// LieQuadratic<S>: derived constants against the paper's printed Example 9 values.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/cubic_state.hpp>
#include <rcubic/lie_quadratic.hpp>

using rcubic::LieQuadratic;
using V3 = rcubic::Vec3<double>;

namespace {
// Example 9 of the paper (Section 5).
const LieQuadratic<double> kExample9(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0.0},
                                     V3{0.001, -0.005, 0.005});
}  // namespace

TEST_CASE("Example 9: printed V'''(0) and C are reproduced", "[lie_quadratic]") {
  // Printed: V'''(0) = (0.00002, 0.005035, 0.005031), C ~ (0.0009551, -0.00495, 0.00051755).
  // Both are exact in the printed digits, so only rounding separates them from ours.
  const V3 dddV = kExample9.dddV0();
  CHECK(dddV[0] == Approx(0.00002).margin(1e-17));
  CHECK(dddV[1] == Approx(0.005035).margin(1e-17));
  CHECK(dddV[2] == Approx(0.005031).margin(1e-17));
  const V3 C = kExample9.C();
  CHECK(C[0] == Approx(0.0009551).margin(1e-17));
  CHECK(C[1] == Approx(-0.00495).margin(1e-17));
  CHECK(C[2] == Approx(0.00051755).margin(1e-17));
}

TEST_CASE("eq. (2) and eq. (3) agree at t0 and the invariants are as in docs/conventions.md",
          "[lie_quadratic]") {
  const V3 from_eq2 =
      LieQuadratic<double>::second_derivative(kExample9.V0(), kExample9.dV0(), kExample9.C());
  CHECK(rcubic::max_abs(from_eq2 - kExample9.ddV0()) <= 1e-18);
  CHECK(kExample9.c() == Approx(0.001 * 0.001 + 0.005 * 0.005 * 2).epsilon(1e-15));
  const double expected =
      rcubic::dot(kExample9.V0(), kExample9.C()) - rcubic::squared_norm(kExample9.dV0()) / 2;
  CHECK(kExample9.energy_invariant() == expected);
}

TEST_CASE("LieQuadratic is usable in constant expressions", "[lie_quadratic]") {
  constexpr LieQuadratic<double> lq(1.0, V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 1});
  static_assert(lq.C() == V3{0, 0, 2});  // V'' - V' x V = e3 - (e2 x e1) = 2 e3
  static_assert(lq.dddV0() == V3{0, 1, 0});
  // The same values at run time (the constexpr math layer switches implementations there).
  const LieQuadratic<double> runtime(1.0, V3{1, 0, 0}, V3{0, 1, 0}, V3{0, 0, 1});
  CHECK(runtime.C() == V3{0, 0, 2});
  CHECK(runtime.dddV0() == V3{0, 1, 0});
}

TEST_CASE("make_cubic_state takes V''' from eq. 3 and matches an exact cubic", "[lie_quadratic]") {
  // Corollary 1: x(t) = exp(tA) exp(tB) with <A, B> = 0 is a Riemannian cubic, and
  // V(t) = W(t) + B with W(t) = exp(-t hat(B)) A, a rotation of A about B at rate -|B|. So
  // V' = -B x W, V'' = B x (B x W) = -|B|^2 W and V''' = |B|^2 B x W, in closed form.
  const V3 A{0.3, -0.4, 0.0}, B{0.0, 0.0, 1.5};
  const double b = rcubic::norm(B);
  for (double t : {0.0, 0.7, 2.5, -1.3}) {
    const double c = std::cos(b * t), s = std::sin(b * t);
    const V3 W{c * A[0] + s * A[1], -s * A[0] + c * A[1], A[2]};  // exp(-t hat(B)) A, B = b e3
    const V3 V = W + B, dV = -1.0 * rcubic::cross(B, W), ddV = -(b * b) * W;
    const V3 dddV_exact = (b * b) * rcubic::cross(B, W);
    const auto state = rcubic::make_cubic_state(t, rcubic::SO3<double>(), V, dV, ddV);
    INFO("t = " << t);
    CHECK(rcubic::max_abs(state.dddV - dddV_exact) <= 8 * std::numeric_limits<double>::epsilon());
    CHECK(state.t == t);
    CHECK(state.V == V);
    CHECK(state.dV == dV);
    CHECK(state.ddV == ddV);
  }
  static_assert(rcubic::EvaluatedCubic<rcubic::CubicState<float>>);
  static_assert(!rcubic::EvaluatedCubic<rcubic::Vec3<double>>);
}

TEMPLATE_TEST_CASE("non-finite initial data throws rcubic::invalid_argument", "[lie_quadratic]",
                   float, double, long double) {
  using S = TestType;
  using V = rcubic::Vec3<S>;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  CHECK_THROWS_AS(LieQuadratic<S>(nan, V{1, 0, 0}, V{}, V{}), rcubic::invalid_argument);
  CHECK_THROWS_AS(LieQuadratic<S>(0, V{inf, 0, 0}, V{}, V{}), rcubic::invalid_argument);
  CHECK_THROWS_AS(LieQuadratic<S>(0, V{1, 0, 0}, V{0, nan, 0}, V{}), rcubic::invalid_argument);
  CHECK_THROWS_AS(LieQuadratic<S>(0, V{1, 0, 0}, V{}, V{0, 0, -inf}), rcubic::invalid_argument);
  try {
    LieQuadratic<S>(0, V{1, 0, 0}, V{0, nan, 0}, V{});
  } catch (const rcubic::invalid_argument& e) {
    CHECK(std::string(e.what()).find("V'(t0)") != std::string::npos);
  }
}
