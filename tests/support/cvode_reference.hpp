#pragma once
// CVODE options for a reference solution in tests: rtol 1e-13, atol 1e-16 (about as tight
// as double allows for these problems) and room for the steps that takes; a segment of a
// spline by CVODE; and the independent checks of a whole spline (check_spline, check_passes).

#include <algorithm>
#include <cstddef>
#include <vector>

#include <catch2/catch.hpp>

#include <rcubic/integrators/cvode.hpp>
#include <rcubic/spline.hpp>

namespace rcubic::test {

inline CvodeOptions reference_cvode_options() {
  CvodeOptions o;
  o.rtol = 1e-13;
  o.atol = 1e-16;
  o.max_steps_between_outputs = 1000000;
  return o;
}

/// CVODE from a spline's segment i knot data (its LieQuadratic and keyframe i) over
/// [t_i, t_{i+1}], at m evenly spaced interior points and the end: an independent solution
/// of that segment to compare the spline with.
inline CvodeSolution cvode_segment(const CubicSpline<>& s, std::size_t i, int m) {
  const LieQuadratic<double> lq = s.segment_data(i);
  const double a = s.times()[i], b = s.times()[i + 1];
  std::vector<double> times;
  for (int j = 1; j <= m; ++j)
    times.push_back(a + (b - a) * j / (m + 1));
  times.push_back(b);
  return solve_cvode(lq, s.keyframe(i), times, reference_cvode_options());
}

/// The worst independent check of a spline through `keys`: CVODE from each segment's knot
/// data must reach the next keyframe (Frobenius distance) with the next knot's V and V'
/// (scaled to radians by the interval), and at each end V' must vanish (natural) or V equal
/// the clamped body velocity (scaled likewise); periodic ends: V and V' continuous across the
/// wrap.
struct SplineCheck {
  double keyframe = 0, jump = 0, ends = 0;
};

/// An end's condition defect, scaled by the adjacent interval h.
inline double end_defect(const EndCondition& c, const Vec3<double>& V, const Vec3<double>& dV,
                         double h) {
  return c.is_clamped() ? norm(V - c.V) * h : norm(dV) * h * h;
}

inline SplineCheck check_spline(const CubicSpline<>& s, const std::vector<Keyframe>& keys,
                                const EndCondition& start = EndCondition::natural(),
                                const EndCondition& end_condition = EndCondition::natural()) {
  SplineCheck c;
  for (std::size_t i = 0; i < s.segments(); ++i) {
    const double a = keys[i].t, b = keys[i + 1].t, h = b - a;
    const auto end =
        solve_cvode(s.segment_data(i), keys[i].R, std::vector<double>{b}, reference_cvode_options())
            .samples.back();
    c.keyframe = std::max(c.keyframe, frobenius_norm(end.x.matrix() - keys[i + 1].R.matrix()));
    if (i + 1 < s.segments()) {
      const auto next = s.segment_data(i + 1);
      c.jump = std::max({c.jump, norm(end.V - next.V0()) * h, norm(end.dV - next.dV0()) * h * h});
    } else {
      c.ends = std::max(c.ends, end_defect(end_condition, end.V, end.dV, h));
    }
  }
  const auto first = s.segment_data(0);
  if (start.is_periodic()) {  // across the wrap: the last segment's end against V_0, V'_0
    const std::size_t n = s.segments();
    const double h = keys[n].t - keys[n - 1].t;
    const auto end = solve_cvode(s.segment_data(n - 1), keys[n - 1].R,
                                 std::vector<double>{keys[n].t}, reference_cvode_options())
                         .samples.back();
    c.ends = std::max(norm(end.V - first.V0()) * h, norm(end.dV - first.dV0()) * h * h);
    return c;
  }
  c.ends = std::max(c.ends, end_defect(start, first.V0(), first.dV0(), keys[1].t - keys[0].t));
  return c;
}

/// The solver's residual and the CVODE checks of `c`, each at its bound: the solve's
/// tolerance, and 1e-8 for the CVODE comparisons (as in the spline tests; up to 5e-9 is
/// measured on the hard periodic loops, whose intervals hold tens of radians of spin).
inline void check_passes(const CubicSpline<>& s, const SplineCheck& c) {
  CHECK(s.residual() <= 1e-10);
  CHECK(c.keyframe <= 1e-8);
  CHECK(c.jump <= 1e-8);
  CHECK(c.ends <= 1e-8);
}

}  // namespace rcubic::test
