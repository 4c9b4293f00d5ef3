#pragma once
// rcubic._core.solve and rcubic._core.NearlyGeodesic: cubics from initial data (t0, V, V', V'',
// x0), evaluated at a numpy array of times in one C++ loop with the GIL released.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/geometric.hpp>
#include <rcubic/lie_quadratic.hpp>
#ifdef RCUBIC_WITH_CVODE
#include <rcubic/integrators/cvode.hpp>
#endif

#include "arrays.hpp"

namespace rcubic::python {

/// The one call of the CVODE integrator in the module.
#ifdef RCUBIC_WITH_CVODE
inline CvodeSolution cvode_solution(const LieQuadratic<double>& lq, const SO3<double>& x0,
                                    const std::vector<double>& t, double rtol, double atol) {
  CvodeOptions options;
  options.rtol = rtol;
  options.atol = atol;
  return solve_cvode(lq, x0, t, options);
}
#endif

/// (x (m, 3, 3), V, V', V'' (m, 3)) at the m times.
struct Trajectory {
  Output x, V, dV, ddV;

  explicit Trajectory(std::size_t m)
      : x(new_array({static_cast<py::ssize_t>(m), 3, 3})),
        V(new_array({static_cast<py::ssize_t>(m), 3})),
        dV(new_array({static_cast<py::ssize_t>(m), 3})),
        ddV(new_array({static_cast<py::ssize_t>(m), 3})) {}

  /// Raw pointers, taken with the GIL held, for the loop that runs without it.
  struct Sink {
    double *x, *V, *dV, *ddV;
    void put(std::size_t i, const SO3<double>& xi, const Vec3<double>& Vi, const Vec3<double>& dVi,
             const Vec3<double>& ddVi) const noexcept {
      store(x + 9 * i, xi);
      store(V + 3 * i, Vi);
      store(dV + 3 * i, dVi);
      store(ddV + 3 * i, ddVi);
    }
  };
  Sink sink() {
    return {x.mutable_data(), V.mutable_data(), dV.mutable_data(), ddV.mutable_data()};
  }
  py::tuple tuple() const { return py::make_tuple(x, V, dV, ddV); }
};

template <class Samples>
void copy_samples(const Samples& samples, Trajectory::Sink sink) {
  for (std::size_t i = 0; i < samples.size(); ++i)
    sink.put(i, samples[i].x, samples[i].V, samples[i].dV, samples[i].ddV);
}

/// Fills `sink` with the solution by `method` (GIL released by the caller).
inline void run(const std::string& method, const LieQuadratic<double>& lq, const SO3<double>& x0,
                const std::vector<double>& t, double rtol, double atol, Trajectory::Sink sink) {
  if (method == "geometric") {
    GeometricAdaptiveOptions<double> options;
    options.rtol = rtol;
    options.atol = atol;
    copy_samples(solve_geometric_adaptive<double>(lq, x0, t, options).samples, sink);
  } else if (method == "approx") {
    const NearlyGeodesic<double> ng(lq, x0);
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Vec3Jet<double> v = ng.V2_jet(t[i]);
      sink.put(i, ng.x(t[i]), v[0], v[1], v[2]);
    }
  } else {
#ifdef RCUBIC_WITH_CVODE
    copy_samples(cvode_solution(lq, x0, t, rtol, atol).samples, sink);
#else
    (void)rtol;
    (void)atol;
#endif
  }
}

/// method "cvode" | "geometric" (adaptive RKMK4) | "approx" (x^ and V^2 of Theorems 3-4).
inline py::tuple solve(const std::string& method, double t0, const Array& V, const Array& dV,
                       const Array& ddV, const Array& x0_in, const Array& times_in, double rtol,
                       double atol) {
  const LieQuadratic<double> lq(t0, vec3(V, "V"), vec3(dV, "dV"), vec3(ddV, "ddV"));
  const SO3<double> x0 = rotation(x0_in, "x0");
  const std::vector<double> t = times(times_in, "times");
  if (method != "cvode" && method != "geometric" && method != "approx") {
    throw invalid_argument("solve: method must be 'cvode', 'geometric' or 'approx', got '" +
                           method + "'");
  }
#ifndef RCUBIC_WITH_CVODE
  if (method == "cvode") throw invalid_argument("solve: rcubic was built without CVODE");
#endif
  Trajectory out(t.size());
  const Trajectory::Sink sink = out.sink();
  {
    py::gil_scoped_release release;
    run(method, lq, x0, t, rtol, atol, sink);
  }
  return out.tuple();
}

