#pragma once
// Seeded random inputs: every test that uses randomness is reproducible.

#include <cstdint>
#include <random>

#include <rcubic/vec3.hpp>

namespace rcubic::test {

class Random {
 public:
  explicit Random(std::uint32_t seed) : gen_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }

  /// A vector with components uniform in [-r, r].
  template <class S = double>
  Vec3<S> vec(double r) {
    return Vec3<S>{static_cast<S>(uniform(-r, r)), static_cast<S>(uniform(-r, r)),
                   static_cast<S>(uniform(-r, r))};
  }

  /// A direction times a length in [lo, hi].
  template <class S = double>
  Vec3<S> vec_with_norm(double lo, double hi) {
    Vec3<double> v;
    do {
      v = vec<double>(1.0);
    } while (squared_norm(v) < 1e-4 || squared_norm(v) > 1.0);
    v = v * (uniform(lo, hi) / norm(v));
    return Vec3<S>::cast(v);
  }

 private:
  std::mt19937 gen_;
};

}  // namespace rcubic::test
