#pragma once
/// @file quaternion.hpp
/// `Quaternion<S>`: a scalar-first quaternion (w, x, y, z), and the one formula that maps a unit
/// quaternion to its rotation matrix. Unit quaternions represent rotations; q and -q the same one.
/// `SO3::from_quaternion` and the spline's attitude series (spline/detail/segment_flow.hpp) both
/// use `rotation_matrix` below.

#include "mat3.hpp"
#include "math/cmath.hpp"
#include "vec3.hpp"

namespace rcubic {

/// A plain value (aggregate): safe to share read-only between threads.
template <class S>
struct Quaternion {
  S w = S(1), x = S(0), y = S(0), z = S(0);

  [[nodiscard]] constexpr S squared_norm() const noexcept { return w * w + x * x + y * y + z * z; }
  [[nodiscard]] constexpr S norm() const noexcept { return detail::sqrt(squared_norm()); }
  /// q / |q| (q nonzero).
  [[nodiscard]] constexpr Quaternion normalised() const noexcept {
    const S n = norm();
    return Quaternion{w / n, x / n, y / n, z / n};
  }
  /// q (0, v), the product with a pure quaternion: (-u.v, w v + u x v) for q = (w, u).
  [[nodiscard]] constexpr Quaternion times_pure(const Vec3<S>& v) const noexcept {
    const Vec3<S> u{x, y, z};
    const Vec3<S> r = w * v + cross(u, v);
    return Quaternion{-dot(u, v), r[0], r[1], r[2]};
  }
};

/// The rotation matrix of a UNIT quaternion q = (w, x, y, z): x' = R x with R the map
/// v -> q v q^*. Not normalised here; callers normalise (SO3::from_quaternion after its check,
/// the spline's series wherever it is evaluated).
template <class S>
constexpr Mat3<S> rotation_matrix(const Quaternion<S>& q) noexcept {
  const S w = q.w, x = q.x, y = q.y, z = q.z;
  return Mat3<S>{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                  2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                  2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
}

}  // namespace rcubic
