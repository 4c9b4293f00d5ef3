#pragma once
/// @file critical_points.hpp
/// Certified search for the maximum of f = |V|^2 or f = |V'|^2 on one segment of a Riemannian
/// cubic spline, from the spline's evaluation (V, V') and the segment's constant C (eq. 2).
///
/// On segment i the motion is one Riemannian cubic, so V'' = V' x V + C_i (eq. 2) and
/// V''' = V'' x V (eq. 3). Hence d/dt |V''|^2 = 2 V''.(V'' x V) = 0: sigma = |V''| is
/// constant on the segment, and with it every derivative is bounded by the values at one
/// end: |V'(t)| <= |V'(a)| + sigma |t - a| and |V(t)| <= |V(a)| + |V'(a)| |t - a| +
/// sigma |t - a|^2 / 2.
///
/// With phi = f'/2 (phi = V.V' for the rate, V'.V'' for the acceleration) the interior maxima
/// of f are roots of phi. The derivatives, by eqs. (2)-(3):
///   rate:  phi' = |V'|^2 + V.V'',         phi'' = 3 V'.V'' + V.V''' = 3 V'.V''
///          (V.V''' = V.(V'' x V) = 0), so |phi'| <= B1^2 + B0 sigma, |phi''| <= 3 B1 sigma;
///   accel: phi' = |V''|^2 + V'.V''' = sigma^2 + V'.(V'' x V),
///          phi'' = 3 V''.V''' + V'.V'''' = V'.V'''' (V''.V''' = 0), with
///          V'''' = (V'' x V) x V + V'' x V', so |phi'| <= sigma^2 + B1 sigma B0,
///          |phi''| <= B1 sigma (B0^2 + B1),
/// where B0, B1 bound |V|, |V'| on the piece as above.
///
/// The scheme, on a piece [a, b] of length h (the segment to begin with), with M1 and M2 the
/// bounds of |phi'| and |phi''| there:
///  1. |phi(a)| + |phi(b)| > M1 h: phi has no root (a root t* would need |phi(a)| <= M1 (t* - a)
///     and |phi(b)| <= M1 (b - t*)). The piece's maximum of f is at a or b.
///  2. |phi'(a)| + |phi'(b)| > M2 h: phi' has no root by the same argument, so phi is monotone
///     and has at most one root; if phi changes sign it is bracketed and refined by safeguarded
///     Newton (bisection whenever Newton leaves the bracket), and f there is a candidate.
///  3. 2 h (|phi(a)| + M1 h) <= kFlat f_best: f varies on the piece by at most
///     int |f'| <= that bound, so f(a) and f(b) are within kFlat (relative) of the piece's
///     maximum (this ends the search near degenerate roots and on flat stretches, e.g. a
///     geodesic at constant speed, where phi is identically 0).
///  4. Otherwise split the piece in two (at most 60 times; a piece that short contributes its
///     midpoint).
/// Every point where f is evaluated is a candidate, so the result is the maximum of f on the
/// segment to kFlat relative, up to the accuracy of the spline's own evaluation (it is
/// "certified" for the dense output, not for round-off in the bounds; the bounds carry a
/// factor 1 + 1e-9 so that sigma computed at the ends may differ from the true constant by
/// rounding). kFlat and the end of the root refinement are rounding-level thresholds, set as
/// multiples of S's epsilon (kFlat = 1e-14 for double, 45 epsilon).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "../../vec3.hpp"

