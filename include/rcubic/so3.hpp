#pragma once
/// @file so3.hpp
/// `SO3<S>`: rotations of E^3, with hat/vee, exp/log, composition, inverse and action.
///
/// Tangent trivialisation is on the LEFT throughout rcubic: a curve x(t) in SO(3) has body
/// angular velocity V with x' = x hat(V) (docs/conventions.md). `SO3::exp` is the group
/// exponential, so x(t) = x0 exp(t hat(V)) for constant V.

#include <array>
#include <limits>
#include <string>

#include "error.hpp"
#include "mat3.hpp"
#include "quaternion.hpp"
#include "so3_jacobians.hpp"
#include "vec3.hpp"

namespace rcubic {

/// Thread safety: an immutable value (every member function is const or static, no mutable
/// or global state); one object may be read by any number of threads at once
/// (tests/test_concurrency.cpp).
template <class S>
class SO3 {
 public:
  using Scalar = S;

  /// Invariant: `matrix()` is orthonormal with determinant +1 to within a few ulps of S.
  constexpr SO3() noexcept : m_(Mat3<S>::identity()) {}

  static constexpr SO3 identity() noexcept { return SO3(); }

  /// Tolerance used by the checked constructors: max(1e-6, 64 eps). A matrix R is accepted when
  /// ||R^T R - I||_F <= tolerance and det R > 0; a quaternion when | |q| - 1 | <= tolerance.
  static constexpr S default_tolerance() noexcept {
    constexpr S loose = static_cast<S>(1e-6);
    constexpr S eps64 = 64 * std::numeric_limits<S>::epsilon();
    return loose > eps64 ? loose : eps64;
  }

  /// Largest tolerance the checked constructors accept. Within 0.1 of SO(3) the projection
  /// (Newton-Schulz, see project()) converges quadratically and reaches rounding level in its
  /// 6 steps; a larger tolerance would let through matrices it cannot make orthonormal, and for
  /// quaternions a tolerance >= 1 would accept q = 0.
  static constexpr S max_tolerance() noexcept { return S(0.1); }

  /// Below this angle exp and log use their Taylor series: the truncation error
  /// theta^4/120 of sin(theta)/theta = 1 - theta^2/6 + ... is below eps/2 there.
  static constexpr S small_angle() noexcept {
    return detail::sqrt(detail::sqrt(S(60) * std::numeric_limits<S>::epsilon()));
  }

  /// When cos(theta) is below this, log extracts the axis from the symmetric part of R
  /// (the skew part, which is sin(theta) n, has lost its relative accuracy near theta = pi).
  static constexpr S near_pi_cosine() noexcept { return S(-0.95); }

  /// Checked construction from a matrix.
  /// @throws rcubic::not_a_rotation if `r` has a non-finite entry, if ||r^T r - I||_F > tol,
  ///         or if det r <= 0. An accepted matrix is projected onto SO(3) (polar factor).
  /// @throws rcubic::invalid_argument unless 0 <= tol <= max_tolerance().
  static constexpr SO3 from_matrix(const Mat3<S>& r, S tol = default_tolerance()) {
    require_tolerance("SO3::from_matrix", tol);
    if (!isfinite(r)) throw not_a_rotation("SO3::from_matrix: matrix has a non-finite entry");
    const S drift = orthonormality_error(r);
    if (!(drift <= tol)) {
      throw not_a_rotation("SO3::from_matrix: matrix is not orthonormal: " +
                           detail::describe("||R^T R - I||_F", drift) + " > " +
                           detail::describe("tolerance", tol));
    }
    if (!(r.determinant() > S(0))) {
      throw not_a_rotation("SO3::from_matrix: " + detail::describe("determinant", r.determinant()) +
                           " (a reflection, not a rotation)");
    }
    return SO3(project(r));
  }

  /// For matrices that are orthonormal by construction (frames built from unit vectors).
  /// The caller guarantees the invariant; nothing is checked.
  static constexpr SO3 from_orthonormal_unchecked(const Mat3<S>& r) noexcept { return SO3(r); }

  /// Checked construction from a scalar-first quaternion (w, x, y, z). q and -q give the same
  /// rotation. @throws rcubic::not_a_rotation if an entry is non-finite or | |q| - 1 | > tol.
  /// @throws rcubic::invalid_argument unless 0 <= tol <= max_tolerance().
  static constexpr SO3 from_quaternion(S w, S x, S y, S z, S tol = default_tolerance()) {
    require_tolerance("SO3::from_quaternion", tol);
    if (!(detail::isfinite(w) && detail::isfinite(x) && detail::isfinite(y) &&
          detail::isfinite(z))) {
      throw not_a_rotation("SO3::from_quaternion: quaternion has a non-finite entry");
    }
    const S n = detail::sqrt(w * w + x * x + y * y + z * z);
    if (!(detail::abs(n - S(1)) <= tol)) {
      throw not_a_rotation("SO3::from_quaternion: " + detail::describe("|q|", n) +
                           " is not 1 within " + detail::describe("tolerance", tol));
    }
    return SO3(rotation_matrix(Quaternion<S>{w / n, x / n, y / n, z / n}));
  }

