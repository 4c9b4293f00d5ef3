// BM_V2_legacy, BM_xhat_legacy: bench_approx.cpp's BM_V2 and BM_xhat on the kernels before the
// unification, in the same binary and run (see README.md).
#include <benchmark/benchmark.h>

#include "legacy_cases.hpp"

namespace {

constexpr int kTimes = 64;

template <class Eval>
void run(benchmark::State& state, Eval eval) {
  const auto& ng = rcubic::legacy_bench::approximants()[static_cast<std::size_t>(state.range(0))];
  const auto times = rcubic::legacy_bench::grid(ng.t0(), 2.0, kTimes);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = eval(ng, times[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kTimes - 1);
  }
}

void BM_V2_legacy(benchmark::State& state) {
  run(state, [](const auto& ng, double t) { return ng.V2(t); });
}
void BM_xhat_legacy(benchmark::State& state) {
  run(state, [](const auto& ng, double t) { return ng.x(t); });
}

BENCHMARK(BM_V2_legacy)->DenseRange(0, 1);
BENCHMARK(BM_xhat_legacy)->DenseRange(0, 1);

}  // namespace
