#pragma once
/// @file eigen.hpp
/// Conversions between rcubic's constexpr core types and Eigen 3.4, at the API boundary.
///
/// The core (`Vec3`, `Mat3`, `SO3`) stays free of Eigen because Eigen 3.4 is not constexpr.
/// Conversions into SO3 are checked exactly like `SO3::from_matrix` / `SO3::from_quaternion`.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "so3.hpp"

namespace rcubic {

template <class S>
Eigen::Matrix<S, 3, 1> to_eigen(const Vec3<S>& v) {
  return Eigen::Matrix<S, 3, 1>(v[0], v[1], v[2]);
}

template <class S>
Eigen::Matrix<S, 3, 3> to_eigen(const Mat3<S>& a) {
  Eigen::Matrix<S, 3, 3> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      r(i, j) = a(i, j);
  }
  return r;
}

/// The rotation matrix of `r`.
template <class S>
Eigen::Matrix<S, 3, 3> to_eigen(const SO3<S>& r) {
  return to_eigen(r.matrix());
}

/// The unit quaternion of `r`, with w >= 0.
template <class S>
Eigen::Quaternion<S> to_eigen_quaternion(const SO3<S>& r) {
  const auto q = r.quaternion();
  return Eigen::Quaternion<S>(q[0], q[1], q[2], q[3]);
}

template <class S>
Vec3<S> from_eigen(const Eigen::Matrix<S, 3, 1>& v) {
  return Vec3<S>{v(0), v(1), v(2)};
}

template <class S>
Mat3<S> from_eigen(const Eigen::Matrix<S, 3, 3>& a) {
  Mat3<S> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      r(i, j) = a(i, j);
  }
  return r;
}

/// @throws rcubic::not_a_rotation as `SO3::from_matrix`.
template <class S>
SO3<S> so3_from_eigen(const Eigen::Matrix<S, 3, 3>& a, S tol = SO3<S>::default_tolerance()) {
  return SO3<S>::from_matrix(from_eigen(a), tol);
}

/// @throws rcubic::not_a_rotation as `SO3::from_quaternion`.
template <class S>
SO3<S> so3_from_eigen(const Eigen::Quaternion<S>& q, S tol = SO3<S>::default_tolerance()) {
  return SO3<S>::from_quaternion(q.w(), q.x(), q.y(), q.z(), tol);
}

}  // namespace rcubic
