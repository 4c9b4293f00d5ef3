#pragma once
// rcubic._core.Spline: rcubic::CubicSpline behind numpy arrays, and the planning API
// (rcubic/planning.hpp) on it. The fit, every batch evaluation and every planning call run
// with the GIL released; a batch evaluation is one C++ loop over the times.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <rcubic/planning/extrema.hpp>
#include <rcubic/planning/knot_times.hpp>
#include <rcubic/planning/retiming.hpp>
#include <rcubic/planning/sampling.hpp>
#include <rcubic/planning/world_rates.hpp>
#include <rcubic/spline.hpp>

#include "arrays.hpp"
#include "spline_problem.hpp"

namespace rcubic::python {

/// The one name of the spline type in the module: the binding exposes CubicSpline<double>.
using Spline = rcubic::CubicSpline<>;
/// What Spline::evaluate returns (x, V, dV at one time), named after it rather than by type.
using Sample = decltype(std::declval<const Spline&>().evaluate(0.0));

/// Which derivative `rates` returns, and in which frame.
struct RateRequest {
  int order;   ///< 1: angular velocity, 2: angular acceleration
  bool world;  ///< false: body frame (V, V'); true: world frame (x V, x V')
};

/// An Extremum as the Python tuple (value, t, segment).
using ExtremumTuple = std::tuple<double, double, std::size_t>;
inline ExtremumTuple as_tuple(const Extremum& e) {
  return {e.value, e.t, e.segment};
}

/// TimeOptimisation's fields besides the spline, as (Python name, member) pairs, in the
/// struct's order: the one list through which the binding reads a result
/// (time_optimisation_values) and from which the Python report type rcubic.TimeOptimisation
/// takes its field names (_core.time_optimisation_fields). Each name is checked by the
/// compiler against the C++ struct, the one declaration of the fields.
template <class Spline>
constexpr auto time_optimisation_members() {
  using T = TimeOptimisation<Spline>;
  return std::tuple{std::pair{"energy_before", &T::energy_before},
                    std::pair{"energy_after", &T::energy_after},
                    std::pair{"gradient", &T::gradient},
                    std::pair{"relative_energy_gradient", &T::relative_energy_gradient},
                    std::pair{"iterations", &T::iterations},
                    std::pair{"solves", &T::solves},
                    std::pair{"converged", &T::converged}};
}

/// The field names of time_optimisation_members (the same for every spline type).
inline py::tuple time_optimisation_fields() {
  return std::apply([](const auto&... f) { return py::make_tuple(f.first...); },
                    time_optimisation_members<Spline>());
}

/// A field's Python value: a vector as a numpy array, anything else as pybind11 casts it.
template <class T>
py::object python_value(const T& v) {
  if constexpr (std::is_same_v<T, std::vector<double>>) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  } else {
    return py::cast(v);
  }
}

/// The values of a result's fields in time_optimisation_members order (needs the GIL).
template <class Optimised>
py::tuple time_optimisation_values(const TimeOptimisation<Optimised>& r) {
  return std::apply(
      [&](const auto&... f) { return py::make_tuple(python_value(r.*(f.second))...); },
      time_optimisation_members<Optimised>());
}

/// What a retiming reports besides the spline (Retiming without it).
struct RetimingReport {
  std::vector<double> factors;
  double uniform_duration;
  int iterations;
  bool converged;
};

/// Batches are evaluated in chunks of this many times.
inline constexpr std::size_t kChunk = 256;

/// A batch's attitudes as quaternions, scalar LAST (scipy's order), written chunk by chunk
/// (at most kChunk samples each) as one sign-continuous stream in the order given
/// (rcubic::make_sign_continuous: the first has w >= 0, each next one the sign nearer its
/// predecessor, across chunk boundaries too). Samples of any type with an SO3 member x.
class QuaternionStream {
 public:
  template <class AttitudeSample>
  void write(std::span<const AttitudeSample> samples, double* out) {
    if (samples.empty()) return;
    // The last quaternion of the previous chunk goes first in this one's buffer.
    const std::size_t lead = started_ ? 1 : 0;
    if (started_) q_[0] = q_[kChunk];
    for (std::size_t k = 0; k < samples.size(); ++k)
      q_[lead + k] = samples[k].x.quaternion();
    make_sign_continuous(std::span(q_).first(lead + samples.size()));
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const auto& c = q_[lead + k];
      double* o = out + 4 * k;
      o[0] = c[1];
      o[1] = c[2];
      o[2] = c[3];
      o[3] = c[0];
    }
    q_[kChunk] = q_[lead + samples.size() - 1];
    started_ = true;
  }

 private:
  std::array<std::array<double, 4>, kChunk + 1> q_{};
  bool started_ = false;
};

