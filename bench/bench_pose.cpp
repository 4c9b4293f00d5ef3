// Pose splines (issue 22): the build and one evaluation of a pose spline (attitude and position
// through the same keyframes) against the attitude spline alone on the same keyframes, in one
// run: BM_pose_build/<n>/<step> and BM_pose_evaluate/<n>/<step> read against
// BM_spline_build/<n>/<step> and BM_spline_evaluate/<n>/<step> (bench_spline.cpp, the same
// keyframe walk and seeds). The positions are a random walk of unit steps.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <rcubic/pose.hpp>

#include "bench_evaluate.hpp"
#include "bench_random_walk.hpp"

namespace {

using V3 = rcubic::Vec3<double>;

constexpr double kSteps[] = {0.1, 0.5, 1.0};

/// The keyframes of bench_spline.cpp's row with the same arguments, and positions.
struct PoseKeys {
  std::vector<rcubic::Keyframe> keys;
  std::vector<V3> positions;
};
PoseKeys keys_for(const benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PoseKeys k{rcubic::bench::random_walk(n, kSteps[state.range(1)],
                                        1000 + static_cast<std::uint64_t>(n) * 10 +
                                            static_cast<std::uint64_t>(state.range(1))),
             {}};
  std::mt19937_64 rng(77);
  std::normal_distribution<double> g(0.0, 1.0);
  V3 p{};
  for (std::size_t i = 0; i < k.keys.size(); ++i) {
    k.positions.push_back(p);
    p = p + V3{g(rng), g(rng), g(rng)};
  }
  return k;
}

void BM_pose_build(benchmark::State& state) {
  const auto k = keys_for(state);
  const auto nat = rcubic::PoseEndCondition::natural();
  for (auto _ : state) {
    const rcubic::PoseSpline<> s(k.keys, k.positions, nat, nat);
    benchmark::DoNotOptimize(s.position_energy());
  }
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// One evaluate(t) (attitude with V, V', V'' and p, p', p'', p''') at pseudo-random t, cycling
/// through 1024 of them (BM_spline_evaluate's times).
void BM_pose_evaluate(benchmark::State& state) {
  const auto k = keys_for(state);
  const auto nat = rcubic::PoseEndCondition::natural();
  const rcubic::PoseSpline<> s(k.keys, k.positions, nat, nat);
  rcubic::bench::time_evaluations(state, s, k.keys.front().t, k.keys.back().t);
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

}  // namespace

BENCHMARK(BM_pose_build)->Args({100, 1})->Args({1000, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_pose_evaluate)->Args({100, 1})->Args({1000, 1});
