#pragma once
/// @file pose/knot_times.hpp
/// `optimise_times` for a pose spline: t_0 and t_n kept, t_1..t_{n-1} moved to minimise
///   J = J_att + J_pos / rho^2
/// (pose/pose_spline.hpp) with the length scale rho, through the attitude's optimiser
/// (planning/knot_times.hpp, detail::optimise_knot_times, and minimise_over_knot_times) on the
/// objective "the pose spline through the same keyframes at times t", with the exact gradient
/// of pose/energy_gradient.hpp. rho weighs the two parts: as rho grows the position's weight
/// vanishes and the times tend to the attitude's own optimum; as it shrinks, to the position's.

#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "../planning/knot_time_search.hpp"
#include "../planning/knot_times.hpp"
#include "../validate.hpp"
#include "energy_gradient.hpp"
#include "pose_spline.hpp"

namespace rcubic {

/// J = J_att + J_pos / rho^2, its dJ/dt_i and its gradient scale (the larger of the parts'
/// max_k |H_k|, each weighted as in J), as minimise_over_knot_times takes them.
/// @throws rcubic::invalid_argument for a bad rho.
template <class S>
KnotTimeValue<PoseSpline<S>, S> knot_time_value(PoseSpline<S>&& spline,
                                                std::type_identity_t<S> length_scale) {
  std::vector<S> g = energy_gradient(spline, length_scale);
  const S scale = detail::pose_energy_invariant_scale(spline, length_scale);
  const S J = spline.energy(length_scale);
  return KnotTimeValue<PoseSpline<S>, S>{std::move(spline), J, std::move(g), scale};
}

/// Keeps t_0, t_n, the keyframes (rotations and positions) and both parts' end conditions, and
/// moves t_1..t_{n-1} to minimise J = J_att + J_pos / rho^2, rho = `length_scale` (file comment);
/// the result as the attitude's optimise_times gives it, `gradient` and `relative_energy_gradient`
/// of this J (relative_energy_gradient(spline, rho)).
/// @throws rcubic::invalid_argument unless rho is finite and > 0, for bad options; what the
///         pose spline's constructor throws for the given spline's own times.
template <class S>
TimeOptimisation<PoseSpline<S>> optimise_times(const PoseSpline<S>& spline,
                                               std::type_identity_t<S> length_scale,
                                               const TimeOptimisationOptions& options = {}) {
  constexpr const char* who = "optimise_times";
  detail::require_positive(who, "length scale rho (must be finite and > 0)", length_scale);
  return detail::optimise_knot_times(
      who, spline, std::nullopt, options, spline.energy(length_scale),
      [length_scale](PoseSpline<S>&& s) { return knot_time_value(std::move(s), length_scale); });
}

}  // namespace rcubic
