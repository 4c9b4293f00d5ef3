#pragma once
/// @file approx/detail/error_indicators_impl.hpp
/// NearlyGeodesic's error indicators (error_estimate, trusted_horizon) and the quadrature they
/// share (docs/approximants.md, "The error indicators"). Included by <rcubic/approx.hpp>.

#include "../nearly_geodesic.hpp"

namespace rcubic {

template <class S>
S NearlyGeodesic<S>::velocity_indicator(S t) const {
  return norm(Y2_jet(t)[0]) / S(2);
}

template <class S>
ApproximationError<S> NearlyGeodesic<S>::error_estimate(S t) const {
  ApproximationError<S> e;
  e.velocity = velocity_indicator(t);
  // Y2's components are checked, but its norm can still overflow (|Y2| ~ 1e154 in double,
  // fuzz finding).
  if (!detail::isfinite(e.velocity)) throw_overflow(t);
  const S tau = t - t0_;
  const S span = detail::abs(tau) * rotation_rate();
  const S max_panels = S(100000);
  const int panels = static_cast<int>(span < max_panels ? span : max_panels) + 1;
  const S h = tau / S(panels);
  if (!geodesic_) {
    require_beta("error_estimate");
    require_frame_at_t0();
  }
  Indicators ind;
  for (int p = 0; p < panels; ++p)
    ind = advance(ind, S(p) * h, h, !geodesic_, t);
  e.velocity2 = velocity2(ind);
  if (!detail::isfinite(e.velocity2)) throw_overflow(t);
  if (geodesic_) return e;  // x(t) is exact
  e.attitude = attitude(ind);
  // The quadrature weights vanish at t = t0 and multiply an infinite phi^' for data whose
  // phi^ scale sqrt(c) / (d |y2|^2) overflows: NaN there, as x(t) throws (fuzz finding).
  if (!detail::isfinite(e.attitude)) throw_overflow(t);
  return e;
}

template <class S>
S NearlyGeodesic<S>::trusted_horizon(S tol, S max_span) const {
  if (!(tol > S(0)) || !detail::isfinite(tol)) {
    throw invalid_argument("NearlyGeodesic::trusted_horizon: " + detail::describe("tol", tol));
  }
  if (!(max_span >= S(0)) || !detail::isfinite(max_span)) {
    throw invalid_argument("NearlyGeodesic::trusted_horizon: " +
                           detail::describe("max_span", max_span));
  }
  if (!geodesic_) {
    require_beta("trusted_horizon");
    require_frame_at_t0();
  }
  // Panels of 1/16 radian: the indicators are checked at their ends, and the attitude error
  // can rise above tol and fall back within a quarter radian (an anchor of solve_hybrid on the
  // README data at tol 1e-6 did; the horizon then jumped past the bump).
  const S h = horizon_panel();
  // V by the conservative |Y2|/2 (an upper estimate of |V - V^2|), not by velocity2: with
  // velocity2 the attitude indicator alone set the horizon, and where it underestimates the
  // x^ error (3x at an anchor near t = 0.6 of solve_hybrid on the README data at tol 1e-6),
  // the hybrid missed its tolerance (docs/approximants.md).
  const auto within = [&](const Indicators& ind, S tau_end) {
    return velocity_indicator(t0_ + tau_end) <= tol && (geodesic_ || attitude(ind) <= tol);
  };
  Indicators ind;
  S tau = S(0);
  while (tau < max_span) {
    const S step = max_span - tau < h ? max_span - tau : h;
    const Indicators next = advance(ind, tau, step, !geodesic_, t0_ + tau + step);
    if (!within(next, tau + step)) {
      // The crossing lies in (tau, tau + step]: bisect on the length of the last panel.
      S lo = S(0), hi = step;
      for (int k = 0; k < kHorizonBisections; ++k) {
        const S mid = S(0.5) * (lo + hi);
        if (within(advance(ind, tau, mid, !geodesic_, t0_ + tau + mid), tau + mid)) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      return tau + lo;
    }
    ind = next;
    tau += step;
  }
  return tau;
}

template <class S>
constexpr auto NearlyGeodesic<S>::advance(const Indicators& from, S tau_a, S h, bool with_attitude,
                                          S t_report) const -> Indicators {
  constexpr std::array<long double, 5> nodes{
      -0.906179845938663992797626878299392965L, -0.538469310105683091036314420700208805L, 0.0L,
      0.538469310105683091036314420700208805L, 0.906179845938663992797626878299392965L};
  constexpr std::array<long double, 5> weights{
      0.236926885056189087514264040719917363L, 0.478628670499366468041291514835638192L,
      0.568888888888888888888888888888888889L, 0.478628670499366468041291514835638192L,
      0.236926885056189087514264040719917363L};
  const auto Ph = detail::phi_table(h, d_);
  Indicators to;
  to.ddy3 = phi_apply<0>(Ph, h, from.ddy3);
  to.dy3 = from.dy3 + phi_apply<1>(Ph, h, from.ddy3);
  to.y3 = from.y3 + h * from.dy3 + phi_apply<2>(Ph, h, from.ddy3);
  to.zeta = from.zeta;
  for (std::size_t q = 0; q < 5; ++q) {
    const S offset = S(0.5) * h * (S(1) + static_cast<S>(nodes[q]));
    const S tau = tau_a + offset;
    const S weight = S(0.5) * h * static_cast<S>(weights[q]);
    const auto P = detail::phi_table(tau, d_);
    const Terms w = terms(tau, P);
    const Accelerations acc = y2_accelerations<true>(w, P);
    const Split Y2 = y2_low<0>(w, P);
    const Split R3 = S(3) * (cross_split(y1<2>(w), Y2) + cross_split(acc.a2, y1<0>(w)));
    const S sigma = h - offset;
    const auto K = detail::phi_table(sigma, d_);
    to.ddy3 = to.ddy3 + weight * phi_apply<0>(K, sigma, R3);
    to.dy3 = to.dy3 + weight * phi_apply<1>(K, sigma, R3);
    to.y3 = to.y3 + weight * phi_apply<2>(K, sigma, R3);
    if (with_attitude) {
      const FrameInputs in = frame_inputs<true>(w, acc);
      const Frame<S> f = frame_or_throw(in, t_report);
      const Vec3<S> omega = frame_angular_velocity(f, in.X3, phase(P, 1));
      const Vec3<S> v2 = v2_derivative<0>(w, Y2);
      to.zeta += weight * (rotate(f, P) * (v2 - omega));
    }
  }
  return to;
}

}  // namespace rcubic
