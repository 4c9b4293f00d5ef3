#pragma once
// rcubic's exceptions as Python exceptions, each with the C++ message:
//   invalid_argument (and its not_a_rotation), degenerate_input  -> ValueError
//   convergence_error                                             -> rcubic.ConvergenceError
//                                                                    (a RuntimeError)
//   every other rcubic::error (solver_error, integration_error,
//   undefined_frame)                                              -> RuntimeError

#include <pybind11/pybind11.h>

#include <rcubic/error.hpp>

namespace rcubic::python {

namespace py = pybind11;

inline void register_errors(py::module_& m) {
  // register_exception's translator is tried before the one below, which is registered first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const degenerate_input& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::register_exception<convergence_error>(m, "ConvergenceError", PyExc_RuntimeError);
}

}  // namespace rcubic::python
