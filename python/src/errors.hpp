#pragma once
// rcubic's exceptions as Python exceptions, each with the C++ message:
//   invalid_argument (and its not_a_rotation), degenerate_input  -> ValueError
//   convergence_error                                             -> rcubic.ConvergenceError
//                                                                    (a RuntimeError)
//   every other rcubic::error (solver_error, integration_error,
//   undefined_frame)                                              -> RuntimeError

#include <pybind11/pybind11.h>

#include <exception>
#include <stdexcept>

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

/// The Python exception object the translators above make of `error` (a C++ exception caught
/// earlier, e.g. in a batch fit): it is rethrown inside a call from C++ into a bound function,
/// whose dispatcher translates it, and comes back as error_already_set. Needs the GIL.
inline py::object python_exception(const std::exception_ptr& error) {
  const py::cpp_function rethrow([error]() { std::rethrow_exception(error); });
  try {
    rethrow();
  } catch (py::error_already_set& e) {
    return e.value();
  }
  throw std::logic_error("python_exception: the rethrow returned");
}

}  // namespace rcubic::python
