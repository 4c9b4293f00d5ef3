// The cost floor of x^(t) (issue 4): a kernel with x^'s operation mix, timed in the same run
// as the closed forms so that "how close to the floor" is a ratio, not a comparison of
// absolute times across runs. The mix: 2 sin/cos pairs, 2 square roots, 2 divisions and
// about 250 dependent scalar flops of 3-vector work (cross products, scaled sums, dots).
// BM_floor_glibc uses std::sin/std::cos (glibc's scalar trig, as in the 85-95 ns
// reference), BM_floor_fast uses rcubic's detail::fast_sincos, as x^ itself does.
#include <benchmark/benchmark.h>

#include <cmath>

#include <rcubic/math/fast_sincos.hpp>
#include <rcubic/vec3.hpp>

namespace {

using V3 = rcubic::Vec3<double>;

constexpr int kTimes = 64;

// 16 rounds of (cross product: 9 flops, scaled sum: 6 flops) = 240 flops, plus the
// normalisations (2 x (dot 5 + sqrt + div + scale 3)): about 260 flops in all.
template <class SinCos>
[[gnu::noinline]] V3 kernel(double t, SinCos sincos) {
  double s1, c1, s2, c2;
  sincos(1.3 * t + 0.2, s1, c1);
  sincos(0.7 * t - 0.1, s2, c2);
  V3 a{c1, s1, 0.3};
  V3 b{0.2, c2, s2};
  for (int k = 0; k < 8; ++k) {
    a = a + 0.25 * rcubic::cross(a, b);
    b = b + 0.25 * rcubic::cross(b, a);
  }
  const double na = std::sqrt(rcubic::dot(a, a));
  a = (1.0 / na) * a;
  const double nb = std::sqrt(rcubic::dot(b, b));
  b = (1.0 / nb) * b;
  return a + b;
}

template <class SinCos>
void run(benchmark::State& state, SinCos sincos) {
  double times[kTimes];
  for (int i = 0; i < kTimes; ++i)
    times[i] = 2.0 * (i + 1) / kTimes;
  int i = 0;
  for (auto _ : state) {
    V3 r = kernel(times[i], sincos);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kTimes - 1);
  }
}

void BM_floor_glibc(benchmark::State& state) {
  run(state, [](double x, double& s, double& c) {
    s = std::sin(x);
    c = std::cos(x);
  });
}
void BM_floor_fast(benchmark::State& state) {
  run(state, [](double x, double& s, double& c) { rcubic::detail::fast_sincos(x, s, c); });
}

BENCHMARK(BM_floor_glibc);
BENCHMARK(BM_floor_fast);

}  // namespace
