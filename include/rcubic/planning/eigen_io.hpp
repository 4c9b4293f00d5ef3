#pragma once
/// @file eigen_io.hpp
/// Keyframes from Eigen rotations, and spline samples as Eigen types (quaternion, matrix,
/// body and world rates).

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "../eigen.hpp"
#include "../error.hpp"
#include "../spline.hpp"
#include "world_rates.hpp"

namespace rcubic {

/// Keyframes from times and Eigen quaternions. Eigen's (w, x, y, z) accessors are used, never
/// the storage order of coeffs() (x, y, z, w). Checked and normalised as
/// keyframes_from_quaternions (norm within 1e-6 of 1). The scalar S is double unless given
/// (`keyframes_from_eigen<long double>(t, q)`), as in both overloads.
/// @throws as keyframes_from_quaternions.
template <class S = double>
std::vector<BasicKeyframe<S>> keyframes_from_eigen(
    std::span<const std::type_identity_t<S>> times,
    std::span<const Eigen::Quaternion<std::type_identity_t<S>>> q) {
  std::vector<std::array<S, 4>> wxyz;
  wxyz.reserve(q.size());
  for (const auto& e : q)
    wxyz.push_back({e.w(), e.x(), e.y(), e.z()});
  return keyframes_from_quaternions<S>(times, wxyz);
}

/// Keyframes from times and rotation matrices (checked as SO3::from_matrix, default
/// tolerance). @throws rcubic::invalid_argument if the sizes differ;
/// rcubic::not_a_rotation naming the keyframe.
template <class S = double>
std::vector<BasicKeyframe<S>> keyframes_from_eigen(
    std::span<const std::type_identity_t<S>> times,
    std::span<const Eigen::Matrix<std::type_identity_t<S>, 3, 3>> R) {
  if (times.size() != R.size()) {
    throw invalid_argument("keyframes_from_eigen: " + std::to_string(times.size()) + " times but " +
                           std::to_string(R.size()) + " matrices");
  }
  std::vector<BasicKeyframe<S>> keys;
  keys.reserve(R.size());
  for (std::size_t i = 0; i < R.size(); ++i) {
    try {
      keys.push_back(BasicKeyframe<S>{times[i], from_eigen<SO3<S>>(R[i])});
    } catch (const not_a_rotation& e) {
      throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
    }
  }
  return keys;
}

/// A spline sample in Eigen types of scalar S. `EigenSample` is the double one.
template <class S>
struct BasicEigenSample {
  S t = 0;
  Eigen::Quaternion<S> q;             ///< attitude, w >= 0 (see make_sign_continuous for streams)
  Eigen::Matrix<S, 3, 3> R;           ///< attitude as a matrix
  Eigen::Matrix<S, 3, 1> V, dV, ddV;  ///< body rates V, V', V''
  Eigen::Matrix<S, 3, 1> omega, domega, ddomega;  ///< world rates (world_rates.hpp)
};
using EigenSample = BasicEigenSample<double>;

/// A sample with members t, x, V, dV, ddV (rcubic::SplineSample, of any scalar S) in Eigen
/// types.
template <class Sample>
requires requires(const Sample& s) {
  s.t;
  s.x.quaternion();
  s.ddV;
}
BasicEigenSample<std::remove_cvref_t<decltype(std::declval<const Sample&>().t)>> to_eigen(
    const Sample& s) {
  using S = std::remove_cvref_t<decltype(s.t)>;
  const auto w = world_rates(s);
  return BasicEigenSample<S>{s.t,
                             to_eigen<Eigen::Quaternion<S>>(s.x),
                             to_eigen(s.x),
                             to_eigen(s.V),
                             to_eigen(s.dV),
                             to_eigen(s.ddV),
                             to_eigen(w.omega),
                             to_eigen(w.domega),
                             to_eigen(w.ddomega)};
}

}  // namespace rcubic
