// SO3<S>: group properties, exp/log against an independent matrix exponential, both sides of
// every series switch, checked construction, and compile-time evaluation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/eigen.hpp>
#include <rcubic/so3.hpp>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "support/random.hpp"

using rcubic::Mat3;
using rcubic::SO3;
using rcubic::Vec3;

namespace {

// Compile-time evaluation of exp and log (works with g++ and clang++ through math/cmath.hpp).
constexpr SO3<double> kQuarterTurnZ = SO3<double>::exp(Vec3<double>{0, 0, 1.5707963267948966});
static_assert(rcubic::detail::abs(kQuarterTurnZ.matrix()(0, 1) + 1.0) < 1e-15);
static_assert(rcubic::detail::abs(kQuarterTurnZ.matrix()(1, 0) - 1.0) < 1e-15);
static_assert(rcubic::detail::abs(kQuarterTurnZ.log()[2] - 1.5707963267948966) < 1e-15);
static_assert(rcubic::detail::abs(SO3<double>::exp(Vec3<double>{0.3, -0.2, 0.1}).log()[1] + 0.2) <
              1e-15);
static_assert(SO3<double>::exp(Vec3<double>{}).matrix() == Mat3<double>::identity());

template <class S>
S eps() {
  return std::numeric_limits<S>::epsilon();
}

template <class S>
S max_abs_diff(const Mat3<S>& a, const Mat3<S>& b) {
  S m = 0;
  for (std::size_t i = 0; i < 9; ++i)
    m = std::max(m, std::abs(a.m[i] - b.m[i]));
  return m;
}

/// exp(hat(w)) by Eigen's Pade scaling-and-squaring matrix exponential, in long double.
template <class S>
Mat3<long double> independent_exp(const Vec3<S>& w) {
  const Mat3<long double> h = rcubic::hat(Vec3<long double>::cast(w));
  Eigen::Matrix<long double, 3, 3> e = rcubic::to_eigen(h).exp();
  return rcubic::from_eigen(e);
}

template <class S>
S distance_to_independent_exp(const Vec3<S>& w) {
  const Mat3<long double> ref = independent_exp(w);
  const Mat3<long double> got = Mat3<long double>::cast(SO3<S>::exp(w).matrix());
  return static_cast<S>(max_abs_diff(got, ref));
}

}  // namespace

TEMPLATE_TEST_CASE("hat and vee are inverse and hat(v) w = v x w", "[so3]", float, double,
                   long double) {
  rcubic::test::Random rng(11);
  for (int i = 0; i < 100; ++i) {
    const auto v = rng.vec<TestType>(3.0);
    const auto w = rng.vec<TestType>(3.0);
    CHECK(rcubic::vee(rcubic::hat(v)) == v);
    const auto hw = rcubic::hat(v) * w;
    const auto vw = rcubic::cross(v, w);
    CHECK(rcubic::max_abs(hw - vw) <= 8 * eps<TestType>() * 9);
  }
}

TEMPLATE_TEST_CASE("exp agrees with an independent matrix exponential", "[so3]", float, double,
                   long double) {
  rcubic::test::Random rng(12);
  TestType worst = 0;
  for (int i = 0; i < 200; ++i) {
    const auto w = rng.vec_with_norm<TestType>(0.0, 3.1);
    worst = std::max(worst, distance_to_independent_exp(w));
  }
  CHECK(worst <= 16 * eps<TestType>());
}

