#pragma once
// rcubic._core.knot_data and rcubic._core.spline_from_knot_data: a spline's knot data
// (rcubic::CubicSpline::knot_data, spline/knot_data.hpp) as numpy arrays and plain numbers,
// and the spline rebuilt from them without a solve (the GIL released), for the pickling of
// rcubic.RotationSpline (python/rcubic/_pickle.py). rcubic._core.pose_position_data and
// rcubic._core.pose_from_parts do the same for rcubic.PoseSpline: its position part as points,
// moments and end conditions (EuclideanCubicSpline's constructor from moments), joined to a
// rebuilt attitude. Every number crosses as a float64, so the rebuilt spline is the pickled
// one bit for bit.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <rcubic/spline.hpp>

#include "arrays.hpp"
#include "pose_binding.hpp"
#include "spline_binding.hpp"

namespace rcubic::python {

/// (n, 3) array of the vectors.
inline Output vector_rows(const std::vector<Vec3<double>>& v) {
  Output out = new_array({static_cast<py::ssize_t>(v.size()), 3});
  for (std::size_t i = 0; i < v.size(); ++i)
    store(out.mutable_data() + 3 * i, v[i]);
  return out;
}

/// The vectors of an (n, 3) array.
inline std::vector<Vec3<double>> rows_of(const Array& a, const char* name) {
  require_shape(a, {-1, 3}, name);
  std::vector<Vec3<double>> v(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = Vec3<double>{a.data()[3 * i], a.data()[3 * i + 1], a.data()[3 * i + 2]};
  return v;
}

/// The end condition called `kind` (EndCondition::name()) with velocity `V`.
inline EndCondition end_condition(const std::string& kind, const Array& V, const char* which) {
  const Vec3<double> v = vec3(V, which);
  using Kind = EndCondition::Kind;
  for (const Kind k : {Kind::natural, Kind::clamped, Kind::clamped_world, Kind::periodic}) {
    const EndCondition e{k, v};
    if (kind == e.name()) return e;
  }
  throw invalid_argument(std::string(which) + ": unknown end condition '" + kind +
                         "' (natural, clamped, clamped_world or periodic)");
}

/// (times (n+1,), rotations (n+1, 3, 3), V, dV, ddV (n, 3), start kind, start velocity (3,),
/// end kind, end velocity (3,), residual_tolerance, max_iterations, threads).
inline py::tuple knot_data(const SplineBinding& s) {
  const SplineKnotData d = s.spline().knot_data();
  Output times = new_array({static_cast<py::ssize_t>(d.times.size())});
  std::copy(d.times.begin(), d.times.end(), times.mutable_data());
  Output rotations = new_array({static_cast<py::ssize_t>(d.rotations.size()), 3, 3});
  for (std::size_t i = 0; i < d.rotations.size(); ++i)
    store(rotations.mutable_data() + 9 * i, d.rotations[i]);
  Output w0 = new_array({3}), w1 = new_array({3});
  store(w0.mutable_data(), d.start.V);
  store(w1.mutable_data(), d.end.V);
  return py::make_tuple(times, rotations, vector_rows(d.V), vector_rows(d.dV), vector_rows(d.ddV),
                        d.start.name(), w0, d.end.name(), w1, d.options.residual_tolerance,
                        d.options.max_iterations, d.options.threads);
}

/// The spline of knot_data's fields, checked and integrated by CubicSpline's constructor from
/// knot data (no solve). The matrices are taken as they are (that constructor checks them).
inline SplineBinding spline_from_knot_data(const Array& times_in, const Array& rotations,
                                           const Array& V, const Array& dV, const Array& ddV,
                                           const std::string& start, const Array& start_velocity,
                                           const std::string& end, const Array& end_velocity,
                                           double residual_tolerance, int max_iterations,
                                           int threads) {
  SplineKnotData d;
  d.times = times(times_in, "times");
  require_shape(rotations, {static_cast<py::ssize_t>(d.times.size()), 3, 3}, "rotations");
  d.rotations.resize(d.times.size());
  for (std::size_t i = 0; i < d.rotations.size(); ++i) {
    Mat3<double> m;
    std::copy(rotations.data() + 9 * i, rotations.data() + 9 * i + 9, m.m.begin());
    d.rotations[i] = SO3<double>::from_orthonormal_unchecked(m);
  }
  d.V = rows_of(V, "V");
  d.dV = rows_of(dV, "dV");
  d.ddV = rows_of(ddV, "ddV");
  d.start = end_condition(start, start_velocity, "start");
  d.end = end_condition(end, end_velocity, "end");
  d.options = SplineOptions{.residual_tolerance = residual_tolerance,
                            .max_iterations = max_iterations,
                            .threads = threads};
  py::gil_scoped_release release;
  Spline s(d);
  return SplineBinding(std::move(s), d.options);
}

/// The position end condition called `kind` (LinearEndCondition::name()) with velocity `v`.
inline LinearEndCondition linear_end_condition(const std::string& kind, const Array& v,
                                               const char* which) {
  const Vec3<double> velocity = vec3(v, which);
  using Kind = LinearEndCondition::Kind;
  for (const Kind k : {Kind::natural, Kind::clamped, Kind::periodic}) {
    const LinearEndCondition e{k, velocity};
    if (kind == e.name()) return e;
  }
  throw invalid_argument(std::string(which) + ": unknown position end condition '" + kind +
                         "' (natural, clamped or periodic)");
}

/// A pose spline's position part: (points (n+1, 3), moments (n+1, 3), start kind, start
/// velocity (3,), end kind, end velocity (3,)); the attitude's knot data come from
/// knot_data(pose.attitude()).
inline py::tuple pose_position_data(const PoseBinding& s) {
  const EuclideanCubicSpline<double>& p = s.spline().position();
  std::vector<Vec3<double>> points, moments;
  for (std::size_t i = 0; i <= p.segments(); ++i) {
    points.push_back(p.point(i));
    moments.push_back(p.moment(i));
  }
  Output v0 = new_array({3}), v1 = new_array({3});
  store(v0.mutable_data(), p.start_condition().v);
  store(v1.mutable_data(), p.end_condition().v);
  return py::make_tuple(vector_rows(points), vector_rows(moments), p.start_condition().name(), v0,
                        p.end_condition().name(), v1);
}

/// The pose spline of a rebuilt attitude and pose_position_data's fields, checked by
/// EuclideanCubicSpline's constructor from moments and PoseSpline's from parts (no solve).
inline PoseBinding pose_from_parts(const SplineBinding& attitude, const Array& points,
                                   const Array& moments, const std::string& start,
                                   const Array& start_velocity, const std::string& end,
                                   const Array& end_velocity) {
  const std::vector<Vec3<double>> p = rows_of(points, "points");
  const std::vector<Vec3<double>> m = rows_of(moments, "moments");
  const LinearEndCondition s = linear_end_condition(start, start_velocity, "position start");
  const LinearEndCondition e = linear_end_condition(end, end_velocity, "position end");
  py::gil_scoped_release release;
  const Spline& a = attitude.spline();
  Pose pose(a, EuclideanCubicSpline<double>(a.times(), p, m, s, e));
  return PoseBinding(std::move(pose), a.options());
}

inline void bind_knot_data(py::module_& m) {
  m.def("knot_data", &knot_data, py::arg("spline"));
  m.def("spline_from_knot_data", &spline_from_knot_data, py::arg("times"), py::arg("rotations"),
        py::arg("V"), py::arg("dV"), py::arg("ddV"), py::arg("start"), py::arg("start_velocity"),
        py::arg("end"), py::arg("end_velocity"), py::arg("residual_tolerance"),
        py::arg("max_iterations"), py::arg("threads"));
  m.def("pose_position_data", &pose_position_data, py::arg("pose"));
  m.def("pose_from_parts", &pose_from_parts, py::arg("attitude"), py::arg("points"),
        py::arg("moments"), py::arg("start"), py::arg("start_velocity"), py::arg("end"),
        py::arg("end_velocity"));
}

}  // namespace rcubic::python