/// A chunk writer (SplineBinding::evaluate's `write`) from a writer of one sample.
template <class WriteOne>
auto each(WriteOne write_one) {
  return [write_one](std::span<const Sample> samples, std::size_t, double* out, std::size_t item) {
    for (std::size_t k = 0; k < samples.size(); ++k)
      write_one(samples[k], out + item * k);
  };
}

class SplineBinding {
 public:
  /// The fit of spline_problem(...) (spline_problem.hpp: the same arguments).
  SplineBinding(const Array& times_in, const Array& matrices, const std::optional<Array>& w0,
                const std::optional<Array>& w1, bool periodic_start, bool periodic_end,
                bool world_frame, double residual_tolerance, int max_iterations, int threads,
                bool globalise) {
    const SplineProblem p =
        spline_problem(times_in, matrices, w0, w1, periodic_start, periodic_end, world_frame,
                       residual_tolerance, max_iterations, threads, globalise);
    options_ = p.options;
    py::gil_scoped_release release;
    spline_.emplace(p.keyframes, p.start, p.end, p.options);
  }

  /// A spline made by a planning function (it keeps its end conditions itself).
  SplineBinding(Spline&& spline, const SplineOptions& options)
      : spline_(std::move(spline)), options_(options) {}

  [[nodiscard]] const Spline& spline() const { return *spline_; }

  /// (m,) times -> (m, 4) unit quaternions, scalar LAST (scipy's order): the sign-continuous
  /// stream in the order given (QuaternionStream).
  [[nodiscard]] Output quaternions(const Array& t_in, bool extrapolate) const {
    QuaternionStream stream;
    return evaluate(t_in, {4}, extrapolate,
                    [&stream](std::span<const Sample> samples, std::size_t, double* out,
                              std::size_t) { stream.write(samples, out); });
  }

  /// (m,) times -> (m, 3, 3) rotation matrices.
  [[nodiscard]] Output matrices(const Array& t_in, bool extrapolate) const {
    return evaluate(t_in, {3, 3}, extrapolate,
                    each([](const Sample& s, double* out) { store(out, s.x); }));
  }

  /// (m,) times -> (m, 3): the angular velocity (order 1) or acceleration (order 2), in the
  /// body frame (V, V') or the world frame (x V, x V'). `extrapolate` as for evaluate.
  [[nodiscard]] Output rates(const Array& t_in, int order, bool world, bool extrapolate) const {
    if (order != 1 && order != 2) {
      throw invalid_argument("rates: order must be 1 or 2, got " + std::to_string(order));
    }
    return evaluate(t_in, {3}, extrapolate, each([order, world](const Sample& s, double* out) {
                      if (world) {
                        const auto w = world_rates(s);  // omega = x V, omega' = x V'
                        store(out, order == 1 ? w.omega : w.domega);
                      } else {
                        store(out, order == 1 ? s.V : s.dV);
                      }
                    }));
  }

  /// (n + 1, 3, 3): the keyframes (with periodic ends the last is the first).
  [[nodiscard]] Output keyframes() const {
    const std::size_t n = spline_->segments() + 1;
    Output out = new_array({static_cast<py::ssize_t>(n), 3, 3});
    for (std::size_t i = 0; i < n; ++i)
      store(out.mutable_data() + 9 * i, spline_->keyframe(i));
    return out;
  }

