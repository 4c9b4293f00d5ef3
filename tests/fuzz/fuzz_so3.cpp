// libFuzzer target: SO3::from_matrix and SO3::from_quaternion on arbitrary doubles (finite and
// non-finite), with the default tolerance or an arbitrary one.
//
// Properties: every rejection is rcubic::invalid_argument (not_a_rotation for a bad matrix or
// quaternion; its base invalid_argument for a bad tolerance); every accepted input gives a
// finite rotation (||R^T R - I||_F <= 1e-12, |det R - 1| <= 1e-12) within the tolerance of the
// input, whose quaternion and log are finite and consistent with it; q and -q give the same
// rotation.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>

#include <rcubic/so3.hpp>

#include "fuzz_input.hpp"

namespace {

using rcubic::fuzz::require;
using rcubic::fuzz::require_rotation;
using SO3 = rcubic::SO3<double>;

constexpr double kRotationTol = 1e-12;

/// What every accepted rotation must satisfy.
void check_rotation(const SO3& r) {
  require_rotation(r.matrix(), kRotationTol, "result is not a rotation");
  const auto q = r.quaternion();
  double n2 = 0;
  for (double qi : q) {
    require(std::isfinite(qi), "quaternion() is not finite", qi);
    n2 += qi * qi;
  }
  require(q[0] >= 0, "quaternion() has w < 0", q[0]);
  require(std::abs(n2 - 1) <= kRotationTol, "quaternion() is not of unit norm", n2);
  const auto back = SO3::from_quaternion(q[0], q[1], q[2], q[3]);
  require(rcubic::frobenius_norm(back.matrix() - r.matrix()) <= kRotationTol,
          "from_quaternion(quaternion()) differs from the rotation");
  const auto w = r.log();
  require(rcubic::fuzz::finite(w), "log() is not finite");
  require(rcubic::norm(w) <= 3.1415926535897932 + 1e-12, "|log()| > pi", rcubic::norm(w));
  require(rcubic::frobenius_norm(SO3::exp(w).matrix() - r.matrix()) <= kRotationTol,
          "exp(log(R)) differs from R");
}

/// Either the default tolerance or an arbitrary double.
double tolerance(rcubic::fuzz::ByteReader& in, bool& custom) {
  custom = (in.byte() & 1) != 0;
  return custom ? in.any_double() : SO3::default_tolerance();
}

template <class F>
void expect_rotation_or_rejection(F&& make, const char* what) {
  try {
    const SO3 r = make();
    check_rotation(r);
  } catch (const rcubic::invalid_argument&) {
    // not_a_rotation, or invalid_argument for a bad tolerance: both documented.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw an undocumented exception: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rcubic::fuzz::ByteReader in(data, size);
  const std::uint8_t mode = in.byte();
  if ((mode & 1) == 0) {
    rcubic::Mat3<double> m;
    const bool near_rotation = (mode & 2) != 0;
    if (near_rotation) {
      // A rotation from a quaternion plus arbitrary perturbations: reaches the acceptance
      // boundary, which raw bytes almost never do.
      const SO3 base = SO3::exp(
          rcubic::Vec3<double>{in.finite_double(), in.finite_double(), in.finite_double()});
      m = base.matrix();
      for (double& x : m.m)
        x += in.any_double() * 1e-7;
    } else {
      for (double& x : m.m)
        x = in.any_double();
    }
    bool custom = false;
    const double tol = tolerance(in, custom);
    expect_rotation_or_rejection(
        [&] {
          const SO3 r = custom ? SO3::from_matrix(m, tol) : SO3::from_matrix(m);
          // Accepted: the input was within tol of SO(3), and the projection moves it by at most
          // ||R^T R - I||_F (|sigma - 1| <= |sigma^2 - 1| for every singular value).
          const double moved = rcubic::frobenius_norm(r.matrix() - m);
          require(moved <= SO3::orthonormality_error(m) + kRotationTol,
                  "from_matrix moved the input further than its distance from SO(3)", moved);
          return r;
        },
        "SO3::from_matrix");
  } else {
    std::array<double, 4> q{};
    for (double& x : q)
      x = in.any_double();
    bool custom = false;
    const double tol = tolerance(in, custom);
    expect_rotation_or_rejection(
        [&] {
          const auto make = [&](double s) {
            return custom ? SO3::from_quaternion(s * q[0], s * q[1], s * q[2], s * q[3], tol)
                          : SO3::from_quaternion(s * q[0], s * q[1], s * q[2], s * q[3]);
          };
          const SO3 r = make(1.0);
          // q and -q are the same rotation, to the bit (every product has both signs flipped).
          require(make(-1.0).matrix().m == r.matrix().m,
                  "from_quaternion(-q) != from_quaternion(q)");
          return r;
        },
        "SO3::from_quaternion");
  }
  return 0;
}
