#pragma once
/// @file spline/detail/eigen_glue.hpp
/// The Eigen types of the Newton system and the conversions from rcubic's Vec3 and Mat3.

#include <cstddef>

#include <Eigen/Core>

#include "../../mat3.hpp"
#include "../../vec3.hpp"

namespace rcubic::detail {

template <class S>
using Mat3e = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vec3e = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec6e = Eigen::Matrix<S, 6, 1>;
template <class S>
using Mat6e = Eigen::Matrix<S, 6, 6>;
template <class S>
using Mat63e = Eigen::Matrix<S, 6, 3>;

template <class S>
Vec3e<S> to_e(const Vec3<S>& v) {
  return Vec3e<S>(v[0], v[1], v[2]);
}
template <class Derived>
Vec3<typename Derived::Scalar> from_e(const Eigen::MatrixBase<Derived>& v) {
  return Vec3<typename Derived::Scalar>{v(0), v(1), v(2)};
}

template <class S>
Mat3e<S> to_e(const Mat3<S>& a) {
  Mat3e<S> r;
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j)
      r(i, j) = a(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  }
  return r;
}

}  // namespace rcubic::detail
