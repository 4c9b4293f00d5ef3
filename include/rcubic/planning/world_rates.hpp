#pragma once
/// @file world_rates.hpp
/// World-frame (spatial) angular velocity and its derivatives from the body-frame ones.
///
/// With x' = x hat(V) the world angular velocity is omega = x V, and, since x' V = x (V x V) = 0,
///   omega'  = x' V + x V'  = x V',
///   omega'' = x' V' + x V'' = x (V x V' + V'').
/// omega'' jumps at knots as V'' does.

#include "../so3.hpp"
#include "../vec3.hpp"

namespace rcubic {

template <class S>
struct WorldRates {
  Vec3<S> omega;    ///< x V, rad per time unit
  Vec3<S> domega;   ///< x V'
  Vec3<S> ddomega;  ///< x (V'' + V x V')
};

template <class S>
WorldRates<S> world_rates(const SO3<S>& x, const Vec3<S>& V, const Vec3<S>& dV,
                          const Vec3<S>& ddV) noexcept {
  return WorldRates<S>{x * V, x * dV, x * (ddV + cross(V, dV))};
}

/// The world-frame rates of a sample with members x, V, dV, ddV (rcubic::SplineSample).
template <class Sample>
auto world_rates(const Sample& s) noexcept -> decltype(world_rates(s.x, s.V, s.dV, s.ddV)) {
  return world_rates(s.x, s.V, s.dV, s.ddV);
}

}  // namespace rcubic
