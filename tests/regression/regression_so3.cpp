// Regressions of SO3 (rcubic/so3.hpp) found by tests/fuzz/fuzz_so3 and fuzz_geometric.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/so3.hpp>

using rcubic::Mat3;
using rcubic::SO3;
using rcubic::Vec3;

namespace {

template <class S>
void require_rotation(const SO3<S>& r) {
  REQUIRE(rcubic::isfinite(r.matrix()));
  CHECK(SO3<S>::orthonormality_error(r.matrix()) <= 16 * std::numeric_limits<S>::epsilon());
  CHECK(std::abs(r.matrix().determinant() - 1) <= 16 * std::numeric_limits<S>::epsilon());
}

}  // namespace

// fuzz_so3: from_quaternion(0, 0, 0, 0, tol = 2) accepted the zero quaternion (| |q| - 1 | = 1
// <= 2) and divided by |q| = 0: a NaN matrix. With tol = inf, from_matrix accepted any matrix
// with det > 0 and the 6 Newton-Schulz steps returned a non-rotation (e.g. 0.1 I stayed at
// 0.84 I). The projection converges in 6 steps only within 0.1 of SO(3), so a tolerance outside
// [0, max_tolerance() = 0.1] is now an invalid_argument.
TEMPLATE_TEST_CASE("regression: SO3 checked constructors reject a tolerance outside 0 to 0.1",
                   "[regression][so3]", float, double, long double) {
  using S = TestType;
  const S inf = std::numeric_limits<S>::infinity(), nan = std::numeric_limits<S>::quiet_NaN();
  for (S tol : {S(2), S(1), S(0.5), inf, nan, S(-1e-3)}) {
    CAPTURE(tol);
    CHECK_THROWS_AS(SO3<S>::from_quaternion(0, 0, 0, 0, tol), rcubic::invalid_argument);
    CHECK_THROWS_AS(SO3<S>::from_matrix(S(0.1) * Mat3<S>::identity(), tol),
                    rcubic::invalid_argument);
    CHECK_THROWS_AS(SO3<S>::from_matrix(Mat3<S>::identity(), tol), rcubic::invalid_argument);
  }
  // The boundary itself is allowed, and gives a rotation even for the worst accepted input.
  // 0.1 is the documented bound (so3.hpp): accepted, and the next S above it is not.
  CHECK_NOTHROW(SO3<S>::from_matrix(Mat3<S>::identity(), S(0.1)));
  CHECK_THROWS_AS(SO3<S>::from_matrix(Mat3<S>::identity(), std::nextafter(S(0.1), S(1))),
                  rcubic::invalid_argument);
  const Mat3<S> stretched{{S(1.035), 0, 0, 0, 1, 0, 0, 0, 1}};  // ||R^T R - I||_F = 0.0712
  require_rotation(SO3<S>::from_matrix(stretched, SO3<S>::max_tolerance()));
  require_rotation(SO3<S>::from_quaternion(S(1.09), 0, 0, 0, SO3<S>::max_tolerance()));
  require_rotation(SO3<S>::from_quaternion(1, 0, 0, 0, S(0)));
}

// fuzz_geometric / fuzz_approx: SO3::exp(w) with |w|^2 beyond the largest S (|w| > 1.3e154 in
// double) formed theta = sqrt(inf) and returned NaN; the geodesic branch of NearlyGeodesic::x
// calls exp with |w| growing like tau^3. exp is noexcept and documented for every finite w.
TEMPLATE_TEST_CASE("regression: SO3::exp of a finite vector with overflowing |w|^2 is a rotation",
                   "[regression][so3]", float, double, long double) {
  using S = TestType;
  const S big = std::numeric_limits<S>::max() / S(4);
  for (const Vec3<S>& w : {Vec3<S>{big, 0, 0}, Vec3<S>{big, -big, big / S(3)},
                           Vec3<S>{0, std::sqrt(std::numeric_limits<S>::max()), S(1)}}) {
    CAPTURE(w[0], w[1], w[2]);
    require_rotation(SO3<S>::exp(w));
    const Mat3<S> em = SO3<S>::exp_minus_identity(w);
    REQUIRE(rcubic::isfinite(em));
    require_rotation(SO3<S>::from_orthonormal_unchecked(Mat3<S>::identity() + em));
  }
}