  /// The rotation of a nonzero quaternion q / |q|, unchecked (for quaternions that are unit up
  /// to rounding by construction, such as an integrated attitude series).
  static constexpr SO3 from_quaternion_unchecked(const Quaternion<S>& q) noexcept {
    return SO3(rotation_matrix(q.normalised()));
  }

  /// The group exponential exp(hat(omega)): rotation by |omega| about omega (Rodrigues).
  /// Defined for every finite omega; beyond |omega| = sqrt(max of S) (1.3e154 in double) the
  /// angle is known to far less than one turn, but the result is still a rotation.
  static constexpr SO3 exp(const Vec3<S>& omega) noexcept {
    if (squares_overflow(omega)) return SO3(Mat3<S>::identity() + huge_exp_minus_identity(omega));
    S a = 0, b = 0;
    rodrigues_coefficients(omega, a, b);
    const Mat3<S> w = hat(omega);
    return SO3(Mat3<S>::identity() + a * w + b * (w * w));
  }

  /// exp(hat(omega)) - I, without forming the identity: its entries are O(|omega|) with
  /// relative accuracy of a few ulps, so that x + x * exp_minus_identity(omega) updates a
  /// rotation x by a small increment without the rounding of I + (small) in every step (the
  /// geometric integrator composes 1e4+ such increments, rcubic/integrators/geometric.hpp).
  static constexpr Mat3<S> exp_minus_identity(const Vec3<S>& omega) noexcept {
    if (squares_overflow(omega)) return huge_exp_minus_identity(omega);
    S a = 0, b = 0;
    rodrigues_coefficients(omega, a, b);
    const Mat3<S> w = hat(omega);
    return a * w + b * (w * w);
  }

  /// The principal logarithm: omega with |omega| in [0, pi] and exp(omega) = *this.
  /// At exactly theta = pi the axis sign is ambiguous; the axis returned then has its
  /// largest-magnitude component positive.
  [[nodiscard]] constexpr Vec3<S> log() const noexcept {
    S c = (m_.trace() - S(1)) / S(2);
    if (c > S(1)) c = S(1);
    if (c < S(-1)) c = S(-1);
    const Vec3<S> v = vee(m_);  // sin(theta) n
    const S s = norm(v);
    const S theta = detail::atan2(s, c);
    if (c >= near_pi_cosine()) {
      // theta / sin(theta) = 1 + theta^2/6 + 7 theta^4/360 + ...
      const S factor = theta < small_angle() ? S(1) + s * s / S(6) : theta / s;
      return factor * v;
    }
    // Near pi: (R + R^T)/2 - c I = (1 - c) n n^T. Take its largest column.
    Mat3<S> sym = m_ + m_.transpose();
    sym *= S(1) / S(2);
    std::size_t j = 0;
    for (std::size_t k = 1; k < 3; ++k) {
      if (sym(k, k) > sym(j, j)) j = k;
    }
    Vec3<S> n = sym.col(j);
    n[j] -= c;
    n = n / norm(n);
    S orient = dot(n, v);
    if (orient == S(0)) orient = n[j];  // theta == pi exactly: make n[j] positive
    return orient < S(0) ? -theta * n : theta * n;
  }

  /// Scalar-first unit quaternion (w, x, y, z) with w >= 0 (Shepperd's method).
  [[nodiscard]] constexpr std::array<S, 4> quaternion() const noexcept {
    const Mat3<S>& r = m_;
    const S t = r.trace();
    std::array<S, 4> q{};
    if (t >= r(0, 0) && t >= r(1, 1) && t >= r(2, 2)) {
      const S s = detail::sqrt(S(1) + t) * S(2);  // 4 w
      q = {s / S(4), (r(2, 1) - r(1, 2)) / s, (r(0, 2) - r(2, 0)) / s, (r(1, 0) - r(0, 1)) / s};
    } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
      const S s = detail::sqrt(S(1) + r(0, 0) - r(1, 1) - r(2, 2)) * S(2);  // 4 x
      q = {(r(2, 1) - r(1, 2)) / s, s / S(4), (r(0, 1) + r(1, 0)) / s, (r(0, 2) + r(2, 0)) / s};
    } else if (r(1, 1) >= r(2, 2)) {
      const S s = detail::sqrt(S(1) + r(1, 1) - r(0, 0) - r(2, 2)) * S(2);  // 4 y
      q = {(r(0, 2) - r(2, 0)) / s, (r(0, 1) + r(1, 0)) / s, s / S(4), (r(1, 2) + r(2, 1)) / s};
    } else {
      const S s = detail::sqrt(S(1) + r(2, 2) - r(0, 0) - r(1, 1)) * S(2);  // 4 z
      q = {(r(1, 0) - r(0, 1)) / s, (r(0, 2) + r(2, 0)) / s, (r(1, 2) + r(2, 1)) / s, s / S(4)};
    }
    if (q[0] < S(0)) {
      for (auto& qi : q)
        qi = -qi;
    }
    return q;
  }

