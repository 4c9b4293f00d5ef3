#pragma once
// The arguments of rcubic._core.Spline (and of each problem of _core.fit_splines) as the C++
// rcubic::SplineProblem: keyframes from times and rotation matrices, end conditions, options.
// Read with the GIL held (numpy buffers); the fit then runs without it.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <rcubic/spline.hpp>
#include <rcubic/spline/batch_fit.hpp>

#include "arrays.hpp"

namespace rcubic::python {

/// `times` (n,), `matrices` (n, 3, 3); a given `w0` / `w1` (3,) clamps that end, None leaves
/// it natural (body angular velocities, or world ones with `world_frame`); `periodic_start` /
/// `periodic_end` make that end periodic (then its velocity must be None). Whether periodic
/// ends are periodic at both ends is CubicSpline's check, not this one's.
/// @throws rcubic::invalid_argument for a wrong shape or a velocity at a periodic end,
///         rcubic::not_a_rotation naming the keyframe.
inline SplineProblem spline_problem(const Array& times_in, const Array& matrices,
                                    const std::optional<Array>& w0, const std::optional<Array>& w1,
                                    bool periodic_start, bool periodic_end, bool world_frame,
                                    double residual_tolerance, int max_iterations, int threads,
                                    bool globalise) {
  const std::vector<double> t = times(times_in, "times");
  require_shape(matrices, {static_cast<py::ssize_t>(t.size()), 3, 3}, "rotations");
  SplineProblem p;
  p.keyframes.resize(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    Mat3<double> m;
    for (std::size_t j = 0; j < 9; ++j)
      m.m[j] = matrices.data()[9 * i + j];
    try {
      p.keyframes[i] = Keyframe{t[i], SO3<double>::from_matrix(m)};
    } catch (const not_a_rotation& e) {
      throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
    }
  }
  // world_frame: w0, w1 are world angular velocities (EndCondition::clamped_world).
  auto end_condition = [world_frame](bool periodic, const std::optional<Array>& w, const char* name,
                                     const char* which) {
    if (periodic) {
      if (w) {
        throw invalid_argument(std::string("a periodic ") + which + " takes no velocity (" + name +
                               " must be None)");
      }
      return EndCondition::periodic();
    }
    if (!w) return EndCondition::natural();
    const Vec3<double> v = vec3(*w, name);
    return world_frame ? EndCondition::clamped_world(v) : EndCondition::clamped(v);
  };
  p.start = end_condition(periodic_start, w0, "w0", "start");
  p.end = end_condition(periodic_end, w1, "w1", "end");
  p.options = SplineOptions{.residual_tolerance = residual_tolerance,
                            .max_iterations = max_iterations,
                            .threads = threads,
                            .globalise = globalise};
  return p;
}

}  // namespace rcubic::python
