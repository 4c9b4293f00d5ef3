#pragma once
// Seeded random-walk keyframes for the spline tests: R_0 = exp(r) with r uniform in [-2, 2]^3,
// then R_{i+1} = R_i exp(step u_i), u_i uniform on the sphere.

#include <cstdint>
#include <vector>

#include <rcubic/so3.hpp>
#include <rcubic/spline.hpp>

#include "random.hpp"

namespace rcubic::test {

/// n + 1 keyframes of the walk at times time_of(i), i = 0..n.
template <class TimeOf>
std::vector<Keyframe> random_walk_at(int n, double step, std::uint32_t seed, TimeOf time_of) {
  Random rng(seed);
  std::vector<Keyframe> keys;
  SO3<double> R = SO3<double>::exp(rng.vec(2.0));
  for (int i = 0; i <= n; ++i) {
    keys.push_back(Keyframe{time_of(i), R});
    R = R * SO3<double>::exp(rng.vec_with_norm(step, step));
  }
  return keys;
}

/// The walk at t = t0 + i h.
inline std::vector<Keyframe> random_walk(int n, double step, std::uint32_t seed, double h = 1.0,
                                         double t0 = 0.0) {
  return random_walk_at(n, step, seed, [&](int i) { return t0 + i * h; });
}

}  // namespace rcubic::test
