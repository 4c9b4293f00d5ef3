#pragma once
/// @file cubic_state.hpp
/// `CubicState<S>`: a Riemannian cubic evaluated at one time t, the one sample type every
/// solver returns (CVODE, the geometric integrator, the hybrid evaluator), and the concept
/// `EvaluatedCubic` for generic code over such samples.
///
/// What a solver knows beyond the state (CVODE's orthonormality drift, whether the hybrid
/// evaluator answered in closed form) is in that solver's result, next to `samples`, one entry
/// per sample.

#include <concepts>

#include "lie_quadratic.hpp"
#include "so3.hpp"
#include "vec3.hpp"

namespace rcubic {

/// The cubic at time t: the attitude x and the body angular velocity V (x' = x hat(V)) with
/// its first three derivatives. A plain value (aggregate): safe to share read-only.
template <class S>
struct CubicState {
  using Scalar = S;

  S t = 0;
  SO3<S> x;      ///< attitude
  Vec3<S> V;     ///< body angular velocity
  Vec3<S> dV;    ///< V', the body angular acceleration
  Vec3<S> ddV;   ///< V''
  Vec3<S> dddV;  ///< V''' = V'' x V (eq. 3)
};

/// The state with V''' from eq. (3). Differentiating eq. (2), V'' = V' x V + C, gives
/// V''' = V'' x V + V' x V' = V'' x V, so every solver that knows V and V'' supplies V''' the
/// same way (tests/test_lie_quadratic.cpp checks it against the exact V''' of Corollary 1).
template <class S>
constexpr CubicState<S> make_cubic_state(S t, const SO3<S>& x, const Vec3<S>& V, const Vec3<S>& dV,
                                         const Vec3<S>& ddV) noexcept {
  return CubicState<S>{t, x, V, dV, ddV, LieQuadratic<S>::third_derivative(V, ddV)};
}

/// A cubic evaluated at one time: a type with a `Scalar` and the members t, x, V, dV, ddV and
/// dddV of CubicState. Generic code (the test helpers that check eqs. (2) and (3) on any
/// solver's samples) is written against this.
template <class T>
concept EvaluatedCubic = requires(const T& s) {
  typename T::Scalar;
  { s.t } -> std::convertible_to<typename T::Scalar>;
  { s.x } -> std::convertible_to<SO3<typename T::Scalar>>;
  { s.V } -> std::convertible_to<Vec3<typename T::Scalar>>;
  { s.dV } -> std::convertible_to<Vec3<typename T::Scalar>>;
  { s.ddV } -> std::convertible_to<Vec3<typename T::Scalar>>;
  { s.dddV } -> std::convertible_to<Vec3<typename T::Scalar>>;
};

static_assert(EvaluatedCubic<CubicState<double>>);

}  // namespace rcubic
