// rcubic-bench-batch: the batch evaluators (x_batch, V2_batch), built with -O3 -march=native so
// that they vectorise across t, against the single evaluation in the same binary. 1024 times
// in [t0, t0 + 2] per call; costs are per point (items_per_second).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_cases.hpp"

namespace {

constexpr std::size_t kPoints = 1024;

struct Fixture {
  const rcubic::bench::Case& c;
  rcubic::NearlyGeodesic<double> ng;
  std::vector<double> times;
  explicit Fixture(const rcubic::bench::Case& cs)
      : c(cs),
        ng(cs.data, cs.x0, cs.D),
        times(rcubic::bench::grid(cs.data.t0(), rcubic::bench::kShortSpan, kPoints)) {}
};

const Fixture& fixture(int i) {
  static const std::vector<Fixture> f{Fixture(rcubic::bench::cases()[0]),
                                      Fixture(rcubic::bench::cases()[1])};
  return f[static_cast<std::size_t>(i)];
}

void BM_x_batch(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  std::vector<rcubic::SO3<double>> out(kPoints);
  std::vector<double> t = f.times;
  for (auto _ : state) {
    for (double& ti : t)
      ti += 1e-9;  // new times every call
    f.ng.x_batch(t, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kPoints));
}

void BM_V2_batch(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  std::vector<rcubic::Vec3<double>> out(kPoints);
  std::vector<double> t = f.times;
  for (auto _ : state) {
    for (double& ti : t)
      ti += 1e-9;
    f.ng.V2_batch(t, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kPoints));
}

/// The single evaluation in a loop, same flags, for the ratio.
void BM_x_loop(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  std::vector<rcubic::SO3<double>> out(kPoints);
  std::vector<double> t = f.times;
  for (auto _ : state) {
    for (double& ti : t)
      ti += 1e-9;
    for (std::size_t i = 0; i < kPoints; ++i)
      out[i] = f.ng.x(t[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kPoints));
}

void BM_V2_loop(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  std::vector<rcubic::Vec3<double>> out(kPoints);
  std::vector<double> t = f.times;
  for (auto _ : state) {
    for (double& ti : t)
      ti += 1e-9;
    for (std::size_t i = 0; i < kPoints; ++i)
      out[i] = f.ng.V2(t[i]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(kPoints));
}

BENCHMARK(BM_x_batch)->DenseRange(0, 1);
BENCHMARK(BM_x_loop)->DenseRange(0, 1);
BENCHMARK(BM_V2_batch)->DenseRange(0, 1);
BENCHMARK(BM_V2_loop)->DenseRange(0, 1);

}  // namespace

BENCHMARK_MAIN();