TEMPLATE_TEST_CASE("exp and log on both sides of the small-angle switch", "[so3][series]", float,
                   double, long double) {
  const TestType s = SO3<TestType>::small_angle();
  const Vec3<TestType> axis = Vec3<TestType>{2, -1, 2} / TestType(3);
  for (TestType f : {TestType(0.5), TestType(0.999), TestType(1.001), TestType(2)}) {
    const Vec3<TestType> w = (f * s) * axis;
    INFO("theta = " << static_cast<double>(f * s));
    CHECK(distance_to_independent_exp(w) <= 4 * eps<TestType>());
    const Vec3<TestType> back = SO3<TestType>::exp(w).log();
    // log's relative accuracy is that of the skew part, O(eps / theta) for tiny theta.
    CHECK(rcubic::norm(back - w) <= 8 * eps<TestType>() * (1 + rcubic::norm(w)));
  }
  // The identity and subnormal angles.
  CHECK(SO3<TestType>::exp(Vec3<TestType>{}).log() == Vec3<TestType>{});
  const Vec3<TestType> tiny{std::numeric_limits<TestType>::denorm_min(), 0, 0};
  CHECK(rcubic::isfinite(SO3<TestType>::exp(tiny).log()));
}

TEMPLATE_TEST_CASE(
    "exp_minus_identity is accurate relative to |omega|, on both sides of the switch",
    "[so3][series]", float, double, long double) {
  using S = TestType;
  // Independent reference: the power series sum_{k>=1} W^k / k! in long double, which has no
  // cancellation against I (unlike exp(W) - I), so it is relatively accurate for tiny theta.
  const auto reference = [](const Vec3<S>& w) {
    const Mat3<long double> h = rcubic::hat(Vec3<long double>::cast(w));
    Mat3<long double> term = h, sum = h;
    for (int k = 2; k < 40; ++k) {
      term = (1.0L / k) * (term * h);
      sum += term;
    }
    return sum;
  };
  const S s = SO3<S>::small_angle();
  const Vec3<S> axis = Vec3<S>{2, -1, 2} / S(3);
  std::vector<Vec3<S>> cases;
  for (S f : {S(1e-6), S(0.5), S(0.999), S(1.001), S(2), S(20)})
    cases.push_back((f * s) * axis);
  rcubic::test::Random rng(14);
  for (int i = 0; i < 100; ++i)
    cases.push_back(rng.vec_with_norm<S>(1e-5, 3.1));
  for (const auto& w : cases) {
    const S theta = rcubic::norm(w);
    INFO("theta = " << static_cast<double>(theta));
    const Mat3<long double> got = Mat3<long double>::cast(SO3<S>::exp_minus_identity(w));
    CHECK(static_cast<S>(max_abs_diff(got, reference(w))) <= 8 * eps<S>() * theta);
  }
}

TEMPLATE_TEST_CASE("log on both sides of the near-pi switch and at pi", "[so3][series]", float,
                   double, long double) {
  using S = TestType;
  const S switch_angle = std::acos(SO3<S>::near_pi_cosine());
  const Vec3<S> axis = Vec3<S>{1, 2, -2} / S(3);
  // pi<S> is pi rounded to S; subtracting 16 ulps keeps theta below the true pi.
  const S almost_pi = rcubic::detail::pi<S> * (1 - 16 * eps<S>());
  for (S theta : {switch_angle - S(1e-3), switch_angle + S(1e-3), rcubic::detail::pi<S> - S(1e-3),
                  almost_pi}) {
    INFO("theta = " << static_cast<double>(theta));
    const Vec3<S> w = theta * axis;
    const SO3<S> r = SO3<S>::exp(w);
    const Vec3<S> back = r.log();
    CHECK(rcubic::norm(back - w) <= 32 * eps<S>());
    CHECK(max_abs_diff(SO3<S>::exp(back).matrix(), r.matrix()) <= 16 * eps<S>());
  }
  // At exactly pi the axis sign is ambiguous: log must still return a valid logarithm.
  const Mat3<S> half_turn_x{{1, 0, 0, 0, -1, 0, 0, 0, -1}};
  const Vec3<S> lx = SO3<S>::from_matrix(half_turn_x).log();
  CHECK(std::abs(lx[0] - rcubic::detail::pi<S>) <= 8 * eps<S>());
  CHECK(std::abs(lx[1]) + std::abs(lx[2]) <= 8 * eps<S>());
}

