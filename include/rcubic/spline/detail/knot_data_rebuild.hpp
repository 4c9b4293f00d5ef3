#pragma once
/// @file spline/detail/knot_data_rebuild.hpp
/// A spline's shooting problem, knot data and dense output from its BasicSplineKnotData,
/// without a Newton solve: the data are checked (sizes, finite numbers, increasing times,
/// rotation matrices, end conditions), mapped to the solver's time (spline/detail/
/// time_scale.hpp: exact for the rates, and the times map as the solve maps them), then every
/// segment is integrated from its knot data by the solver's final pass (shoot at the exact
/// FlowAccuracy, with the solve's number of threads: the same steps, so the same dense output bit
/// for bit), and the scaled residual of that pass (the solver's: rotations at the next keyframes, V
/// and V' continuity, the end conditions) must be within the tolerance.

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "../../so3.hpp"
#include "../../validate.hpp"
#include "../knot_data.hpp"
#include "newton_system.hpp"
#include "problem.hpp"
#include "segment_flow.hpp"
#include "shot.hpp"
#include "step_store.hpp"
#include "time_scale.hpp"

namespace rcubic::detail {

/// What a rebuild hands to CubicSpline.
template <class S>
struct RebuiltSpline {
  ShootingProblem<S> problem;      ///< knot times, keyframes and end conditions (solver's time)
  TimeScale<S> scale;              ///< the solver's time
  std::vector<KnotData<S>> knots;  ///< the knot data as the solver holds them (solver's time)
  StepStore<S> dense;              ///< the final pass's steps
  S residual;                      ///< its max-norm scaled residual (<= the tolerance)
};

/// Sizes, finite numbers, strictly increasing times, rotation matrices (orthonormal to 64
/// epsilon, det > 0: what SO3 holds, not a projection of something else) and consistent end
/// conditions. The options are checked by the caller (validate_options).
/// @throws rcubic::invalid_argument (rcubic::not_a_rotation for a rotation) naming the entry.
template <class S>
void check_knot_data(const char* who, const BasicSplineKnotData<S>& d) {
  const std::size_t keys = d.times.size();
  if (keys < 2) {
    throw invalid_argument(
        prefixed(who, "knot data need at least 2 knot times, got " + std::to_string(keys)));
  }
  const std::size_t n = keys - 1;
  auto require_size = [&](const char* name, std::size_t size, std::size_t expected) {
    if (size != expected) {
      throw invalid_argument(prefixed(who, "knot data with " + std::to_string(keys) +
                                               " knot times need " + std::to_string(expected) +
                                               " " + name + ", got " + std::to_string(size)));
    }
  };
  require_size("rotations", d.rotations.size(), keys);
  require_size("V", d.V.size(), n);
  require_size("V'", d.dV.size(), n);
  require_size("V''", d.ddV.size(), n);
  for (std::size_t i = 0; i < keys; ++i) {
    const std::string name = "times[" + std::to_string(i) + "]";
    require_finite(who, name.c_str(), d.times[i]);
    try {
      (void)SO3<S>::from_matrix(d.rotations[i].matrix(), S(64) * std::numeric_limits<S>::epsilon());
    } catch (const not_a_rotation& e) {
      throw not_a_rotation(prefixed(who, "rotations[" + std::to_string(i) + "]: " + e.what()));
    }
  }
  require_strictly_increasing(who, "knot times", "times", std::span<const S>(d.times));
  for (std::size_t i = 0; i < n; ++i) {
    auto require_finite_at = [&](std::string name, const Vec3<S>& v) {
      name += '[';
      name += std::to_string(i);
      name += ']';
      require_finite(who, name.c_str(), v);
    };
    require_finite_at("V", d.V[i]);
    require_finite_at("V'", d.dV[i]);
    require_finite_at("V''", d.ddV[i]);
  }
  if (d.start.is_periodic() != d.end.is_periodic()) {
    throw invalid_argument(prefixed(who, std::string("periodic ends must be periodic at both ends, "
                                                     "got ") +
                                             d.start.name() + " at the start and " + d.end.name() +
                                             " at the end"));
  }
  if (d.start.is_periodic() && !(d.rotations.front().matrix().m == d.rotations.back().matrix().m)) {
    throw invalid_argument(
        prefixed(who, "periodic knot data need the last rotation to be the first, exactly"));
  }
  if (d.start.is_clamped()) require_finite(who, "clamped start velocity", d.start.V);
  if (d.end.is_clamped()) require_finite(who, "clamped end velocity", d.end.V);
}

/// The spline of knot data `d` (checked by check_knot_data, options by the caller).
/// @throws rcubic::knot_data_mismatch naming the segment if a segment cannot be integrated or
///         the residual exceeds d.options.residual_tolerance.
template <class S>
RebuiltSpline<S> rebuild_from_knot_data(const char* who, const BasicSplineKnotData<S>& d) {
  check_knot_data(who, d);
  std::vector<S> tau;
  const TimeScale<S> scale = time_scale_of(who, d.times, tau);
  RebuiltSpline<S> out{
      ShootingProblem<S>(std::move(tau), d.rotations, in_solver_time(d.start, scale),
                         in_solver_time(d.end, scale)),
      scale,
      {},
      {},
      S(0)};
  const ShootingProblem<S>& pb = out.problem;
  const std::size_t n = pb.segments();
  out.knots.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.knots[i] = KnotData<S>{scale.to_solver(d.V[i], 1), scale.to_solver(d.dV[i], 2),
                               scale.to_solver(d.ddV[i], 3)};
  }
  Shot<S> shot;
  NewtonSystem<S>* no_system = nullptr;
  shoot(pb, out.knots, shot, no_system, &out.dense, FlowAccuracy<S>{}, d.options.threads);
  const std::size_t k = shot.worst_segment;
  const std::string segment = std::string(who) + ": the knot data are not a spline: segment " +
                              std::to_string(k) + " [" + describe("t", d.times[k]) + ", " +
                              describe(d.times[k + 1]) + "] ";
  if (!shot.ok) {
    throw knot_data_mismatch(segment + "cannot be integrated from its knot data", k,
                             std::numeric_limits<double>::infinity());
  }
  const S tol = static_cast<S>(d.options.residual_tolerance);
  if (!(shot.max_residual <= tol)) {
    throw knot_data_mismatch(
        segment +
            "misses its conditions (the next keyframe, V and V' continuity or an end condition) "
            "by a scaled residual of " +
            describe(static_cast<double>(shot.max_residual)) + " > tolerance " +
            describe(d.options.residual_tolerance),
        k, static_cast<double>(shot.max_residual));
  }
  out.residual = shot.max_residual;
  return out;
}

}  // namespace rcubic::detail
