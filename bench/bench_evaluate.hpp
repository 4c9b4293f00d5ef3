#pragma once
// The evaluation rows' timing loop (bench_spline.cpp's BM_spline_evaluate and bench_pose.cpp's
// BM_pose_evaluate time the same pseudo-random times, so that their rows compare).

#include <benchmark/benchmark.h>

#include <cstddef>
#include <random>
#include <vector>

namespace rcubic::bench {

/// One spline.evaluate(t) per iteration at pseudo-random t in [a, b], cycling through 1024.
template <class Spline>
void time_evaluations(benchmark::State& state, const Spline& spline, double a, double b) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(a, b);
  std::vector<double> times(1024);
  for (double& t : times)
    t = u(rng);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto p = spline.evaluate(times[i]);
    benchmark::DoNotOptimize(p);
    i = (i + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace rcubic::bench
