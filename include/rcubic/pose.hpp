#pragma once
/// @file pose.hpp
/// Pose splines on SO(3) x R^3 and their planning:
/// - pose/euclidean_spline.hpp: `EuclideanCubicSpline<S>`, the exact cubic spline in R^3
///   (natural, clamped, periodic ends; tridiagonal and cyclic solves, pose/detail/);
/// - pose/pose_spline.hpp: `PoseSpline<S>`, the attitude `CubicSpline<S>` and the position
///   spline through one set of keyframes, evaluated at a time or in batches;
/// - pose/linear_extrema.hpp: exact max |p'| and max |p''|, per segment and overall;
/// - pose/energy_gradient.hpp: the exact dJ/dt_i of J = J_att + J_pos / rho^2;
/// - pose/knot_times.hpp: `optimise_times` of that J with the length scale rho;
/// - pose/eigen_io.hpp: positions from Eigen, pose samples as Eigen types.
/// The planning functions of rcubic/planning.hpp take a pose spline as they take a CubicSpline:
/// the attitude extrema, sampling, and retiming with one time law for both parts under
/// `Limits` with max_speed and max_linear_acceleration too. docs/architecture.md ("Pose
/// splines") explains the design.

#include "planning.hpp"
#include "pose/eigen_io.hpp"
#include "pose/energy_gradient.hpp"
#include "pose/euclidean_spline.hpp"
#include "pose/knot_times.hpp"
#include "pose/linear_extrema.hpp"
#include "pose/pose_spline.hpp"
