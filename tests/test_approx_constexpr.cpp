// V^1, V^2 and x^ evaluated in constant expressions (g++ and clang++; math/cmath.hpp
// supplies sqrt/sin/cos when constant-evaluated). The expected values are independent:
// V^1(0), V^2(0) must reproduce the initial data, and x^ at t0 must be x(t0).
#include <catch2/catch.hpp>

#include <rcubic/approx.hpp>

namespace {
using V3 = rcubic::Vec3<double>;
constexpr rcubic::LieQuadratic<double> kData(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                             V3{0.0125, 0.0125, 0.0125});
constexpr rcubic::NearlyGeodesic<double> kApprox(kData, rcubic::SO3<double>(), V3{1, 0, 0});

constexpr bool close(double a, double b, double tol) {
  return rcubic::detail::abs(a - b) <= tol;
}

static_assert(close(kApprox.V1(0.0)[1], 0.05, 1e-17));
static_assert(close(kApprox.V2(0.0)[1], 0.05, 1e-17));
static_assert(close(kApprox.V2_jet(0.0)[2][2], 0.0125, 1e-17));
static_assert(close(kApprox.x(0.0).matrix()(0, 0), 1.0, 1e-15));
static_assert(close(kApprox.x(0.0).matrix()(1, 2), 0.0, 1e-15));
// Away from t0: the constant-evaluated x^(2) must be a rotation (rows of unit length).
static_assert(close(rcubic::squared_norm(kApprox.x(2.0).matrix().row(1)), 1.0, 1e-14));
constexpr double kV2AtThree = kApprox.V2(3.0)[2];
constexpr double kX12AtThree = kApprox.x(3.0).matrix()(1, 2);
}  // namespace

TEST_CASE("constant-evaluated approximants equal the run-time ones", "[approx][constexpr]") {
  volatile double t = 3.0;  // forces run-time evaluation
  const rcubic::NearlyGeodesic<double> runtime(kData, rcubic::SO3<double>(), V3{1, 0, 0});
  CHECK(kV2AtThree == Approx(runtime.V2(t)[2]).epsilon(1e-14));
  CHECK(kX12AtThree == Approx(runtime.x(t).matrix()(1, 2)).epsilon(1e-13));
}
