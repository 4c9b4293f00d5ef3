#pragma once
/// @file spline/detail/problem.hpp
/// The shooting problem of a Riemannian cubic spline: its knots, keyframes, intervals, chords
/// and end conditions, in the solver's time (time_scale.hpp).
///
/// Unknowns: z_k = (V_k, V'_k, V''_k) at knots k = 0..n-1, the data of the cubic on
/// [t_k, t_{k+1}] with x(t_k) = R_k. Conditions (docs/architecture.md, "Splines"):
///   rotation     rho_k = log(R_{k+1}^T x_k(t_{k+1})) = 0                      3n
///   continuity   V, V' of segment k at t_{k+1} = V_{k+1}, V'_{k+1}, k < n-1     6(n-1)
///   ends         natural V' = 0, or clamped V = w, at t_0 and at t_n            3 + 3
///   or periodic  V, V' of segment n-1 at t_n = V_0, V'_0 (the wrap)             6
/// Residuals are scaled to radians: velocity conditions by a knot's time scale h, V'
/// conditions by h^2, so that one tolerance fits every time unit.

#include <cstddef>
#include <utility>
#include <vector>

#include "../../so3.hpp"
#include "../options.hpp"
#include "taylor_series.hpp"

namespace rcubic::detail {

/// V, V', V'' at a knot (the start of a segment).
template <class S>
struct KnotData {
  Vec3<S> V, dV, ddV;
};

template <class S>
struct ShootingProblem {
  std::vector<S> t;        ///< n + 1 strictly increasing knot times
  std::vector<SO3<S>> R;   ///< n + 1 keyframes
  std::vector<Quat<S>> q;  ///< quaternions of R (segment start attitudes)
  std::vector<S> h;        ///< n interval lengths
  std::vector<S> hbar;     ///< n + 1 knot time scales: mean of the adjacent intervals
  /// n principal chords theta_k = log(R_k^T R_{k+1}) (SO3::log: the angle in [0, pi]): the
  /// branch every start of the solver follows (spline.hpp, "Branch choice").
  std::vector<Vec3<S>> theta;
  /// natural, clamped (body frame: a world-frame clamp is converted with its keyframe here) or
  /// periodic (both). Periodic: the wrap conditions compare the body V, V' of segment n-1 at
  /// t_n with V_0, V'_0, which is continuity of the curve continued past t_n as
  /// (R_n R_0^T) x(t - t_n + t_0): a left-translated cubic has the same body velocity. The
  /// spline's problem has R_n = R_0 (exact periodicity); the continuation's deformed stages keep
  /// their own R_n(s) (a loop closed up to that constant rotation).
  BasicEndCondition<S> start, end;

  ShootingProblem(std::vector<S> times, std::vector<SO3<S>> keys, const BasicEndCondition<S>& s,
                  const BasicEndCondition<S>& e)
      : t(std::move(times)),
        R(std::move(keys)),
        start(in_body_frame(s, R.front())),
        end(in_body_frame(e, R.back())) {
    const std::size_t n = t.size() - 1;
    h.resize(n);
    theta.resize(n);
    hbar.resize(n + 1);
    q.reserve(n + 1);
    for (const auto& r : R)
      q.push_back(quat_of(r));
    for (std::size_t k = 0; k < n; ++k) {
      h[k] = t[k + 1] - t[k];
      theta[k] = (R[k].inverse() * R[k + 1]).log();
    }
    hbar[0] = h[0];
    hbar[n] = h[n - 1];
    if (periodic()) hbar[0] = hbar[n] = S(0.5) * (h[0] + h[n - 1]);  // the wrap is a knot
    for (std::size_t j = 1; j < n; ++j)
      hbar[j] = 0.5 * (h[j - 1] + h[j]);
  }
  [[nodiscard]] std::size_t segments() const noexcept { return h.size(); }
  [[nodiscard]] bool periodic() const noexcept { return start.is_periodic(); }

 private:
  static BasicEndCondition<S> in_body_frame(const BasicEndCondition<S>& c, const SO3<S>& key) {
    return c.is_clamped() ? BasicEndCondition<S>::clamped(c.body_velocity(key)) : c;
  }
};

}  // namespace rcubic::detail
