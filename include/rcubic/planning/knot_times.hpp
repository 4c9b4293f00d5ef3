#pragma once
/// @file knot_times.hpp
/// The exact gradient of J = int |V'|^2 dt with respect to the interior knot times, and
/// `optimise_times`, which keeps t_0 and t_n and minimises J over t_1..t_{n-1}
/// (through minimise_over_knot_times, knot_time_search.hpp).
///
/// Gradient (derived in docs/architecture.md, "Planning"): on segment k the quantity
///   H_k = 2 <V, C_k> - |V'|^2,   C_k = V'' - V' x V (eq. 2),
/// is constant (twice `LieQuadratic::energy_invariant`), and for a critical spline
///   dJ/dt_i = H_{i-1} - H_i = 2 <C_{i-1} - C_i, V(t_i)> = 2 <V''(t_i^-) - V''(t_i^+), V(t_i)>,
/// the jump of this Hamiltonian-like quantity at knot i, as for Euclidean cubic splines
/// (where V = x', C = x''' and H = 2 x'.x''' - |x''|^2).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "detail/rebuild.hpp"
#include "knot_time_search.hpp"
#include "spline_ends.hpp"

namespace rcubic {

/// An AttitudeSpline (rcubic/spline.hpp) whose J is its own `energy()`: what the functions of
/// this file take (rcubic::CubicSpline<S>). A pose spline's J needs a length scale
/// (pose/knot_times.hpp).
template <class Spline>
concept AttitudeEnergySpline = AttitudeSpline<Spline> && requires(const Spline& s) {
  { s.energy() } -> std::same_as<spline_scalar_t<Spline>>;
};

/// dJ/dt_i for the interior knots i = 1..n-1 (entry i-1), from the knot data: the jump
/// 2 <C_{i-1} - C_i, V(t_i)> (file comment). Empty for one segment.
template <AttitudeEnergySpline Spline>
std::vector<spline_scalar_t<Spline>> energy_gradient(const Spline& spline) {
  const std::size_t n = spline.segments();
  std::vector<spline_scalar_t<Spline>> g;
  if (n < 2) return g;
  g.reserve(n - 1);
  auto prev = spline.segment_data(0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto next = spline.segment_data(i);
    g.push_back(2 * dot(prev.C() - next.C(), next.V0()));
    prev = next;
  }
  return g;
}

namespace detail {

/// max_k |H_k| (file comment), the scale of the gradient.
template <AttitudeEnergySpline Spline>
spline_scalar_t<Spline> energy_invariant_scale(const Spline& spline) {
  spline_scalar_t<Spline> H = 0;
  for (std::size_t k = 0; k < spline.segments(); ++k)
    H = std::max(H, std::abs(2 * spline.segment_data(k).energy_invariant()));
  return H;
}

}  // namespace detail

/// max_i |dJ/dt_i| / max_k |H_k|: the gradient relative to the quantities whose jumps it
/// is (scale-free; 0 for one segment or a spline at rest).
template <AttitudeEnergySpline Spline>
spline_scalar_t<Spline> relative_energy_gradient(const Spline& spline) {
  return detail::relative_gradient_of(energy_gradient(spline),
                                      detail::energy_invariant_scale(spline));
}

struct TimeOptimisationOptions {
  /// Stop when relative_energy_gradient <= this (> 0).
  double gradient_tolerance = 1e-9;
  /// Quasi-Newton iterations allowed (>= 1); a guard against stagnation, far above what the
  /// iteration needs (docs/benchmarks.md, "Knot times").
  int max_iterations = 100;
  /// Options of every spline solve (tight: the gradient is only as accurate as the solve).
  SplineOptions spline{.residual_tolerance = 1e-12};
};

/// The result of `optimise_times`, in the spline's scalar type S.
template <class Spline>
struct TimeOptimisation {
  using S = spline_scalar_t<Spline>;
  Spline spline;                   ///< the spline at the optimised times
  S energy_before = 0;             ///< J of the given spline
  S energy_after = 0;              ///< J of the result
  std::vector<S> gradient;         ///< dJ/dt_i of the result, i = 1..n-1
  S relative_energy_gradient = 0;  ///< relative_energy_gradient(spline) of the result
  int iterations = 0;              ///< quasi-Newton iterations taken
  int solves = 0;                  ///< spline solves (line-search trials and Hessian columns)
  bool converged = false;          ///< relative_energy_gradient <= gradient_tolerance
};

/// J, dJ/dt_i and max_k |H_k| of a spline, as minimise_over_knot_times takes them.
template <AttitudeEnergySpline Spline>
KnotTimeValue<Spline, spline_scalar_t<Spline>> knot_time_value(Spline&& spline) {
  using S = spline_scalar_t<Spline>;
  const S H = detail::energy_invariant_scale(spline);
  std::vector<S> g = energy_gradient(spline);
  const S J = spline.energy();
  return KnotTimeValue<Spline, S>{std::forward<Spline>(spline), J, std::move(g), H};
}

namespace detail {

/// optimise_times for any spline type (the attitude's below, the pose's in
/// pose/knot_times.hpp): `value(Spline&&)` is the objective at a spline (its KnotTimeValue),
/// `energy_before` the J of the given spline. The rest as optimise_times says.
template <class Spline, class Value>
TimeOptimisation<Spline> optimise_knot_times(const char* who, const Spline& spline,
                                             const std::optional<SplineEndsOf<Spline>>& given_ends,
                                             const TimeOptimisationOptions& options,
                                             spline_scalar_t<Spline> energy_before,
                                             const Value& value) {
  if (!(options.gradient_tolerance > 0) || options.max_iterations < 1) {
    throw invalid_argument(std::string(who) +
                           ": TimeOptimisationOptions needs gradient_tolerance > 0 and "
                           "max_iterations >= 1");
  }
  const auto ends = resolve_ends(who, spline, given_ends);
  std::vector<spline_scalar_t<Spline>> t = knot_times(spline);
  auto start = value(rebuild(spline, t, ends, options.spline));
  if (spline.segments() < 2) {
    const auto rel = relative_gradient_of(start.gradient, start.gradient_scale);
    return TimeOptimisation<Spline>{
        std::move(start.point),           energy_before, start.energy, {}, rel, 0, 1,
        rel <= options.gradient_tolerance};
  }
  auto objective = [&](std::span<const spline_scalar_t<Spline>> times, const Spline& near) {
    return value(rebuild(spline, times, ends, options.spline, &near));
  };
  auto m =
      minimise_over_knot_times(objective, std::move(t), std::move(start),
                               KnotTimeStopping{.gradient_tolerance = options.gradient_tolerance,
                                                .max_iterations = options.max_iterations});
  return TimeOptimisation<Spline>{std::move(m.value.point),    energy_before,       m.value.energy,
                                  std::move(m.value.gradient), m.relative_gradient, m.iterations,
                                  m.evaluations + 1,           m.converged};
}

}  // namespace detail

/// Keeps t_0, t_n, the keyframes and the end conditions (the spline's own; `given_ends`, if
/// given, must be those), and moves t_1..t_{n-1} to minimise J: minimise_over_knot_times
/// (knot_time_search.hpp: quasi-Newton in the logarithms of the intervals under the fixed
/// total, from a Hessian of differences of the exact gradient) on the objective "the spline
/// through the same rotations at times t", each solve warm-started from the latest accepted
/// spline rescaled to the new intervals. J has an interior minimum: it grows without bound as
/// an interval shrinks to 0. `converged` says whether the relative gradient reached
/// `gradient_tolerance`; otherwise the result is the last accepted iterate.
/// @throws rcubic::invalid_argument for bad options or `given_ends` that do not match the spline;
///         what the spline's constructor throws for the given spline's own times.
template <AttitudeEnergySpline Spline>
TimeOptimisation<Spline> optimise_times(
    const Spline& spline, const std::optional<SplineEndsOf<Spline>>& given_ends = std::nullopt,
    const TimeOptimisationOptions& options = {}) {
  return detail::optimise_knot_times("optimise_times", spline, given_ends, options, spline.energy(),
                                     [](Spline&& s) { return knot_time_value(std::move(s)); });
}

}  // namespace rcubic