/// The approximants of the cubic with initial data (t0, V, V', V'') and x(t0) = x0, about D
/// (default V(t0)).
class NearlyGeodesicBinding {
 public:
  NearlyGeodesicBinding(double t0, const Array& V, const Array& dV, const Array& ddV,
                        const Array& x0, const std::optional<Array>& D)
      : ng_(make(LieQuadratic<double>(t0, vec3(V, "V"), vec3(dV, "dV"), vec3(ddV, "ddV")),
                 rotation(x0, "x0"), D)) {}

  /// V^1 (Theorem 2) or V^2 (Theorem 3) and its derivative of the given order (0..3) at each
  /// time: (m, 3).
  [[nodiscard]] Output velocity(int which, const Array& t_in, int order) const {
    if (order < 0 || order > 3) {
      throw invalid_argument("order must be 0, 1, 2 or 3, got " + std::to_string(order));
    }
    const std::vector<double> t = times(t_in, "times");
    Output out = new_array({static_cast<py::ssize_t>(t.size()), 3});
    double* p = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < t.size(); ++i)
        store(p + 3 * i, (which == 1 ? ng_.V1_jet(t[i]) : ng_.V2_jet(t[i]))[order]);
    }
    return out;
  }

  /// x^ (Theorem 4) at each time: (m, 3, 3).
  [[nodiscard]] Output x(const Array& t_in) const {
    const std::vector<double> t = times(t_in, "times");
    Output out = new_array({static_cast<py::ssize_t>(t.size()), 3, 3});
    double* p = out.mutable_data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < t.size(); ++i)
        store(p + 9 * i, ng_.x(t[i]));
    }
    return out;
  }

  /// (velocity (m,), attitude (m,)): NearlyGeodesic::error_estimate at each time.
  [[nodiscard]] py::tuple error_estimate(const Array& t_in) const {
    const std::vector<double> t = times(t_in, "times");
    Output velocity = new_array({static_cast<py::ssize_t>(t.size())});
    Output attitude = new_array({static_cast<py::ssize_t>(t.size())});
    double *pv = velocity.mutable_data(), *pa = attitude.mutable_data();
    {
      py::gil_scoped_release release;
      for (std::size_t i = 0; i < t.size(); ++i) {
        const ApproximationError<double> e = ng_.error_estimate(t[i]);
        pv[i] = e.velocity;
        pa[i] = e.attitude;
      }
    }
    return py::make_tuple(velocity, attitude);
  }

  [[nodiscard]] const NearlyGeodesic<double>& get() const noexcept { return ng_; }

 private:
  static NearlyGeodesic<double> make(const LieQuadratic<double>& lq, const SO3<double>& x0,
                                     const std::optional<Array>& D) {
    return D ? NearlyGeodesic<double>(lq, x0, vec3(*D, "D")) : NearlyGeodesic<double>(lq, x0);
  }

  NearlyGeodesic<double> ng_;
};

inline void bind_solve(py::module_& m) {
  m.def("solve", &solve, py::arg("method"), py::arg("t0"), py::arg("V"), py::arg("dV"),
        py::arg("ddV"), py::arg("x0"), py::arg("times"), py::arg("rtol"), py::arg("atol"),
        "(x, V, dV, ddV) at the times; use rcubic.solve.");
  m.attr("has_cvode") =
#ifdef RCUBIC_WITH_CVODE
      true;
#else
      false;
#endif
  py::class_<NearlyGeodesicBinding>(m, "NearlyGeodesic", "use rcubic.NearlyGeodesic")
      .def(py::init<double, const Array&, const Array&, const Array&, const Array&,
                    const std::optional<Array>&>(),
           py::arg("t0"), py::arg("V"), py::arg("dV"), py::arg("ddV"), py::arg("x0"),
           py::arg("D") = py::none())
      .def("V1", [](const NearlyGeodesicBinding& b, const Array& t,
                    int order) { return b.velocity(1, t, order); })
      .def("V2", [](const NearlyGeodesicBinding& b, const Array& t,
                    int order) { return b.velocity(2, t, order); })
      .def("x", &NearlyGeodesicBinding::x)
      .def("error_estimate", &NearlyGeodesicBinding::error_estimate)
      .def_property_readonly("d", [](const NearlyGeodesicBinding& b) { return b.get().d(); })
      .def_property_readonly("t0", [](const NearlyGeodesicBinding& b) { return b.get().t0(); });
}

}  // namespace rcubic::python
