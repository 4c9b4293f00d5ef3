#pragma once
// rcubic._core.fit_splines: many splines fitted by rcubic::try_fit_splines / fit_splines
// (spline/batch_fit.hpp) on C++ threads with the GIL released. The problems' arrays are read
// first, with the GIL (spline_problem); a problem that cannot be read, or whose fit fails, is
// given back as the Python exception object its error translates to (errors.hpp), in its
// place. python/rcubic/_fit.py is the public function around it.

#include <pybind11/pybind11.h>

#include <cstddef>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/spline/batch_fit.hpp>

#include "arrays.hpp"
#include "errors.hpp"
#include "spline_binding.hpp"
#include "spline_problem.hpp"

namespace rcubic::python {

/// spline_problem of one argument tuple (times, matrices, w0, w1, periodic_start,
/// periodic_end, world_frame, residual_tolerance, max_iterations, threads, globalise), w0 and
/// w1 None or arrays.
inline SplineProblem problem_of(const py::handle& item) {
  const auto a = item.cast<py::tuple>();
  if (a.size() != 11) {
    throw invalid_argument("fit_splines: a problem is 11 arguments, got " +
                           std::to_string(a.size()));
  }
  auto optional_array = [](const py::handle& h) {
    return h.is_none() ? std::optional<Array>() : std::optional<Array>(h.cast<Array>());
  };
  return spline_problem(a[0].cast<Array>(), a[1].cast<Array>(), optional_array(a[2]),
                        optional_array(a[3]), a[4].cast<bool>(), a[5].cast<bool>(),
                        a[6].cast<bool>(), a[7].cast<double>(), a[8].cast<int>(), a[9].cast<int>(),
                        a[10].cast<bool>());
}

/// `problems`: a list of argument tuples (problem_of) or None (left out). Returns a list of
/// the same length: a Spline, the exception object of a problem that failed, or None (left
/// out, or not started). With `stop_at_failure` (fit_splines' behaviour) nothing is read or
/// fitted after the first problem that cannot be read, and no fit is started after a failed
/// one, so the lowest failed index is the first exception in the list; otherwise
/// (try_fit_splines) every problem is fitted.
inline py::list fit_splines(const py::list& problems, int threads, bool stop_at_failure) {
  py::list out;
  for (std::size_t i = 0; i < problems.size(); ++i)
    out.append(py::none());
  std::vector<SplineProblem> batch;
  std::vector<std::size_t> index;  // batch[k] is problems[index[k]]
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (problems[i].is_none()) continue;
    try {
      batch.push_back(problem_of(problems[i]));
      index.push_back(i);
    } catch (...) {
      out[i] = python_exception(std::current_exception());
      if (stop_at_failure) break;
    }
  }
  const BatchFitOptions options{.threads = threads};
  std::vector<FitResult> results;
  std::optional<std::pair<std::size_t, std::exception_ptr>> failure;
  {
    py::gil_scoped_release release;
    if (stop_at_failure) {
      try {
        for (Spline& s : rcubic::fit_splines<double>(batch, options))
          results.emplace_back(std::move(s));
      } catch (const batch_error& e) {
        failure.emplace(e.index(), e.cause());
      }
    } else {
      results = try_fit_splines<double>(batch, options);
    }
  }
  if (failure) {
    out[index[failure->first]] = python_exception(failure->second);
    return out;
  }
  for (std::size_t k = 0; k < results.size(); ++k) {
    if (results[k].ok()) {
      Spline s = std::move(results[k]).spline();
      const SplineOptions o = s.options();
      out[index[k]] = py::cast(SplineBinding(std::move(s), o));
    } else {
      out[index[k]] = python_exception(results[k].error());
    }
  }
  return out;
}

inline void bind_fit(py::module_& m) {
  m.def("fit_splines", &fit_splines, py::arg("problems"), py::arg("threads"),
        py::arg("stop_at_failure"));
}

}  // namespace rcubic::python
