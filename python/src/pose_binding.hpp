#pragma once
// rcubic._core.PoseSpline: rcubic::PoseSpline behind numpy arrays, with the pose planning API
// (rcubic/pose.hpp). As for the attitude spline (spline_binding.hpp), the fit, every batch
// evaluation and every planning call run with the GIL released.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <rcubic/pose.hpp>

#include "arrays.hpp"
#include "spline_binding.hpp"

namespace rcubic::python {

using Pose = rcubic::PoseSpline<double>;

/// One end of a pose spline from the Python arguments: `periodic` (then no velocity), or
/// natural parts unless a velocity clamps them (w: angular, body or world frame; v: linear,
/// world frame). Whether periodic ends are periodic at both ends is PoseSpline's check.
inline PoseEndCondition pose_end(bool periodic, const std::optional<Array>& w,
                                 const std::optional<Array>& v, bool world_frame,
                                 const char* w_name, const char* v_name, const char* which) {
  if (periodic) {
    if (w || v) {
      throw invalid_argument(std::string("a periodic ") + which + " takes no velocity (" + w_name +
                             " and " + v_name + " must be None)");
    }
    return PoseEndCondition::periodic();
  }
  PoseEndCondition e;
  if (w) {
    const Vec3<double> V = vec3(*w, w_name);
    e.attitude = world_frame ? EndCondition::clamped_world(V) : EndCondition::clamped(V);
  }
  if (v) e.position = LinearEndCondition::clamped(vec3(*v, v_name));
  return e;
}

class PoseBinding {
 public:
  /// `times` (n,), `matrices` (n, 3, 3), `positions` (n, 3); w0/w1 clamp the attitude at that
  /// end, v0/v1 the position (None: natural); `periodic_start` / `periodic_end` close both
  /// parts at that end.
  PoseBinding(const Array& times_in, const Array& matrices, const Array& positions_in,
              const std::optional<Array>& w0, const std::optional<Array>& w1,
              const std::optional<Array>& v0, const std::optional<Array>& v1, bool periodic_start,
              bool periodic_end, bool world_frame, double residual_tolerance, int max_iterations,
              int threads) {
    const std::vector<double> t = times(times_in, "times");
    require_shape(matrices, {static_cast<py::ssize_t>(t.size()), 3, 3}, "rotations");
    require_shape(positions_in, {static_cast<py::ssize_t>(t.size()), 3}, "positions");
    std::vector<Keyframe> keys(t.size());
    std::vector<Vec3<double>> p(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      Mat3<double> m;
      for (std::size_t j = 0; j < 9; ++j)
        m.m[j] = matrices.data()[9 * i + j];
      try {
        keys[i] = Keyframe{t[i], SO3<double>::from_matrix(m)};
      } catch (const not_a_rotation& e) {
        throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
      }
      const double* q = positions_in.data() + 3 * i;
      p[i] = Vec3<double>{q[0], q[1], q[2]};
    }
    const PoseEndCondition start =
        pose_end(periodic_start, w0, v0, world_frame, "w0", "v0", "start");
    const PoseEndCondition end = pose_end(periodic_end, w1, v1, world_frame, "w1", "v1", "end");
    options_ = SplineOptions{.residual_tolerance = residual_tolerance,
                             .max_iterations = max_iterations,
                             .threads = threads};
    py::gil_scoped_release release;
    spline_.emplace(keys, p, start, end, options_);
  }

  PoseBinding(Pose&& spline, const SplineOptions& options)
      : spline_(std::move(spline)), options_(options) {}

  [[nodiscard]] const Pose& spline() const { return *spline_; }

  /// (m,) times -> ((m, 4) quaternions scalar last, sign-continuous in the order given
  /// (QuaternionStream), (m, 3) positions) for order 0;
  /// ((m, 3) angular, (m, 3) linear) rates for orders 1 and 2, in the body frame (V, x^T p';
  /// V', x^T p'') or the world frame (x V, p'; x V', p'').
  [[nodiscard]] std::pair<Output, Output> evaluate(const Array& t_in, int order, bool world) const {
    if (order < 0 || order > 2) {
      throw invalid_argument("order must be 0, 1 or 2, got " + std::to_string(order));
    }
    const std::vector<double> t = times(t_in, "times");
    const auto m = static_cast<py::ssize_t>(t.size());
    Output a =
        new_array(order == 0 ? std::vector<py::ssize_t>{m, 4} : std::vector<py::ssize_t>{m, 3});
    Output b = new_array({m, 3});
    double* pa = a.mutable_data();
    double* pb = b.mutable_data();
    {
      py::gil_scoped_release release;
      std::vector<PoseSample> chunk(std::min(kChunk, t.size()));
      QuaternionStream stream;
      for (std::size_t i = 0; i < t.size(); i += kChunk) {
        const std::size_t n = std::min(kChunk, t.size() - i);
        const auto samples = std::span(chunk).first(n);
        spline_->evaluate(std::span<const double>(t).subspan(i, n), samples);
        if (order == 0) stream.write(std::span<const PoseSample>(samples), pa + 4 * i);
        for (std::size_t k = 0; k < n; ++k) {
          const PoseSample& s = chunk[k];
          const std::size_t j = i + k;
          if (order == 0) {
            store(pb + 3 * j, s.p);
            continue;
          }
          const auto w = world_rates(s);
          const auto body = linear_body_rates(s);
          if (order == 1) {
            store(pa + 3 * j, world ? w.omega : s.V);
            store(pb + 3 * j, world ? s.dp : body.velocity);
          } else {
            store(pa + 3 * j, world ? w.domega : s.dV);
            store(pb + 3 * j, world ? s.ddp : body.acceleration);
          }
        }
      }
    }
    return {std::move(a), std::move(b)};
  }

