#pragma once
// The keyframe sets of knot-time optimisation and per-segment retiming (issue 20): the mild
// irregular walk and the 12-keyframe slew, shared by tests/test_planning.cpp and
// bench/knot_times_study.cpp.

#include <cmath>
#include <vector>

#include <rcubic/spline.hpp>

#include "irregular_keyframes.hpp"

namespace rcubic::test {

/// Mild data: 30 keyframes, angle per interval uniform in [0.3, 1.2] rad, adjacent mean
/// angular speeds in a ratio of up to 2 (irregular_walk).
inline std::vector<rcubic::Keyframe> mild_walk(unsigned seed) {
  return irregular_walk(1.2, 2.0, seed, 30, 0.3);
}

/// A 12-keyframe slew: R(s) = exp(2.8 s (a + 0.35 sin(2 pi s) b)), a and b orthogonal unit
/// vectors, sampled at s = k / 11 and at uneven times (intervals 0.5 to 2.3, a fixed pattern),
/// as a planner's waypoints of one large reorientation.
inline std::vector<rcubic::Keyframe> slew_keys() {
  const rcubic::Vec3<double> a{0.6, 0.8, 0.0}, b{0.0, 0.0, 1.0};
  const double h[11] = {0.9, 1.6, 0.5, 2.3, 1.1, 0.7, 1.9, 0.6, 1.4, 2.1, 0.8};
  std::vector<rcubic::Keyframe> keys;
  double t = 0;
  for (int k = 0; k <= 11; ++k) {
    const double s = k / 11.0;
    keys.push_back(
        {t, rcubic::SO3<double>::exp(2.8 * s * (a + 0.35 * std::sin(2 * M_PI * s) * b))});
    if (k < 11) t += h[k];
  }
  return keys;
}

}  // namespace rcubic::test
