#pragma once
// The hard keyframe families of the spline solver's convergence tests and benchmark (one
// generator, seeded): used by tests/test_spline.cpp and bench/bench_spline.cpp.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::test {

/// The hard families of issue 10: 50 keyframes, angle per interval uniform in [0.2, amax],
/// mean angular speed (angle / interval) a clamped random walk in log with adjacent ratios up
/// to `ratio` (so intervals spread over up to two decades).
inline std::vector<rcubic::Keyframe> irregular_walk(double amax, double ratio, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> g(0, 1);
  auto unit = [&] {
    const rcubic::Vec3<double> v{g(rng), g(rng), g(rng)};
    return v / rcubic::norm(v);
  };
  std::vector<rcubic::Keyframe> keys;
  rcubic::SO3<double> R = rcubic::SO3<double>::exp(2.0 * unit());
  double t = 0, log_speed = 0;
  for (int i = 0; i < 50; ++i) {
    keys.push_back({t, R});
    const double a = 0.2 + (amax - 0.2) * U(rng);
    if (i > 0) log_speed += std::log(ratio) * (2 * U(rng) - 1);
    log_speed = std::clamp(log_speed, -std::log(ratio), std::log(ratio));
    R = R * rcubic::SO3<double>::exp(a * unit());
    t += a / std::exp(log_speed);
  }
  return keys;
}

}  // namespace rcubic::test