  /// Exact maxima over [t_0, t_n] (planning/extrema.hpp, pose/linear_extrema.hpp).
  [[nodiscard]] ExtremumTuple max_rate() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_rate(*spline_));
  }
  [[nodiscard]] ExtremumTuple max_acceleration() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_acceleration(*spline_));
  }
  [[nodiscard]] ExtremumTuple max_speed() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_speed(*spline_));
  }
  [[nodiscard]] ExtremumTuple max_linear_acceleration() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_linear_acceleration(*spline_));
  }

  /// Retimed to the limits with one time law for both parts, uniformly or per interval, with
  /// the report (RetimingReport, spline_binding.hpp).
  [[nodiscard]] std::pair<PoseBinding, RetimingReport> retimed(std::optional<double> rate,
                                                               std::optional<double> accel,
                                                               std::optional<double> speed,
                                                               std::optional<double> linear_accel,
                                                               bool uniform) const {
    const Limits limits{.max_rate = rate,
                        .max_acceleration = accel,
                        .max_speed = speed,
                        .max_linear_acceleration = linear_accel};
    py::gil_scoped_release release;
    auto r = uniform ? retimed_uniform(*spline_, limits, std::nullopt, options_)
                     : rcubic::retimed(*spline_, limits, std::nullopt,
                                       RetimeOptions{.spline = options_});
    RetimingReport report{std::move(r.factors), r.uniform_duration, r.iterations, r.converged};
    return {PoseBinding(std::move(r.spline), options_), std::move(report)};
  }

  /// Interior knot times moved to minimise J = J_att + J_pos / rho^2 (pose/knot_times.hpp);
  /// t_0, t_n, the keyframes and both parts' end conditions kept.
  /// The report: time_optimisation_values (spline_binding.hpp).
  [[nodiscard]] std::pair<PoseBinding, py::tuple> optimise_times(double length_scale,
                                                                 double gradient_tolerance,
                                                                 int max_iterations) const {
    const TimeOptimisationOptions options{.gradient_tolerance = gradient_tolerance,
                                          .max_iterations = max_iterations};
    std::optional<TimeOptimisation<Pose>> r;
    {
      py::gil_scoped_release release;
      r.emplace(rcubic::optimise_times(*spline_, length_scale, options));
    }
    py::tuple report = time_optimisation_values(*r);
    return {PoseBinding(std::move(r->spline), options.spline), std::move(report)};
  }

  /// dJ/dt_i of J = J_att + J_pos / rho^2 at the interior knots (pose/energy_gradient.hpp).
  [[nodiscard]] std::vector<double> energy_gradient(double length_scale) const {
    py::gil_scoped_release release;
    return rcubic::energy_gradient(*spline_, length_scale);
  }

  /// The attitude part as the module's Spline (a copy).
  [[nodiscard]] SplineBinding attitude() const {
    return SplineBinding(CubicSpline<double>(spline_->attitude()), options_);
  }

 private:
  std::optional<Pose> spline_;
  SplineOptions options_{};
};

inline void bind_pose(py::module_& m) {
  py::class_<PoseBinding>(m, "PoseSpline",
                          "A pose spline: attitude and position through one set of keyframes "
                          "(rcubic::PoseSpline); use rcubic.PoseSpline.")
      .def(py::init<const Array&, const Array&, const Array&, const std::optional<Array>&,
                    const std::optional<Array>&, const std::optional<Array>&,
                    const std::optional<Array>&, bool, bool, bool, double, int, int>(),
           py::arg("times"), py::arg("matrices"), py::arg("positions"), py::arg("w0") = py::none(),
           py::arg("w1") = py::none(), py::arg("v0") = py::none(), py::arg("v1") = py::none(),
           py::arg("periodic_start") = false, py::arg("periodic_end") = false,
           py::arg("world_frame") = false,
           py::arg("residual_tolerance") = SplineOptions{}.residual_tolerance,
           py::arg("max_iterations") = SplineOptions{}.max_iterations,
           py::arg("threads") = SplineOptions{}.threads)
      .def("evaluate", &PoseBinding::evaluate, py::arg("times"), py::arg("order"),
           py::arg("world") = false)
      .def("max_rate", &PoseBinding::max_rate)
      .def("max_acceleration", &PoseBinding::max_acceleration)
      .def("max_speed", &PoseBinding::max_speed)
      .def("max_linear_acceleration", &PoseBinding::max_linear_acceleration)
      .def("retimed", &PoseBinding::retimed, py::arg("max_rate"), py::arg("max_acceleration"),
           py::arg("max_speed"), py::arg("max_linear_acceleration"), py::arg("uniform"))
      .def("optimise_times", &PoseBinding::optimise_times, py::arg("length_scale"),
           py::arg("gradient_tolerance"), py::arg("max_iterations"))
      .def("energy_gradient", &PoseBinding::energy_gradient, py::arg("length_scale"))
      .def("attitude", &PoseBinding::attitude)
      .def(
          "energy", [](const PoseBinding& s, double rho) { return s.spline().energy(rho); },
          py::arg("length_scale"))
      .def_property_readonly("attitude_energy",
                             [](const PoseBinding& s) { return s.spline().attitude_energy(); })
      .def_property_readonly("position_energy",
                             [](const PoseBinding& s) { return s.spline().position_energy(); })
      .def_property_readonly("times",
                             [](const PoseBinding& s) { return array_of(s.spline().times()); });
}

}  // namespace rcubic::python
