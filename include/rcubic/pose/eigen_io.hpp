#pragma once
/// @file pose/eigen_io.hpp
/// Pose keyframe positions from Eigen vectors, and pose samples as Eigen types (the attitude
/// as planning/eigen_io.hpp's EigenSample, with the position part in the world and body frames).

#include <span>
#include <vector>

#include <Eigen/Core>

#include "../eigen.hpp"
#include "../planning/eigen_io.hpp"
#include "../vec3.hpp"
#include "pose_spline.hpp"

namespace rcubic {

/// Positions p_i from Eigen vectors (for PoseSpline's constructor; checked there).
inline std::vector<Vec3<double>> positions_from_eigen(std::span<const Eigen::Vector3d> p) {
  std::vector<Vec3<double>> r;
  r.reserve(p.size());
  for (const auto& v : p)
    r.push_back(Vec3<double>{v.x(), v.y(), v.z()});
  return r;
}

/// A pose sample in Eigen types.
struct EigenPoseSample {
  EigenSample attitude;               ///< t, attitude, body and world angular rates
  Eigen::Vector3d p, dp, ddp, dddp;   ///< position and its derivatives, world frame
  Eigen::Vector3d body_dp, body_ddp;  ///< x^T p', x^T p'' (body frame)
};

/// A PoseSample in Eigen types.
inline EigenPoseSample to_eigen(const PoseSample& s) {
  const auto b = linear_body_rates(s);
  return EigenPoseSample{to_eigen(static_cast<const CubicState<double>&>(s)),
                         to_eigen(s.p),
                         to_eigen(s.dp),
                         to_eigen(s.ddp),
                         to_eigen(s.dddp),
                         to_eigen(b.velocity),
                         to_eigen(b.acceleration)};
}

}  // namespace rcubic
