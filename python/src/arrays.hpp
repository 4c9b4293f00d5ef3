#pragma once
// numpy buffers in and out of the rcubic module. Every array argument arrives as a C-contiguous
// float64 array (pybind11 converts, copying only when it must) and its shape is checked here
// before any element is read; results are allocated as numpy arrays and filled in place.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/so3.hpp>
#include <rcubic/vec3.hpp>

namespace rcubic::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Output = py::array_t<double>;

/// "(a, b, ...)" as Python prints a shape; a negative extent is printed as n.
inline std::string format_shape(const std::vector<py::ssize_t>& shape) {
  std::ostringstream os;
  os << '(';
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i) os << ", ";
    if (shape[i] < 0) {
      os << 'n';
    } else {
      os << shape[i];
    }
  }
  os << (shape.size() == 1 ? ",)" : ")");
  return os.str();
}

/// Throws rcubic::invalid_argument unless `a` has the given shape (-1: any length).
inline void require_shape(const Array& a, std::vector<py::ssize_t> shape, const char* name) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t i = 0; ok && i < shape.size(); ++i)
    ok = shape[i] < 0 || a.shape(static_cast<py::ssize_t>(i)) == shape[i];
  if (!ok) {
    throw invalid_argument(std::string(name) + " must have shape " + format_shape(shape) +
                           ", got " +
                           format_shape(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim())));
  }
}

/// A (3,) array as a Vec3.
inline Vec3<double> vec3(const Array& a, const char* name) {
  require_shape(a, {3}, name);
  const double* p = a.data();
  return Vec3<double>{p[0], p[1], p[2]};
}

/// A (3, 3) array as a checked rotation (rcubic::not_a_rotation otherwise).
inline SO3<double> rotation(const Array& a, const char* name) {
  require_shape(a, {3, 3}, name);
  Mat3<double> m;
  for (std::size_t i = 0; i < 9; ++i)
    m.m[i] = a.data()[i];
  try {
    return SO3<double>::from_matrix(m);
  } catch (const not_a_rotation& e) {
    throw not_a_rotation(std::string(name) + ": " + e.what());
  }
}

/// A (n,) array of times, copied (so that the GIL can be released while it is read).
inline std::vector<double> times(const Array& a, const char* name) {
  require_shape(a, {-1}, name);
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

inline Output new_array(std::vector<py::ssize_t> shape) {
  return Output(shape);
}

/// A (n,) array holding `values` (knot times).
inline Output array_of(std::span<const double> values) {
  Output out = new_array({static_cast<py::ssize_t>(values.size())});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

inline void store(double* out, const Vec3<double>& v) noexcept {
  out[0] = v[0];
  out[1] = v[1];
  out[2] = v[2];
}

inline void store(double* out, const SO3<double>& x) noexcept {
  for (std::size_t i = 0; i < 9; ++i)
    out[i] = x.matrix().m[i];
}

}  // namespace rcubic::python