TEMPLATE_TEST_CASE("exp(log(R)) = R and log(exp(w)) = w over the principal ball", "[so3]", float,
                   double, long double) {
  rcubic::test::Random rng(13);
  for (int i = 0; i < 300; ++i) {
    const auto w = rng.vec_with_norm<TestType>(1e-3, 3.14);
    const SO3<TestType> r = SO3<TestType>::exp(w);
    CHECK(rcubic::norm(r.log() - w) <= 64 * eps<TestType>());
    CHECK(max_abs_diff(SO3<TestType>::exp(r.log()).matrix(), r.matrix()) <= 16 * eps<TestType>());
  }
}

TEMPLATE_TEST_CASE("adjoint identity R hat(v) R^T = hat(R v) and group laws", "[so3]", float,
                   double, long double) {
  using S = TestType;
  rcubic::test::Random rng(14);
  for (int i = 0; i < 100; ++i) {
    const SO3<S> r = SO3<S>::exp(rng.vec_with_norm<S>(0.0, 3.0));
    const SO3<S> q = SO3<S>::exp(rng.vec_with_norm<S>(0.0, 3.0));
    const Vec3<S> v = rng.vec<S>(2.0);
    const Mat3<S> lhs = r.matrix() * rcubic::hat(v) * r.matrix().transpose();
    CHECK(max_abs_diff(lhs, rcubic::hat(r.adjoint() * v)) <= 32 * eps<S>());
    CHECK(max_abs_diff((r * r.inverse()).matrix(), Mat3<S>::identity()) <= 8 * eps<S>());
    CHECK(max_abs_diff((r * q).inverse().matrix(), (q.inverse() * r.inverse()).matrix()) <=
          8 * eps<S>());
    CHECK(rcubic::max_abs(r * v - r.matrix() * v) == S(0));
    // One-parameter subgroups: exp(a w) exp(b w) = exp((a + b) w).
    const Vec3<S> w = rng.vec_with_norm<S>(0.1, 1.0);
    // 3/8 + 5/8 = 1 exactly in binary, so only exp's rounding is measured.
    CHECK(max_abs_diff((SO3<S>::exp(S(0.375) * w) * SO3<S>::exp(S(0.625) * w)).matrix(),
                       SO3<S>::exp(w).matrix()) <= 16 * eps<S>());
  }
}

TEMPLATE_TEST_CASE("quaternion round trip and q ~ -q", "[so3]", float, double, long double) {
  using S = TestType;
  rcubic::test::Random rng(15);
  for (int i = 0; i < 200; ++i) {
    const SO3<S> r = SO3<S>::exp(rng.vec_with_norm<S>(0.0, 3.14));
    const auto q = r.quaternion();
    CHECK(q[0] >= 0);
    const SO3<S> back = SO3<S>::from_quaternion(q[0], q[1], q[2], q[3]);
    const SO3<S> flipped = SO3<S>::from_quaternion(-q[0], -q[1], -q[2], -q[3]);
    CHECK(max_abs_diff(back.matrix(), r.matrix()) <= 16 * eps<S>());
    CHECK(max_abs_diff(flipped.matrix(), r.matrix()) <= 16 * eps<S>());
    // Against Eigen's independent conversion.
    const Eigen::Quaternion<S> eq(q[0], q[1], q[2], q[3]);
    CHECK(max_abs_diff(rcubic::from_eigen(Eigen::Matrix<S, 3, 3>(eq.toRotationMatrix())),
                       r.matrix()) <= 16 * eps<S>());
  }
  CHECK_THROWS_AS(SO3<S>::from_quaternion(1, S(0.1), 0, 0), rcubic::not_a_rotation);
  CHECK_THROWS_AS(SO3<S>::from_quaternion(std::numeric_limits<S>::quiet_NaN(), 0, 0, 0),
                  rcubic::not_a_rotation);
  CHECK_NOTHROW(SO3<S>::from_quaternion(1 + S(1e-7), 0, 0, 0));
}

