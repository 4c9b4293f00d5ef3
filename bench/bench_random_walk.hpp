#pragma once
// The benchmarks' keyframe walk (bench_spline.cpp's build rows and spline_passes.cpp's pass
// breakdown use the same sets, so their numbers compare).

#include <cstdint>
#include <random>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::bench {

/// Keyframes at t = 0, 1, ..., n: R_{i+1} = R_i exp(step u_i), u_i uniform on the sphere.
inline std::vector<rcubic::Keyframe> random_walk(int n, double step, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  auto unit = [&] {
    const rcubic::Vec3<double> v{g(rng), g(rng), g(rng)};
    return v / rcubic::norm(v);
  };
  std::vector<rcubic::Keyframe> keys;
  rcubic::SO3<double> R = rcubic::SO3<double>::exp(2.0 * unit());
  for (int i = 0; i <= n; ++i) {
    keys.push_back({static_cast<double>(i), R});
    R = R * rcubic::SO3<double>::exp(step * unit());
  }
  return keys;
}

}  // namespace rcubic::bench
