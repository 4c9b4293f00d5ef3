#pragma once
/// @file eigen_io.hpp
/// Keyframes from Eigen rotations, and spline samples as Eigen types (quaternion, matrix,
/// body and world rates).

#include <array>
#include <cstddef>
#include <span>
#include <string>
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
/// keyframes_from_quaternions (norm within 1e-6 of 1).
/// @throws as keyframes_from_quaternions.
inline std::vector<Keyframe> keyframes_from_eigen(std::span<const double> times,
                                                  std::span<const Eigen::Quaterniond> q) {
  std::vector<std::array<double, 4>> wxyz;
  wxyz.reserve(q.size());
  for (const auto& e : q)
    wxyz.push_back({e.w(), e.x(), e.y(), e.z()});
  return keyframes_from_quaternions(times, wxyz);
}

/// Keyframes from times and rotation matrices (checked as SO3::from_matrix, default
/// tolerance). @throws rcubic::invalid_argument if the sizes differ;
/// rcubic::not_a_rotation naming the keyframe.
inline std::vector<Keyframe> keyframes_from_eigen(std::span<const double> times,
                                                  std::span<const Eigen::Matrix3d> R) {
  if (times.size() != R.size()) {
    throw invalid_argument("keyframes_from_eigen: " + std::to_string(times.size()) + " times but " +
                           std::to_string(R.size()) + " matrices");
  }
  std::vector<Keyframe> keys;
  keys.reserve(R.size());
  for (std::size_t i = 0; i < R.size(); ++i) {
    try {
      keys.push_back(Keyframe{times[i], from_eigen<SO3<double>>(R[i])});
    } catch (const not_a_rotation& e) {
      throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
    }
  }
  return keys;
}

/// A spline sample in Eigen types.
struct EigenSample {
  double t = 0;
  Eigen::Quaterniond q;        ///< attitude, w >= 0 (see make_sign_continuous for streams)
  Eigen::Matrix3d R;           ///< attitude as a matrix
  Eigen::Vector3d V, dV, ddV;  ///< body rates V, V', V''
  Eigen::Vector3d omega, domega, ddomega;  ///< world rates (world_rates.hpp)
};

/// A sample with members t, x, V, dV, ddV (rcubic::SplineSample) in Eigen types.
template <class Sample>
requires requires(const Sample& s) {
  s.t;
  s.x.quaternion();
  s.ddV;
}
EigenSample to_eigen(const Sample& s) {
  const auto w = world_rates(s);
  return EigenSample{s.t,
                     to_eigen<Eigen::Quaterniond>(s.x),
                     to_eigen(s.x),
                     to_eigen(s.V),
                     to_eigen(s.dV),
                     to_eigen(s.ddV),
                     to_eigen(w.omega),
                     to_eigen(w.domega),
                     to_eigen(w.ddomega)};
}

}  // namespace rcubic
