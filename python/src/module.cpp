// The extension rcubic._core. The public Python API is the package python/rcubic, which checks
// and converts its arguments and calls these bindings.

#include <pybind11/pybind11.h>

#include <rcubic/version.hpp>

#include "errors.hpp"
#include "fit_binding.hpp"
#include "knot_data_binding.hpp"
#include "pose_binding.hpp"
#include "solve_binding.hpp"
#include "spline_binding.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "rcubic's C++ core (Riemannian cubics in SO(3)); import rcubic instead";
  rcubic::python::register_errors(m);
  rcubic::python::bind_spline(m);
  rcubic::python::bind_pose(m);
  rcubic::python::bind_solve(m);
  rcubic::python::bind_knot_data(m);
  rcubic::python::bind_fit(m);
  m.attr("__version__") = RCUBIC_VERSION_STRING;
}
