// CVODE (Adams and BDF) at rtol 1e-6 ... 1e-12: (a) one output time per solve (a fresh solve
// from t0 every iteration, t cycling through the same 64 times in [t0, t0 + 2] as the closed
// forms), and (b) amortised over 100 and 1000 sorted output times on [t0, t0 + 10].
// Costs are per evaluation (items_per_second counts outputs); counters give the max errors.
#include <benchmark/benchmark.h>

#include "bench_cases.hpp"

namespace {

using rcubic::bench::Case;

rcubic::CvodeOptions options(int neg_log_rtol, bool bdf) {
  rcubic::CvodeOptions o;
  o.rtol = std::pow(10.0, -neg_log_rtol);
  o.atol = o.rtol * 1e-3;
  o.method = bdf ? rcubic::CvodeMethod::bdf : rcubic::CvodeMethod::adams;
  o.max_steps_between_outputs = 1000000;
  return o;
}

/// args: case, -log10(rtol), bdf
void BM_cvode_single_time(benchmark::State& state) {
  const Case& c = rcubic::bench::cases()[static_cast<std::size_t>(state.range(0))];
  const bool bdf = state.range(2) != 0;
  state.SetLabel(std::string(c.name) + (bdf ? " bdf" : " adams"));
  rcubic::CvodeSolver solver(options(static_cast<int>(state.range(1)), bdf));
  const auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kShortSpan, 64);
  std::size_t i = 0;
  for (auto _ : state) {
    const double tt[1] = {times[i]};
    auto sol = solver.solve(c.data, c.x0, tt);
    benchmark::DoNotOptimize(sol.samples.back().x);
    i = (i + 1) & 63;
  }
  std::vector<rcubic::CubicState<double>> got;
  for (double t : times) {
    const double tt[1] = {t};
    got.push_back(solver.solve(c.data, c.x0, tt).samples.back());
  }
  rcubic::bench::report_errors(state, got, rcubic::bench::reference(c, times));
  state.SetItemsProcessed(state.iterations());
}

/// args: case, -log10(rtol), bdf, number of outputs on [t0, t0 + 10]
void BM_cvode_amortised(benchmark::State& state) {
  const Case& c = rcubic::bench::cases()[static_cast<std::size_t>(state.range(0))];
  const bool bdf = state.range(2) != 0;
  const int n = static_cast<int>(state.range(3));
  state.SetLabel(std::string(c.name) + (bdf ? " bdf" : " adams"));
  rcubic::CvodeSolver solver(options(static_cast<int>(state.range(1)), bdf));
  auto times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, n);
  double shift = 0;
  for (auto _ : state) {
    shift = shift > 0.05 ? 0 : shift + 1e-4;  // move the grid a little every iteration
    for (double& t : times)
      t += 1e-6;
    auto sol = solver.solve(c.data, c.x0, times);
    benchmark::DoNotOptimize(sol.samples.back().x);
  }
  times = rcubic::bench::grid(c.data.t0(), rcubic::bench::kLongSpan, n);
  rcubic::bench::report_errors(state, solver.solve(c.data, c.x0, times).samples,
                               rcubic::bench::reference(c, times));
  state.SetItemsProcessed(state.iterations() * n);
}

// The issue's rtol 1e-6 ... 1e-12, and 1e-3, 1e-4 (Adams) so that the "CVODE at the accuracy
// x^ reaches" ratio compares with a CVODE run that is not far more accurate than x^.
void single_args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 2; ++c) {
    b->Args({c, 3, 0});
    b->Args({c, 4, 0});
    for (int bdf = 0; bdf < 2; ++bdf) {
      for (int r : {6, 8, 10, 12})
        b->Args({c, r, bdf});
    }
  }
}
void amortised_args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 2; ++c) {
    for (int bdf = 0; bdf < 2; ++bdf) {
      for (int r : {6, 8, 10, 12}) {
        for (int n : {100, 1000})
          b->Args({c, r, bdf, n});
      }
    }
  }
}

BENCHMARK(BM_cvode_single_time)->Apply(single_args)->ArgNames({"case", "rtol_exp", "bdf"});
BENCHMARK(BM_cvode_amortised)
    ->Apply(amortised_args)
    ->ArgNames({"case", "rtol_exp", "bdf", "outputs"});

}  // namespace
