#pragma once
// rcubic._core.Spline: rcubic::CubicSpline behind numpy arrays. The fit and every batch
// evaluation run with the GIL released, one C++ loop over the times.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <rcubic/spline.hpp>

#include "arrays.hpp"

namespace rcubic::python {

/// The one name of the spline type in the module (CubicSpline becomes a template later).
using Spline = rcubic::CubicSpline<>;
/// What Spline::evaluate returns (x, V, dV at one time), named after it rather than by type.
using Sample = decltype(std::declval<const Spline&>().evaluate(0.0));

/// Which derivative `rates` returns, and in which frame.
struct RateRequest {
  int order;   ///< 1: angular velocity, 2: angular acceleration
  bool world;  ///< false: body frame (V, V'); true: world frame (x V, x V')
};

/// omega = x V and omega' = x V' in the world frame: (x V)' = x' V + x V' = x (V x V) + x V'.
inline Vec3<double> world_rate(const Sample& s, int order) {
  return s.x.matrix() * (order == 1 ? s.V : s.dV);
}

class SplineBinding {
 public:
  /// `times` (n,), `matrices` (n, 3, 3); a given `w0` / `w1` (3,) clamps that end, None leaves
  /// it natural.
  SplineBinding(const Array& times_in, const Array& matrices, const std::optional<Array>& w0,
                const std::optional<Array>& w1, double tolerance, int max_iterations) {
    const std::vector<double> t = times(times_in, "times");
    require_shape(matrices, {static_cast<py::ssize_t>(t.size()), 3, 3}, "rotations");
    std::vector<Keyframe> keys(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      Mat3<double> m;
      for (std::size_t j = 0; j < 9; ++j)
        m.m[j] = matrices.data()[9 * i + j];
      try {
        keys[i] = Keyframe{t[i], SO3<double>::from_matrix(m)};
      } catch (const not_a_rotation& e) {
        throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
      }
    }
    const EndCondition start =
        w0 ? EndCondition::clamped(vec3(*w0, "w0")) : EndCondition::natural();
    const EndCondition end = w1 ? EndCondition::clamped(vec3(*w1, "w1")) : EndCondition::natural();
    const SplineOptions options{tolerance, max_iterations};
    py::gil_scoped_release release;
    spline_.emplace(keys, start, end, options);
  }

  [[nodiscard]] const Spline& spline() const { return *spline_; }

  /// (m,) times -> (m, 4) unit quaternions, scalar LAST (scipy's order), w >= 0.
  [[nodiscard]] Output quaternions(const Array& t_in) const {
    return evaluate(t_in, {4}, [](const Sample& s, double* out) {
      const auto q = s.x.quaternion();
      out[0] = q[1];
      out[1] = q[2];
      out[2] = q[3];
      out[3] = q[0];
    });
  }

  /// (m,) times -> (m, 3, 3) rotation matrices.
  [[nodiscard]] Output matrices(const Array& t_in) const {
    return evaluate(t_in, {3, 3}, [](const Sample& s, double* out) { store(out, s.x); });
  }

  /// (m,) times -> (m, 3): the angular velocity (order 1) or acceleration (order 2), in the
  /// body frame (V, V') or the world frame (x V, x V').
  [[nodiscard]] Output rates(const Array& t_in, int order, bool world) const {
    if (order != 1 && order != 2) {
      throw invalid_argument("rates: order must be 1 or 2, got " + std::to_string(order));
    }
    return evaluate(t_in, {3}, [order, world](const Sample& s, double* out) {
      store(out, world ? world_rate(s, order) : (order == 1 ? s.V : s.dV));
    });
  }

 private:
  template <class Write>
  Output evaluate(const Array& t_in, std::vector<py::ssize_t> item_shape, Write write) const {
    const std::vector<double> t = times(t_in, "times");
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(t.size())};
    py::ssize_t item = 1;
    for (const auto d : item_shape) {
      shape.push_back(d);
      item *= d;
    }
    Output out = new_array(shape);
    double* p = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < t.size(); ++i)
        write(spline_->evaluate(t[i]), p + static_cast<std::size_t>(item) * i);
    }
    return out;
  }

  std::optional<Spline> spline_;
};

inline void bind_spline(py::module_& m) {
  py::class_<SplineBinding>(m, "Spline",
                            "The Riemannian cubic spline through keyframes (rcubic::CubicSpline); "
                            "use rcubic.RotationSpline.")
      .def(py::init<const Array&, const Array&, const std::optional<Array>&,
                    const std::optional<Array>&, double, int>(),
           py::arg("times"), py::arg("matrices"), py::arg("w0") = py::none(),
           py::arg("w1") = py::none(), py::arg("tolerance") = SplineOptions{}.tolerance,
           py::arg("max_iterations") = SplineOptions{}.max_iterations)
      .def("quaternions", &SplineBinding::quaternions, py::arg("times"))
      .def("matrices", &SplineBinding::matrices, py::arg("times"))
      .def("rates", &SplineBinding::rates, py::arg("times"), py::arg("order"),
           py::arg("world") = false)
      .def_property_readonly("energy", [](const SplineBinding& s) { return s.spline().energy(); })
      .def_property_readonly("iterations",
                             [](const SplineBinding& s) { return s.spline().iterations(); })
      .def_property_readonly("residual",
                             [](const SplineBinding& s) { return s.spline().residual(); })
      .def_property_readonly("times", [](const SplineBinding& s) {
        const auto t = s.spline().times();
        Output out = new_array({static_cast<py::ssize_t>(t.size())});
        std::copy(t.begin(), t.end(), out.mutable_data());
        return out;
      });
}

}  // namespace rcubic::python
