// Planning on splines (issue 11), 100 keyframes: the exact extrema, retimed_uniform, retimed,
// optimise_times (and both on issue 20's knot-time families), and sampling per point: through
// `sample`, and the spline's batch evaluate on sorted and shuffled times against one evaluate(t)
// per point. Counters give what each call achieved (duration ratios, J before and after,
// iterations), so that the cost is read next to the result.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <vector>

#include "support/planning_keyframes.hpp"

namespace {

using V3 = rcubic::Vec3<double>;
using rcubic::SO3;

/// 101 keyframes at t = 0, 1, ..., 100 on a random walk with steps uniform in [0.1, 1] rad
/// (uneven, so that per-interval retiming and time optimisation have work to do).
std::vector<rcubic::Keyframe> planning_keys() {
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> step(0.1, 1.0);
  std::vector<rcubic::Keyframe> keys;
  SO3<double> R = SO3<double>::identity();
  for (int i = 0; i <= 100; ++i) {
    keys.push_back({static_cast<double>(i), R});
    const V3 v{g(rng), g(rng), g(rng)};
    R = R * SO3<double>::exp(v * (step(rng) / rcubic::norm(v)));
  }
  return keys;
}

const rcubic::CubicSpline<>& planning_spline() {
  static const auto keys = planning_keys();
  static const rcubic::CubicSpline s(keys, rcubic::EndCondition::natural(),
                                     rcubic::EndCondition::natural());
  return s;
}

/// Limits at 60 % of the spline's own peaks, so that both bind somewhere.
rcubic::Limits limits_for(const rcubic::CubicSpline<>& s) {
  return rcubic::Limits{.max_rate = 0.6 * rcubic::max_rate(s).value,
                        .max_acceleration = 0.6 * rcubic::max_acceleration(s).value};
}
rcubic::Limits planning_limits() {
  return limits_for(planning_spline());
}

double duration(const rcubic::CubicSpline<>& s) {
  return s.times().back() - s.times().front();
}

/// The solve alone, for scale (every retiming and optimisation step is one).
void BM_planning_solve_100(benchmark::State& state) {
  const auto keys = planning_keys();
  for (auto _ : state) {
    const rcubic::CubicSpline s(keys, rcubic::EndCondition::natural(),
                                rcubic::EndCondition::natural());
    benchmark::DoNotOptimize(s.energy());
  }
}

/// max_rate and max_acceleration over all 100 segments (certified root search).
void BM_planning_extrema_100(benchmark::State& state) {
  const auto& s = planning_spline();
  for (auto _ : state) {
    benchmark::DoNotOptimize(rcubic::max_rate(s).value);
    benchmark::DoNotOptimize(rcubic::max_acceleration(s).value);
  }
}

void BM_planning_retimed_uniform_100(benchmark::State& state) {
  const auto& s = planning_spline();
  const auto limits = planning_limits();
  for (auto _ : state) {
    const auto u = rcubic::retimed_uniform(s, limits);
    benchmark::DoNotOptimize(u.spline.energy());
  }
  state.counters["duration_ratio"] =
      duration(rcubic::retimed_uniform(s, limits).spline) / duration(s);
}

/// retimed on `s` with its defaults; counters: the solves, whether it converged, and the
/// duration against the uniform retiming's.
void run_retimed(benchmark::State& state, const rcubic::CubicSpline<>& s,
                 const rcubic::Limits& limits) {
  for (auto _ : state) {
    const auto r = rcubic::retimed(s, limits);
    benchmark::DoNotOptimize(r.spline.energy());
  }
  const auto r = rcubic::retimed(s, limits);
  state.counters["solves"] = r.iterations;
  state.counters["converged"] = r.converged;
  state.counters["duration_vs_uniform"] = duration(r.spline) / r.uniform_duration;
}

/// optimise_times on `s` with its defaults; counters: J before and after, the relative
/// gradient, iterations, solves, whether it converged.
void run_optimise_times(benchmark::State& state, const rcubic::CubicSpline<>& s) {
  for (auto _ : state) {
    const auto r = rcubic::optimise_times(s);
    benchmark::DoNotOptimize(r.energy_after);
  }
  const auto r = rcubic::optimise_times(s);
  state.counters["J_before"] = r.energy_before;
  state.counters["J_after"] = r.energy_after;
  state.counters["relative_gradient"] = r.relative_energy_gradient;
  state.counters["iterations"] = r.iterations;
  state.counters["solves"] = r.solves;
  state.counters["converged"] = r.converged;
}

void BM_planning_retimed_100(benchmark::State& state) {
  run_retimed(state, planning_spline(), planning_limits());
}

void BM_planning_optimise_times_100(benchmark::State& state) {
  run_optimise_times(state, planning_spline());
}

/// Issue 20's knot-time families (tests/support/planning_keyframes.hpp): seeds 1-5 of the mild
/// 30-keyframe walk (natural ends), 6 the 12-keyframe slew with natural ends, 7 at rest at both
/// ends.
rcubic::CubicSpline<> knot_time_case(std::int64_t which) {
  using rcubic::EndCondition;
  if (which <= 5) {
    return {rcubic::test::mild_walk(static_cast<unsigned>(which)), EndCondition::natural(),
            EndCondition::natural()};
  }
  const auto end = which == 6 ? EndCondition::natural() : EndCondition::clamped(V3{});
  return {rcubic::test::slew_keys(), end, end};
}

/// optimise_times with its defaults on the family.
void BM_planning_optimise_times_family(benchmark::State& state) {
  run_optimise_times(state, knot_time_case(state.range(0)));
}

/// retimed with its defaults on the family, limits at 60 % of the spline's peaks.
void BM_planning_retimed_family(benchmark::State& state) {
  const auto s = knot_time_case(state.range(0));
  run_retimed(state, s,
              rcubic::Limits{.max_rate = 0.6 * rcubic::max_rate(s).value,
                             .max_acceleration = 0.6 * rcubic::max_acceleration(s).value});
}

/// sample_uniform of 10^4 sorted points; items = points, so the time per item is per point.
void BM_planning_sample_per_point_100(benchmark::State& state) {
  const auto& s = planning_spline();
  const auto t = rcubic::uniform_times(s, 10000);
  std::vector<rcubic::SplineSample> out(t.size());
  for (auto _ : state) {
    rcubic::sample(s, std::span<const double>(t), std::span(out));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(t.size()));
}

/// `points` times spread evenly over [t_0, t_n] (sorted), or the same times shuffled.
std::vector<double> sampling_times(std::int64_t points, bool sorted) {
  std::vector<double> t =
      rcubic::uniform_times(planning_spline(), static_cast<std::size_t>(points));
  if (!sorted) std::shuffle(t.begin(), t.end(), std::mt19937_64(7));
  return t;
}

/// Samples state.range(0) times (sorted, or the same times shuffled) into a preallocated
/// buffer, through the batch member or one evaluate(t) (binary search) per point; items =
/// points, so the time per item is per point.
void sample_into_buffer(benchmark::State& state, bool sorted, bool batch) {
  const auto& s = planning_spline();
  const auto t = sampling_times(state.range(0), sorted);
  std::vector<rcubic::SplineSample> out(t.size());
  for (auto _ : state) {
    if (batch) {
      s.evaluate(t, out);
    } else {
      for (std::size_t k = 0; k < t.size(); ++k)
        out[k] = s.evaluate(t[k]);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

/// The batch member on sorted times: each step found by walking from the previous time's.
void BM_sampling_batch_sorted_100(benchmark::State& state) {
  sample_into_buffer(state, true, true);
}

/// The same sorted times, one evaluate(t) (binary search) per point.
void BM_sampling_evaluate_per_point_100(benchmark::State& state) {
  sample_into_buffer(state, true, false);
}

/// The batch member on the same times shuffled: a search for every time behind its
/// predecessor (about half), and cache misses on the step table for all.
void BM_sampling_batch_unsorted_100(benchmark::State& state) {
  sample_into_buffer(state, false, true);
}

}  // namespace

BENCHMARK(BM_planning_solve_100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_extrema_100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_planning_retimed_uniform_100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_retimed_100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_optimise_times_100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_optimise_times_family)->DenseRange(1, 7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_retimed_family)->DenseRange(1, 7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_planning_sample_per_point_100)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sampling_batch_sorted_100)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sampling_evaluate_per_point_100)
    ->Arg(10000)
    ->Arg(1000000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_sampling_batch_unsorted_100)->Arg(10000)->Arg(1000000)->Unit(benchmark::kMicrosecond);
