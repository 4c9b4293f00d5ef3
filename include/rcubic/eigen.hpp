#pragma once
/// @file eigen.hpp
/// Conversions between rcubic's constexpr core types and Eigen 3.4, at the API boundary: one
/// overload set, `to_eigen` and `from_eigen`.
///
/// | rcubic            | Eigen                           | to_eigen                       |
/// from_eigen                      |
/// |-------------------|---------------------------------|--------------------------------|---------------------------------|
/// | `Vec3<S>`         | `Eigen::Matrix<S, 3, 1>`        | `to_eigen(v)`                  |
/// `from_eigen(v)`                 | | `Mat3<S>`         | `Eigen::Matrix<S, 3, 3>`        |
/// `to_eigen(a)`                  | `from_eigen(a)`                 | | `SO3<S>` (matrix) |
/// `Eigen::Matrix<S, 3, 3>`        | `to_eigen(r)`                  | `from_eigen<SO3<S>>(m[,
/// tol])`  | | `SO3<S>` (quat.)  | `Eigen::Quaternion<S>`          |
/// `to_eigen<Eigen::Quaternion<S>>(r)` | `from_eigen(q[, tol])`     |
///
/// A matrix is converted to `Mat3` unless the target `SO3<S>` is named, and a rotation to a
/// matrix unless the target `Eigen::Quaternion<S>` is named. Eigen's quaternion constructor is
/// scalar-first, `Quaternion(w, x, y, z)`, but its `coeffs()` are (x, y, z, w); rcubic's
/// quaternions (`SO3::quaternion()`, `keyframes_from_quaternions`) are scalar-first (w, x, y,
/// z). Go through these functions rather than copying coefficients.
///
/// The core (`Vec3`, `Mat3`, `SO3`) stays free of Eigen because Eigen 3.4 is not constexpr.
/// Conversions into SO3 are checked exactly like `SO3::from_matrix` / `SO3::from_quaternion`.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <type_traits>

#include "so3.hpp"

namespace rcubic {

template <class S>
Eigen::Matrix<S, 3, 1> to_eigen(const Vec3<S>& v) {
  return Eigen::Matrix<S, 3, 1>(v[0], v[1], v[2]);
}

template <class S>
Eigen::Matrix<S, 3, 3> to_eigen(const Mat3<S>& a) {
  Eigen::Matrix<S, 3, 3> r;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j)
      r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = a(i, j);
  }
  return r;
}

/// The rotation matrix of `r` (To = void or Eigen::Matrix<S, 3, 3>), or its unit quaternion
/// with w >= 0 (To = Eigen::Quaternion<S>).
template <class To = void, class S>
auto to_eigen(const SO3<S>& r) {
  if constexpr (std::is_same_v<To, Eigen::Quaternion<S>>) {
    const auto q = r.quaternion();
    return Eigen::Quaternion<S>(q[0], q[1], q[2], q[3]);
  } else {
    static_assert(std::is_void_v<To> || std::is_same_v<To, Eigen::Matrix<S, 3, 3>>,
                  "to_eigen<To>(SO3<S>): To is Eigen::Matrix<S, 3, 3> or Eigen::Quaternion<S>");
    return to_eigen(r.matrix());
  }
}

template <class S>
Vec3<S> from_eigen(const Eigen::Matrix<S, 3, 1>& v) {
  return Vec3<S>{v(0), v(1), v(2)};
}

/// The matrix as `Mat3<S>` (To = void or Mat3<S>), or as a rotation (To = SO3<S>), checked
/// as `SO3::from_matrix` with tolerance `tol`.
/// @throws rcubic::not_a_rotation (To = SO3<S>) as `SO3::from_matrix`.
template <class To = void, class S>
auto from_eigen(const Eigen::Matrix<S, 3, 3>& a, S tol = SO3<S>::default_tolerance()) {
  Mat3<S> r;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j)
      r(i, j) = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  }
  if constexpr (std::is_same_v<To, SO3<S>>) {
    return SO3<S>::from_matrix(r, tol);
  } else {
    static_assert(std::is_void_v<To> || std::is_same_v<To, Mat3<S>>,
                  "from_eigen<To>(Eigen::Matrix<S, 3, 3>): To is Mat3<S> or SO3<S>");
    (void)tol;
    return r;
  }
}

/// The rotation of a unit quaternion. @throws rcubic::not_a_rotation as `SO3::from_quaternion`.
template <class S>
SO3<S> from_eigen(const Eigen::Quaternion<S>& q, S tol = SO3<S>::default_tolerance()) {
  return SO3<S>::from_quaternion(q.w(), q.x(), q.y(), q.z(), tol);
}

}  // namespace rcubic