  /// Exact max |V| / max |V'| over [t_0, t_n] (planning/extrema.hpp).
  [[nodiscard]] ExtremumTuple max_rate() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_rate(*spline_));
  }
  [[nodiscard]] ExtremumTuple max_acceleration() const {
    py::gil_scoped_release release;
    return as_tuple(rcubic::max_acceleration(*spline_));
  }

  /// The spline retimed to the limits: one factor for all intervals (`uniform`) or one per
  /// interval (planning/retiming.hpp), with this spline's end conditions (planning takes the
  /// spline's own; a clamped velocity is divided by its interval's factor) and solver options.
  [[nodiscard]] std::pair<SplineBinding, RetimingReport> retimed(std::optional<double> rate,
                                                                 std::optional<double> accel,
                                                                 bool uniform) const {
    const Limits limits{.max_rate = rate, .max_acceleration = accel};
    py::gil_scoped_release release;
    auto r = uniform ? retimed_uniform(*spline_, limits, std::nullopt, options_)
                     : rcubic::retimed(*spline_, limits, std::nullopt,
                                       RetimeOptions{.spline = options_});
    RetimingReport report{std::move(r.factors), r.uniform_duration, r.iterations, r.converged};
    return {SplineBinding(std::move(r.spline), options_), std::move(report)};
  }

  /// Interior knot times moved to minimise J (planning/knot_times.hpp); t_0, t_n, the
  /// keyframes and the end conditions kept.
  /// The report: time_optimisation_values.
  [[nodiscard]] std::pair<SplineBinding, py::tuple> optimise_times(double gradient_tolerance,
                                                                   int max_iterations) const {
    const TimeOptimisationOptions options{.gradient_tolerance = gradient_tolerance,
                                          .max_iterations = max_iterations};
    std::optional<TimeOptimisation<Spline>> r;
    {
      py::gil_scoped_release release;
      r.emplace(rcubic::optimise_times(*spline_, std::nullopt, options));
    }
    py::tuple report = time_optimisation_values(*r);
    return {SplineBinding(std::move(r->spline), options.spline), std::move(report)};
  }

  /// dJ/dt_i at the interior knots i = 1..n-1 (planning/knot_times.hpp).
  [[nodiscard]] std::vector<double> energy_gradient() const {
    py::gil_scoped_release release;
    return rcubic::energy_gradient(*spline_);
  }

 private:
  /// Evaluates the times in chunks (`extrapolate`: outside [t_0, t_n] the end cubics
  /// continued, else ValueError); write(samples, first, out, item) stores the chunk that
  /// starts at time index `first` at `out` (that time's item; `item` doubles per time).
  template <class Write>
  Output evaluate(const Array& t_in, std::vector<py::ssize_t> item_shape, bool extrapolate,
                  Write write) const {
    const Extrapolation extrapolation =
        extrapolate ? Extrapolation::continue_cubic : Extrapolation::none;
    const std::vector<double> t = times(t_in, "times");
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(t.size())};
    std::size_t item = 1;
    for (const auto d : item_shape) {
      shape.push_back(d);
      item *= static_cast<std::size_t>(d);
    }
    Output out = new_array(shape);
    double* p = out.mutable_data();
    {
      py::gil_scoped_release release;
      // Through the batch member in chunks, so that sorted times walk the steps (O(1) a
      // point) without a sample buffer as long as the array.
      std::vector<Sample> chunk(std::min(kChunk, t.size()));
      for (std::size_t i = 0; i < t.size(); i += kChunk) {
        const std::size_t m = std::min(kChunk, t.size() - i);
        const auto samples = std::span(chunk).first(m);
        spline_->evaluate(std::span<const double>(t).subspan(i, m), samples, extrapolation);
        write(std::span<const Sample>(samples), i, p + item * i, item);
      }
    }
    return out;
  }

  std::optional<Spline> spline_;
  SplineOptions options_{};  ///< the options of its solve, reused by planning rebuilds
};

inline void bind_spline(py::module_& m) {
  m.attr("time_optimisation_fields") = time_optimisation_fields();
  py::class_<RetimingReport>(m, "RetimingReport")
      .def_readonly("factors", &RetimingReport::factors)
      .def_readonly("uniform_duration", &RetimingReport::uniform_duration)
      .def_readonly("iterations", &RetimingReport::iterations)
      .def_readonly("converged", &RetimingReport::converged);
  py::class_<SplineBinding>(m, "Spline",
                            "The Riemannian cubic spline through keyframes (rcubic::CubicSpline); "
                            "use rcubic.RotationSpline.")
      .def(py::init<const Array&, const Array&, const std::optional<Array>&,
                    const std::optional<Array>&, bool, bool, bool, double, int, int, bool>(),
           py::arg("times"), py::arg("matrices"), py::arg("w0") = py::none(),
           py::arg("w1") = py::none(), py::arg("periodic_start") = false,
           py::arg("periodic_end") = false, py::arg("world_frame") = false,
           py::arg("residual_tolerance") = SplineOptions{}.residual_tolerance,
           py::arg("max_iterations") = SplineOptions{}.max_iterations,
           py::arg("threads") = SplineOptions{}.threads,
           py::arg("globalise") = SplineOptions{}.globalise)
      .def("quaternions", &SplineBinding::quaternions, py::arg("times"),
           py::arg("extrapolate") = false)
      .def("matrices", &SplineBinding::matrices, py::arg("times"), py::arg("extrapolate") = false)
      .def("rates", &SplineBinding::rates, py::arg("times"), py::arg("order"),
           py::arg("world") = false, py::arg("extrapolate") = false)
      .def_property_readonly("keyframes", &SplineBinding::keyframes)
      .def("max_rate", &SplineBinding::max_rate)
      .def("max_acceleration", &SplineBinding::max_acceleration)
      .def("retimed", &SplineBinding::retimed, py::arg("max_rate"), py::arg("max_acceleration"),
           py::arg("uniform"))
      .def("optimise_times", &SplineBinding::optimise_times, py::arg("gradient_tolerance"),
           py::arg("max_iterations"))
      .def("energy_gradient", &SplineBinding::energy_gradient)
      .def_property_readonly("energy", [](const SplineBinding& s) { return s.spline().energy(); })
      .def_property_readonly("iterations",
                             [](const SplineBinding& s) { return s.spline().iterations(); })
      .def_property_readonly("residual",
                             [](const SplineBinding& s) { return s.spline().residual(); })
      .def_property_readonly("times",
                             [](const SplineBinding& s) { return array_of(s.spline().times()); });
}

}  // namespace rcubic::python
