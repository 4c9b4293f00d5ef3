// The header-only RKMK4 integrator at 2 ... 256 steps per unit time, and the hybrid evaluator
// at tolerances 1e-4 ... 1e-8: per evaluation, one output per solve (t cycling through the same
// 64 times in [t0, t0 + 2] as the closed forms) and amortised over 1000 outputs on
// [t0, t0 + 10]. Counters give the max errors against CVODE at rtol 1e-13.
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/geometric.hpp>
#include <rcubic/integrators/hybrid.hpp>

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
  opt.accuracy = std::pow(10.0, -static_cast<double>(state.range(1)));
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

/// args: case. The ratios rcubic::HybridCosts holds: the CPU time of each part of
/// solve_hybrid over that of one accepted step of solve_geometric_adaptive (at rtol 1e-8 to
/// one output at t0 + 10). The integrator's output cost is what 1000 outputs on [t0, t0 + 10]
/// add beyond their steps; a panel is trusted_horizon(1, 2) over its panels in 2.
void BM_hybrid_cost_ratios(benchmark::State& state) {
  const Case& c = rcubic::bench::cases()[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(c.name);
  const double t0 = c.data.t0();
  const auto times = rcubic::bench::grid(t0, rcubic::bench::kLongSpan, 1000);
  const std::vector<double> end{t0 + rcubic::bench::kLongSpan};
  rcubic::GeometricAdaptiveOptions<double> opt;
  opt.rtol = 1e-8;
  opt.atol = 1e-10;
  const rcubic::NearlyGeodesic<double> closed(c.data, c.x0, c.data.V0());
  std::vector<rcubic::CubicState<double>> answers;
  answers.reserve(times.size());
  const auto cpu = [](auto&& f) {
    const std::clock_t a = std::clock();
    f();
    return static_cast<double>(std::clock() - a);
  };
  double step = 0, outputs = 0, construction = 0, panel = 0, answer = 0;
  long steps = 0, output_steps = 0;
  constexpr int kReps = 20;
  for (auto _ : state) {
    step += cpu([&] {
      for (int r = 0; r < kReps; ++r)
        steps += rcubic::solve_geometric_adaptive(c.data, c.x0, end, opt).stats.steps;
    });
    outputs += cpu([&] {
      for (int r = 0; r < kReps; ++r)
        output_steps += rcubic::solve_geometric_adaptive(c.data, c.x0, times, opt).stats.steps;
    });
    construction += cpu([&] {
      for (int r = 0; r < 100 * kReps; ++r) {
        const rcubic::NearlyGeodesic<double> g(c.data, c.x0, c.data.V0());
        benchmark::DoNotOptimize(g.beta());
      }
    });
    panel += cpu([&] {
      for (int r = 0; r < kReps; ++r)
        benchmark::DoNotOptimize(closed.trusted_horizon(1.0, rcubic::bench::kShortSpan));
    });
    answer += cpu([&] {
      for (int r = 0; r < kReps; ++r) {
        answers.clear();
        for (double t : times) {
          const auto v = closed.V2_jet(t);
          answers.push_back(rcubic::make_cubic_state(t, closed.x(t), v[0], v[1], v[2]));
        }
        benchmark::DoNotOptimize(answers.back().x);
      }
    });
  }
  const double per_step = step / static_cast<double>(steps);
  const double runs = static_cast<double>(state.iterations()) * kReps;
  state.counters["construction"] = construction / (100 * runs) / per_step;
  state.counters["horizon_panel"] =
      panel / runs / std::ceil(rcubic::bench::kShortSpan / closed.horizon_panel()) / per_step;
  state.counters["closed_form_answer"] =
      answer / (runs * static_cast<double>(times.size())) / per_step;
  state.counters["integrator_output"] = (outputs - per_step * static_cast<double>(output_steps)) /
                                        (runs * static_cast<double>(times.size())) / per_step;
}

void geometric_args(benchmark::internal::Benchmark* b) {
  for (int c = 0; c < 2; ++c) {
    for (int outputs : {1, 1000}) {
      for (int n : {2, 4, 8, 16, 32, 64, 128, 256})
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
BENCHMARK(BM_hybrid_cost_ratios)->Arg(0)->Arg(1)->ArgName("case");

}  // namespace