namespace rcubic::detail {

enum class Peak { rate, acceleration };

/// V, V', V'' of one segment at time t (V'' from eq. 2 with the segment's C, so that it is
/// the segment's V'' also at its right end, where the spline's evaluate switches segments).
template <class S>
struct SegmentPoint {
  S t = 0;
  Vec3<S> V, dV, ddV;
};

template <Peak kind, class S>
struct PeakFunction {
  static S f(const SegmentPoint<S>& p) noexcept {
    return kind == Peak::rate ? squared_norm(p.V) : squared_norm(p.dV);
  }
  /// phi = f' / 2.
  static S phi(const SegmentPoint<S>& p) noexcept {
    return kind == Peak::rate ? dot(p.V, p.dV) : dot(p.dV, p.ddV);
  }
  /// phi'.
  static S dphi(const SegmentPoint<S>& p) noexcept {
    return kind == Peak::rate ? squared_norm(p.dV) + dot(p.V, p.ddV)
                              : squared_norm(p.ddV) + dot(p.dV, cross(p.ddV, p.V));
  }
  /// Bounds of |phi'| and |phi''| given |V| <= B0, |V'| <= B1, |V''| = sigma.
  static S bound1(S B0, S B1, S sigma) noexcept {
    return kind == Peak::rate ? B1 * B1 + B0 * sigma : sigma * sigma + B1 * sigma * B0;
  }
  static S bound2(S B0, S B1, S sigma) noexcept {
    return kind == Peak::rate ? 3 * B1 * sigma : B1 * sigma * (B0 * B0 + B1);
  }
};

/// The largest f on [a.t, b.t] and where: `at(t)` returns the SegmentPoint at t.
template <Peak kind, class S, class At>
std::pair<S, S> segment_peak(const SegmentPoint<S>& a0, const SegmentPoint<S>& b0, const At& at) {
  using P = PeakFunction<kind, S>;
  using Point = SegmentPoint<S>;
  // Multiples of S's epsilon, the values for double as they are written.
  constexpr S kEpsilons =
      std::numeric_limits<S>::epsilon() / std::numeric_limits<double>::epsilon();
  constexpr S kSafety = 1 + S(1e-9);
  constexpr S kFlat = S(1e-14) * kEpsilons;
  constexpr S kStepEnd = S(1e-15) * kEpsilons, kBracketEnd = S(4e-16) * kEpsilons;
  constexpr int kMaxDepth = 60;
  const S sigma = std::max(norm(a0.ddV), norm(b0.ddV)) * kSafety;

  S best = P::f(a0), best_t = a0.t;
  auto consider = [&](const Point& p) {
    const S v = P::f(p);
    if (v > best) {
      best = v;
      best_t = p.t;
    }
  };
  consider(b0);
  // Bounds of |V| and |V'| on a piece of length h from its two ends (the smaller of the two).
  auto bounds = [&](const Point& a, const Point& b, S h, S& B0, S& B1) {
    const S a1 = norm(a.dV), b1 = norm(b.dV);
    B1 = (std::min(a1, b1) + sigma * h) * kSafety;
    B0 = (std::min(norm(a.V) + a1 * h, norm(b.V) + b1 * h) + sigma * h * h / 2) * kSafety;
  };
  auto refine = [&](Point lo, Point hi) {
    // phi(lo) and phi(hi) have opposite signs (or one is 0); phi is monotone in between.
    S plo = P::phi(lo);
    if (plo == 0) return consider(lo);
    if (P::phi(hi) == 0) return consider(hi);
    Point x = at((lo.t + hi.t) / 2);
    for (int it = 0; it < 100; ++it) {
      const S px = P::phi(x);
      if (px == 0) break;
      if ((px < 0) == (plo < 0)) {
        lo = x;
        plo = px;
      } else {
        hi = x;
      }
      const S d = P::dphi(x);
      S next = d != 0 ? x.t - px / d : lo.t - 1;
      if (!(next > lo.t && next < hi.t)) next = (lo.t + hi.t) / 2;
      if (std::abs(next - x.t) <= kStepEnd * (std::abs(x.t) + (b0.t - a0.t)) ||
          hi.t - lo.t <= kBracketEnd * (std::abs(x.t) + (b0.t - a0.t))) {
        break;
      }
      x = at(next);
    }
    consider(x);
  };

  struct Piece {
    Point a, b;
    int depth;
  };
  std::vector<Piece> stack{{a0, b0, 0}};
  while (!stack.empty()) {
    const Piece pc = stack.back();
    stack.pop_back();
    const S h = pc.b.t - pc.a.t;
    S B0 = 0, B1 = 0;
    bounds(pc.a, pc.b, h, B0, B1);
    const S M1 = P::bound1(B0, B1, sigma), M2 = P::bound2(B0, B1, sigma);
    const S pa = P::phi(pc.a), pb = P::phi(pc.b);
    if (std::abs(pa) + std::abs(pb) > M1 * h) continue;                // 1. no root
    if (std::abs(P::dphi(pc.a)) + std::abs(P::dphi(pc.b)) > M2 * h) {  // 2. monotone
      if ((pa <= 0) != (pb <= 0) || pa == 0 || pb == 0) refine(pc.a, pc.b);
      continue;
    }
    if (2 * h * (std::min(std::abs(pa), std::abs(pb)) + M1 * h) <= kFlat * best) continue;  // 3.
    const Point mid = at(pc.a.t + h / 2);
    consider(mid);
    if (pc.depth >= kMaxDepth) continue;  // 4. too short to split further
    stack.push_back({pc.a, mid, pc.depth + 1});
    stack.push_back({mid, pc.b, pc.depth + 1});
  }
  return {best, best_t};
}

}  // namespace rcubic::detail
