// The header-only RKMK4 integrator at 16 ... 256 steps per unit time, and the hybrid evaluator
// at tolerances 1e-4 ... 1e-8: per evaluation, one output per solve (t cycling through the same
// 64 times in [t0, t0 + 2] as the closed forms) and amortised over 1000 outputs on
// [t0, t0 + 10]. Counters give the max errors against CVODE at rtol 1e-13.
#include <benchmark/benchmark.h>

#include <rcubic/geometric.hpp>
#include <rcubic/hybrid.hpp>

#include "bench_cases.hpp"

namespace {

using rcubic::bench::Case;

/// args: case, steps per unit, outputs (1 = one output per solve on [t0, t0 + 2])
void BM_geometric_fixed(benchmark::State& state) {
  const Case& c = rcubic::bench::cases()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(c.name);
  rcubic::GeometricFixedOptions<double> opt;
  opt.steps_per_unit = static_cast<double>(state.range(1));
  const int outputs = static_cast<int>(state.range(2));
  std::vector<rcubic::CubicState<double>> got;
  std::vector<double> check;
  if (outputs == 1) {
    const auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kShortSpan, 64);
    std::size_t i = 0;
    for (auto _ : state) {
      const double tt[1] = {times[i]};
      auto sol = rcubic::solve_geometric_fixed(c.data, c.x0, tt, opt);
      benchmark::DoNotOptimize(sol.samples.back().x);
      i = (i + 1) & 63;
    }
    for (double t : times) {
      const double tt[1] = {t};
      got.push_back(rcubic::solve_geometric_fixed(c.data, c.x0, tt, opt).samples.back());
    }
    check = times;
    state.SetItemsProcessed(state.iterations());
  } else {
    auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, outputs);
    for (auto _ : state) {
      for (double& t : times)
        t += 1e-7;  // a new grid every iteration
      auto sol = rcubic::solve_geometric_fixed(c.data, c.x0, times, opt);
      benchmark::DoNotOptimize(sol.samples.back().x);
    }
    check = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, outputs);
    got = rcubic::solve_geometric_fixed(c.data, c.x0, check, opt).samples;
    state.SetItemsProcessed(state.iterations() * outputs);
  }
  rcubic::bench::report_errors(state, got, rcubic::bench::reference(c, check));
}

/// args: case, -log10(tol), outputs (1 = one output per solve on [t0, t0 + 2])
void BM_hybrid(benchmark::State& state) {
  const Case& c = rcubic::bench::cases()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(c.name);
  rcubic::HybridOptions<double> opt;
  opt.tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  const int outputs = static_cast<int>(state.range(2));
  std::vector<double> check;
  std::vector<rcubic::CubicState<double>> got;
  if (outputs == 1) {
    const auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kShortSpan, 64);
    std::size_t i = 0;
    for (auto _ : state) {
      const double tt[1] = {times[i]};
      auto sol = rcubic::solve_hybrid(c.data, c.x0, tt, opt);
      benchmark::DoNotOptimize(sol.samples.back().x);
      i = (i + 1) & 63;
    }
    long closed = 0;
    for (double t : times) {
      const double tt[1] = {t};
      const auto sol = rcubic::solve_hybrid(c.data, c.x0, tt, opt);
      closed += sol.stats.closed_form_answers;
      got.push_back(sol.samples.back());
    }
    state.counters["closed_form_share"] =
        static_cast<double>(closed) / static_cast<double>(times.size());
    check = times;
    state.SetItemsProcessed(state.iterations());
  } else {
    auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, outputs);
    for (auto _ : state) {
      for (double& t : times)
        t += 1e-7;
      auto sol = rcubic::solve_hybrid(c.data, c.x0, times, opt);
      benchmark::DoNotOptimize(sol.samples.back().x);
    }
    check = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, outputs);
    const auto sol = rcubic::solve_hybrid(c.data, c.x0, check, opt);
    got = sol.samples;
    state.counters["closed_form_share"] =
        static_cast<double>(sol.stats.closed_form_answers) / static_cast<double>(outputs);
    state.SetItemsProcessed(state.iterations() * outputs);
  }
  rcubic::bench::report_errors(state, got, rcubic::bench::reference(c, check));
}

void geometric_args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 2; ++c) {
    for (int outputs : {1, 1000}) {
      for (int n : {16, 32, 64, 128, 256})
        b->Args({c, n, outputs});
    }
  }
}
void hybrid_args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 2; ++c) {
    for (int outputs : {1, 1000}) {
      for (int tol : {4, 6, 8})
        b->Args({c, tol, outputs});
    }
  }
}

BENCHMARK(BM_geometric_fixed)->Apply(geometric_args)->ArgNames({"case", "steps", "outputs"});
BENCHMARK(BM_hybrid)->Apply(hybrid_args)->ArgNames({"case", "tol_exp", "outputs"});

}  // namespace
