#pragma once
/// @file lie_quadratic.hpp
/// `LieQuadratic<S>`: initial data (t0, V, V', V'') of a Lie quadratic in so(3) = E^3.
///
/// A Riemannian cubic x in bi-invariant SO(3) has body angular velocity V (x' = x hat(V)), and
/// V is a Lie quadratic (Theorem 1, eq. 2):   V'' = V' x V + C,   C constant,
/// equivalently (eq. 3):                       V''' = V'' x V.
/// The data V(t0), V'(t0), V''(t0) fix the solution, with C = V''(t0) - V'(t0) x V(t0).
/// Units: t in seconds (any consistent unit), V in rad per unit time, V' and V'' its
/// derivatives. V' is the body angular acceleration (torque / inertia for a spherically
/// symmetric body).

#include <string>

#include "error.hpp"
#include "vec3.hpp"

namespace rcubic {

/// Thread safety: an immutable value; safe to share read-only between threads.
template <class S>
class LieQuadratic {
 public:
  using Scalar = S;

  /// Invariant: t0 and every component of V, V', V'' are finite.
  /// @throws rcubic::invalid_argument naming the first non-finite argument.
  constexpr LieQuadratic(S t0, const Vec3<S>& V, const Vec3<S>& dV, const Vec3<S>& ddV)
      : t0_(t0), V_(V), dV_(dV), ddV_(ddV) {
    detail::require_finite("t0", t0);
    require_finite_vec("V(t0)", V);
    require_finite_vec("V'(t0)", dV);
    require_finite_vec("V''(t0)", ddV);
  }

  [[nodiscard]] constexpr S t0() const noexcept { return t0_; }
  [[nodiscard]] constexpr const Vec3<S>& V0() const noexcept { return V_; }
  [[nodiscard]] constexpr const Vec3<S>& dV0() const noexcept { return dV_; }
  [[nodiscard]] constexpr const Vec3<S>& ddV0() const noexcept { return ddV_; }
  /// V'''(t0) = V''(t0) x V(t0), eq. (3).
  [[nodiscard]] constexpr Vec3<S> dddV0() const noexcept { return third_derivative(V_, ddV_); }

  /// The constant C of eq. (2): C = V''(t0) - V'(t0) x V(t0).
  [[nodiscard]] constexpr Vec3<S> C() const noexcept { return ddV_ - cross(dV_, V_); }

  /// The constant c = |V''|^2 (Lie quadratics have constant acceleration norm, Section 6).
  [[nodiscard]] constexpr S c() const noexcept { return squared_norm(ddV_); }

  /// The second invariant <V, C> - |V'|^2 / 2 at t0 (NOTES.md).
  [[nodiscard]] constexpr S energy_invariant() const noexcept {
    return energy_invariant(V_, dV_, C());
  }

  /// Right-hand side of eq. (3): V''' = V'' x V.
  static constexpr Vec3<S> third_derivative(const Vec3<S>& V, const Vec3<S>& ddV) noexcept {
    return cross(ddV, V);
  }
  /// Right-hand side of eq. (2): V'' = V' x V + C.
  static constexpr Vec3<S> second_derivative(const Vec3<S>& V, const Vec3<S>& dV,
                                             const Vec3<S>& C) noexcept {
    return cross(dV, V) + C;
  }
  /// <V, C> - |V'|^2 / 2, constant along every Lie quadratic with constant C.
  static constexpr S energy_invariant(const Vec3<S>& V, const Vec3<S>& dV,
                                      const Vec3<S>& C) noexcept {
    return dot(V, C) - squared_norm(dV) / S(2);
  }

 private:
  static constexpr void require_finite_vec(const char* name, const Vec3<S>& v) {
    if (!isfinite(v)) throw_non_finite_vec(name, v);
  }
  [[noreturn]] static void throw_non_finite_vec(const char* name, const Vec3<S>& v) {
    throw invalid_argument(std::string("LieQuadratic: non-finite component in ") + name + " = (" +
                           std::to_string(static_cast<double>(v[0])) + ", " +
                           std::to_string(static_cast<double>(v[1])) + ", " +
                           std::to_string(static_cast<double>(v[2])) + ")");
  }

  S t0_;
  Vec3<S> V_, dV_, ddV_;
};

}  // namespace rcubic
