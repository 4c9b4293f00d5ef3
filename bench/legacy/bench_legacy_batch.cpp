// BM_x_batch_legacy, BM_V2_batch_legacy: bench_batch.cpp's batch rows on the kernels before the
// unification, in the same binary and run (see README.md).
#include <benchmark/benchmark.h>

#include "legacy_cases.hpp"

namespace {

constexpr std::size_t kPoints = 1024;

template <class Out, class Eval>
void run(benchmark::State& state, Eval eval) {
  const auto& ng = rcubic::legacy_bench::approximants()[static_cast<std::size_t>(state.range(0))];
  std::vector<double> t = rcubic::legacy_bench::grid(ng.t0(), 2.0, static_cast<int>(kPoints));
  std::vector<Out> out(kPoints);
  for (auto _ : state) {
    for (double& ti : t)
      ti += 1e-9;  // new times every call
    eval(ng, t, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kPoints));
}

void BM_x_batch_legacy(benchmark::State& state) {
  run<rcubic::SO3<double>>(state, [](const auto& ng, const auto& t, auto& out) {
    ng.x_batch(t, out);
  });
}
void BM_V2_batch_legacy(benchmark::State& state) {
  run<rcubic::Vec3<double>>(state, [](const auto& ng, const auto& t, auto& out) {
    ng.V2_batch(t, out);
  });
}

BENCHMARK(BM_x_batch_legacy)->DenseRange(0, 1);
BENCHMARK(BM_V2_batch_legacy)->DenseRange(0, 1);

}  // namespace