  /// quaternion() as a `Quaternion<S>` (w >= 0).
  [[nodiscard]] constexpr Quaternion<S> unit_quaternion() const noexcept {
    const auto q = quaternion();
    return Quaternion<S>{q[0], q[1], q[2], q[3]};
  }

  [[nodiscard]] constexpr const Mat3<S>& matrix() const noexcept { return m_; }
  /// Ad(R) on so(3) = E^3 is R itself: R hat(v) R^T = hat(R v).
  [[nodiscard]] constexpr const Mat3<S>& adjoint() const noexcept { return m_; }
  [[nodiscard]] constexpr SO3 inverse() const noexcept { return SO3(m_.transpose()); }

  constexpr SO3 operator*(const SO3& o) const noexcept { return SO3(m_ * o.m_); }
  constexpr Vec3<S> operator*(const Vec3<S>& v) const noexcept { return m_ * v; }

  /// ||R^T R - I||_F, the distance from orthonormality used by the checks.
  static constexpr S orthonormality_error(const Mat3<S>& r) noexcept {
    return frobenius_norm(r.transpose() * r - Mat3<S>::identity());
  }

  /// The orthonormal polar factor of r, for r within about 0.1 of SO(3) (Newton-Schulz
  /// iteration X <- X (3 I - X^T X) / 2, quadratically convergent there).
  static constexpr Mat3<S> project(Mat3<S> r) noexcept {
    for (int i = 0; i < 6; ++i) {
      const Mat3<S> e = r.transpose() * r - Mat3<S>::identity();
      if (frobenius_norm(e) <= std::numeric_limits<S>::epsilon()) break;
      r = r * (Mat3<S>::identity() - S(1) / S(2) * e);
    }
    return r;
  }

  template <class T>
  static constexpr SO3 cast(const SO3<T>& r) noexcept {
    return SO3(project(Mat3<S>::cast(r.matrix())));
  }

 private:
  constexpr explicit SO3(const Mat3<S>& m) noexcept : m_(m) {}

  static constexpr void require_tolerance(const char* who, S tol) {
    if (!(tol >= S(0) && tol <= max_tolerance())) throw_bad_tolerance(who, tol);
  }
  [[noreturn]] static void throw_bad_tolerance(const char* who, S tol) {
    throw invalid_argument(std::string(who) + ": " + detail::describe("tol", tol) +
                           " is outside [0, max_tolerance() = 0.1]");
  }

  /// True when |omega|^2 overflows although omega is finite: a W + b W^2 would form
  /// inf * 0 (fuzz_geometric found exp returning NaN there).
  static constexpr bool squares_overflow(const Vec3<S>& omega) noexcept {
    return !detail::isfinite(squared_norm(omega)) && isfinite(omega);
  }

  /// exp(hat(omega)) - I = sin(theta) K + 2 sin^2(theta/2) K^2 with the unit axis K = hat(n),
  /// for omega whose square overflows (theta from the scaled norm; if even that overflows, any
  /// angle is as accurate as another and theta = max |omega_i| is used).
  static Mat3<S> huge_exp_minus_identity(const Vec3<S>& omega) noexcept {
    const S m = max_abs(omega);
    const Vec3<S> u = (S(1) / m) * omega;
    const S r = norm(u);
    S theta = m * r;
    if (!detail::isfinite(theta)) theta = m;
    const Mat3<S> k = hat((S(1) / r) * u);
    S sh = 0, ch = 0;
    detail::sincos(theta / S(2), sh, ch);
    return (S(2) * sh * ch) * k + (S(2) * sh * sh) * (k * k);
  }

  /// exp(hat(omega)) = I + a W + b W^2 with a = sin(theta)/theta, b = (1 - cos theta)/theta^2.
  static constexpr void rodrigues_coefficients(const Vec3<S>& omega, S& a, S& b) noexcept {
    const S theta2 = squared_norm(omega);
    const S theta = detail::sqrt(theta2);
    if (theta < small_angle()) {
      a = S(1) - theta2 / S(6);
      b = S(1) / S(2) - theta2 / S(24);
    } else {
      S sh = 0, ch = 0;
      detail::sincos(theta / S(2), sh, ch);
      a = S(2) * sh * ch / theta;
      b = S(2) * sh * sh / theta2;  // 2 sin^2(theta/2) avoids the cancellation in 1 - cos
    }
  }
  Mat3<S> m_;
};

}  // namespace rcubic
