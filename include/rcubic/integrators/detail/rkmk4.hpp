#pragma once
/// @file integrators/detail/rkmk4.hpp
/// One step of the Runge-Kutta-Munthe-Kaas method of order 4 (RKMK4) for a Riemannian cubic:
/// the Lie quadratic V''' = V'' x V (eq. 3) as a first-order system in y = (V, V', V''), and
/// x' = x hat(V) on SO(3) (left trivialisation), with a third-order embedded error estimate.
///
/// The attitude is advanced as x(t + h) = x(t) exp(Omega), Omega in so(3) = E^3. Writing
/// x(t + s) = x(t) exp(Omega(s)) and differentiating, x' = x dexp_{-Omega}(Omega') (the
/// exponential is multiplied on the RIGHT), so Omega solves
///     Omega' = dexp^{-1}_{-Omega}(V) = V + (1/2) Omega x V + (1/12) Omega x (Omega x V) + ...,
/// Omega(0) = 0 (Bernoulli numbers B_k (-ad_Omega)^k / k!, with B_1 = -1/2, B_3 = 0). The
/// method is classical RK4 applied to the 12-dimensional system (y, Omega). The series is
/// truncated after the ad^2 term: Omega = O(h), so the first omitted term, -(1/720) ad_Omega^4 V,
/// is O(h^4) in Omega' and contributes O(h^5) per step, the order of RK4's own local error
/// (Iserles, Munthe-Kaas, Norsett, Zanna, "Lie-group methods", Acta Numerica 9, 2000). The
/// opposite sign of the (1/2) term belongs to x' = hat(V) x; here it would make Omega wrong by
/// (h^3/6) V x V' per step, i.e. silently drop the order to 2 (tests/test_geometric.cpp catches
/// it).
///
/// Embedded estimate: with k5 = f(y(t + h)) (first-same-as-last: it is the next step's k1),
/// b^ = (1/6, 1/3, 1/3, 0, 1/6) satisfies the four order conditions up to order 3 but not
/// sum b_i a_ij c_j^2 = 1/12 (it gives 7/72), so y - y^ = (h/6)(k4 - k5) is O(h^4): an
/// estimate of the local error of a third-order method, used to control the fourth-order
/// solution (local extrapolation).

#include "../../lie_quadratic.hpp"
#include "../../vec3.hpp"

namespace rcubic::detail {

/// y = (V, V', V''), the state of eq. (3) as a first-order system.
template <class S>
struct Jet {
  Vec3<S> V, dV, ddV;
};

/// y + h k, componentwise.
template <class S>
constexpr Jet<S> axpy(const Jet<S>& y, S h, const Jet<S>& k) noexcept {
  return Jet<S>{y.V + h * k.V, y.dV + h * k.dV, y.ddV + h * k.ddV};
}

/// f(y) for eq. (3): (V, V', V'')' = (V', V'', V'' x V).
template <class S>
constexpr Jet<S> cubic_rhs(const Jet<S>& y) noexcept {
  return Jet<S>{y.dV, y.ddV, LieQuadratic<S>::third_derivative(y.V, y.ddV)};
}

/// dexp^{-1}_{-Omega}(v) truncated after the ad^2 term, for x' = x hat(V) (see the file
/// comment for the sign and for why the truncation keeps order 4).
template <class S>
constexpr Vec3<S> dexpinv_right(const Vec3<S>& omega, const Vec3<S>& v) noexcept {
  const Vec3<S> w = cross(omega, v);
  return v + w / S(2) + cross(omega, w) / S(12);
}

/// The result of one step from (y, x) over [t, t + h].
template <class S>
struct Rkmk4Step {
  Jet<S> y;           ///< y(t + h), fourth order
  Vec3<S> omega;      ///< x(t + h) = x(t) exp(omega), fourth order
  Jet<S> f_end;       ///< f(y(t + h)); only when the estimate was requested
  Jet<S> y_error;     ///< y - y^ (third-order embedded); only with the estimate
  Vec3<S> omega_err;  ///< omega - omega^; only with the estimate
};

/// One RKMK4 step of size h. `k1` must be cubic_rhs(y) (passed in so that the adaptive driver
/// can reuse the previous step's last stage). With `Estimate`, also the embedded error.
/// Allocation-free and noexcept: non-finite results are the caller's to detect.
template <bool Estimate, class S>
constexpr Rkmk4Step<S> rkmk4_step(const Jet<S>& y, const Jet<S>& k1, S h) noexcept {
  const S half = h / S(2);
  // Stage values of Omega are a_ij-combinations of the K_j, exactly as for y.
  const Vec3<S>& K1 = y.V;  // dexp^{-1}_0 is the identity
  const Jet<S> y2 = axpy(y, half, k1);
  const Jet<S> k2 = cubic_rhs(y2);
  const Vec3<S> K2 = dexpinv_right(half * K1, y2.V);
  const Jet<S> y3 = axpy(y, half, k2);
  const Jet<S> k3 = cubic_rhs(y3);
  const Vec3<S> K3 = dexpinv_right(half * K2, y3.V);
  const Jet<S> y4 = axpy(y, h, k3);
  const Jet<S> k4 = cubic_rhs(y4);
  const Vec3<S> K4 = dexpinv_right(h * K3, y4.V);

  const S sixth = h / S(6);
  Rkmk4Step<S> out;
  out.y.V = y.V + sixth * (k1.V + S(2) * (k2.V + k3.V) + k4.V);
  out.y.dV = y.dV + sixth * (k1.dV + S(2) * (k2.dV + k3.dV) + k4.dV);
  out.y.ddV = y.ddV + sixth * (k1.ddV + S(2) * (k2.ddV + k3.ddV) + k4.ddV);
  out.omega = sixth * (K1 + S(2) * (K2 + K3) + K4);
  if constexpr (Estimate) {
    out.f_end = cubic_rhs(out.y);
    const Vec3<S> K5 = dexpinv_right(out.omega, out.y.V);
    out.y_error = Jet<S>{sixth * (k4.V - out.f_end.V), sixth * (k4.dV - out.f_end.dV),
                         sixth * (k4.ddV - out.f_end.ddV)};
    out.omega_err = sixth * (K4 - K5);
  }
  return out;
}

}  // namespace rcubic::detail
