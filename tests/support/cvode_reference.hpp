#pragma once
// CVODE options for a reference solution in tests: rtol 1e-13, atol 1e-16 (about as tight
// as double allows for these problems) and room for the steps that takes.

#include <cstddef>
#include <vector>

#include <rcubic/cvode.hpp>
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

}  // namespace rcubic::test