TEMPLATE_TEST_CASE("from_matrix rejects non-rotations and projects near-rotations", "[so3]", float,
                   double, long double) {
  using S = TestType;
  const Mat3<S> reflection{{1, 0, 0, 0, 1, 0, 0, 0, -1}};
  CHECK_THROWS_AS(SO3<S>::from_matrix(reflection), rcubic::not_a_rotation);
  const Mat3<S> scaled = S(1.01) * Mat3<S>::identity();
  CHECK_THROWS_AS(SO3<S>::from_matrix(scaled), rcubic::not_a_rotation);
  Mat3<S> with_nan = Mat3<S>::identity();
  with_nan(1, 2) = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(SO3<S>::from_matrix(with_nan), rcubic::not_a_rotation);
  Mat3<S> with_inf = Mat3<S>::identity();
  with_inf(0, 0) = std::numeric_limits<S>::infinity();
  CHECK_THROWS_AS(SO3<S>::from_matrix(with_inf), rcubic::not_a_rotation);
  CHECK_THROWS_AS(SO3<S>::from_matrix(Mat3<S>::zero()), rcubic::not_a_rotation);
  // The message names the measured defect.
  try {
    (void)SO3<S>::from_matrix(scaled);
  } catch (const rcubic::not_a_rotation& e) {
    CHECK(std::string(e.what()).find("not orthonormal") != std::string::npos);
  }

  Mat3<S> nearly = SO3<S>::exp(Vec3<S>{S(0.3), S(-1.2), S(2.0)}).matrix();
  nearly(0, 1) += S(2e-7);
  const SO3<S> projected = SO3<S>::from_matrix(nearly);
  CHECK(SO3<S>::orthonormality_error(projected.matrix()) <= 8 * eps<S>());
  CHECK(max_abs_diff(projected.matrix(), nearly) <= S(4e-7));
}

TEST_CASE("Eigen interop round trips", "[so3][eigen]") {
  const SO3<double> r = SO3<double>::exp(Vec3<double>{0.2, -0.7, 1.1});
  const Eigen::Matrix3d m = rcubic::to_eigen(r);
  CHECK(max_abs_diff(rcubic::from_eigen<SO3<double>>(m).matrix(), r.matrix()) <= 4e-16);
  const Eigen::Quaterniond q = rcubic::to_eigen<Eigen::Quaterniond>(r);
  CHECK(max_abs_diff(rcubic::from_eigen(q).matrix(), r.matrix()) <= 8e-16);
  const Eigen::Vector3d v(1, 2, 3);
  CHECK(rcubic::to_eigen(rcubic::from_eigen(v)) == v);
  Eigen::Matrix3d bad = m;
  bad(2, 2) = -bad(2, 2);
  CHECK_THROWS_AS(rcubic::from_eigen<SO3<double>>(bad), rcubic::not_a_rotation);
}

TEST_CASE("rejection messages print small tolerances in full", "[so3][errors]") {
  // With std::to_string a tolerance of 1e-9 read "0.000000" and |q| = 1.00000001 read "1.000000".
  const auto message_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const rcubic::not_a_rotation& e) {
      return e.what();
    }
    return "(no rcubic::not_a_rotation thrown)";
  };
  const std::string q =
      message_of([] { (void)SO3<double>::from_quaternion(1.00000001, 0, 0, 0, 1e-9); });
  INFO(q);
  CHECK(q.find("tolerance = 1.0000000000000001e-09") != std::string::npos);
  CHECK(q.find("|q| = 1.0000000") != std::string::npos);  // more than 6 decimals
  const std::string m = message_of([] {
    (void)SO3<double>::from_matrix(rcubic::Mat3<double>{{1, 0, 0, 0, 1, 0, 0, 0, 1 + 1e-8}}, 1e-9);
  });
  INFO(m);
  CHECK(m.find("tolerance = 1.0000000000000001e-09") != std::string::npos);
  CHECK(m.find("e-08 > tolerance") != std::string::npos);  // ||R^T R - I||_F = 2e-8
}
