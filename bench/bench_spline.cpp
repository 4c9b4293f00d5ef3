// Riemannian cubic splines (issue 5): build time for n = 10, 100, 1000 keyframes on random
// walks with 0.1, 0.5 and 1 rad steps (natural ends, unit time steps), and for n = 10^4,
// 3 10^4 and 10^5 with 0.1 and 0.5 rad steps (issue 26: the cost per keyframe of long
// trajectories), cost per evaluation, and, as counters, the Newton iterations, final residual,
// J, the heap the build holds per keyframe (bench_memory.hpp), and the ratios of J and of the
// peak |V'| of the C^2 rotation-vector baseline (support/rotvec_spline_baseline.hpp, scipy's
// RotationSpline construction with natural ends) to those of the true spline. Closed loops
// (issue 11): the build with periodic ends against natural ends on the same keyframes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <sys/resource.h>

#include <rcubic/spline.hpp>

#include "../support/rotvec_spline_baseline.hpp"
#include "support/exact_residual.hpp"
#include "support/irregular_keyframes.hpp"

#include "bench_evaluate.hpp"
#include "bench_memory.hpp"
#include "bench_random_walk.hpp"

namespace {

using V3 = rcubic::Vec3<double>;
using rcubic::SO3;

constexpr double kSteps[] = {0.1, 0.5, 1.0};

using rcubic::bench::random_walk;

std::vector<rcubic::Keyframe> keys_for(const benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double step = kSteps[state.range(1)];
  return random_walk(n, step, 1000 + static_cast<std::uint64_t>(n) * 10 + state.range(1));
}

/// Peak |V'| sampled at 32 points per segment, knots included.
template <class Spline>
double peak_acceleration(const Spline& s, const std::vector<rcubic::Keyframe>& keys) {
  double peak = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    for (int j = 0; j < 32; ++j) {
      const double t = keys[k].t + (keys[k + 1].t - keys[k].t) * j / 32.0;
      peak = std::max(peak, rcubic::norm(s.evaluate(t).dV));
    }
  }
  return std::max(peak, rcubic::norm(s.evaluate(keys.back().t).dV));
}

/// The memory of one more build, as counters per keyframe (n segments): `peak_B_per_key` the
/// most heap the build held at once (the solver's passes, the Newton system and the result),
/// `held_B_per_key` what the finished spline keeps (its dense output, knot data, keyframes),
/// both the bytes requested through operator new as malloc_usable_size counts them (reserved
/// but untouched capacity included; bench_memory.hpp); `page_faults_per_key` the minor page
/// faults of the process during the build and the spline's destruction (getrusage), the first
/// touches of memory the kernel had to map.
template <class Build>
void count_heap(benchmark::State& state, std::size_t n, Build build) {
  rusage before{}, after{};
  getrusage(RUSAGE_SELF, &before);
  const rcubic::bench::HeapUse use = rcubic::bench::heap_use(build);
  getrusage(RUSAGE_SELF, &after);
  const auto per_key = [n](auto v) { return static_cast<double>(v) / static_cast<double>(n); };
  state.counters["peak_B_per_key"] = per_key(use.peak);
  state.counters["held_B_per_key"] = per_key(use.held);
  state.counters["page_faults_per_key"] = per_key(after.ru_minflt - before.ru_minflt);
}

/// args: n (segments), step index (0.1, 0.5, 1 rad)
void BM_spline_build(benchmark::State& state) {
  const auto keys = keys_for(state);
  const auto nat = rcubic::EndCondition::natural();
  for (auto _ : state) {
    const rcubic::CubicSpline s(keys, nat, nat);
    benchmark::DoNotOptimize(s.energy());
  }
  count_heap(state, keys.size() - 1, [&] { return rcubic::CubicSpline(keys, nat, nat); });
  const rcubic::CubicSpline s(keys, nat, nat);
  const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
  state.counters["newton_iterations"] = s.iterations();  // "iterations" is Benchmark's own
  state.counters["residual"] = s.residual();
  state.counters["J"] = s.energy();
  state.counters["J_ratio_baseline"] = base.energy() / s.energy();
  state.counters["peak_dV_ratio_baseline"] =
      peak_acceleration(base, keys) / peak_acceleration(s, keys);
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// The build with SplineOptions::threads = range(2), timed in wall-clock time (the workers'
/// CPU time is not the calling thread's): the threads = 1 row is the serial build timed the
/// same way, so the ratio of the two rows of one run is the speed-up.
void BM_spline_build_threads(benchmark::State& state) {
  const auto keys = keys_for(state);
  const auto nat = rcubic::EndCondition::natural();
  rcubic::SplineOptions options;
  options.threads = static_cast<int>(state.range(2));
  for (auto _ : state) {
    const rcubic::CubicSpline s(keys, nat, nat, options);
    benchmark::DoNotOptimize(s.energy());
  }
  count_heap(state, keys.size() - 1, [&] { return rcubic::CubicSpline(keys, nat, nat, options); });
  const rcubic::CubicSpline s(keys, nat, nat, options);
  state.counters["newton_iterations"] = s.iterations();
  state.counters["residual"] = s.residual();
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// The baseline's own construction time, for scale.
void BM_rotvec_baseline_build(benchmark::State& state) {
  const auto keys = keys_for(state);
  for (auto _ : state) {
    const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
    benchmark::DoNotOptimize(&base);
  }
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// The build's ratio to the look-alike's, measured so that the machine's drift cancels: each
/// iteration times a block of 8 spline builds and a block of 8 look-alike builds (blocks, not
/// alternate builds, so each keeps its caches warm as in its own row; which block goes first
/// alternates), and the counters are the medians over the iterations of each per-build time
/// and of the iteration's ratio of the two (`ratio`, paired, so drift between iterations
/// cancels too). Wall-clock time. On these shared machines BM_spline_build and
/// BM_rotvec_baseline_build, run seconds apart, drift apart by up to 40 %; blocks a few
/// milliseconds apart see the same machine. n = 100 only: at n = 1000 the blocks disturb
/// each other (the look-alike took 7-10.6 ms per build there, against 6.2 ms in its own row:
/// the spline's freed megabytes change what its allocations cost), which would flatter the
/// ratio.
void BM_spline_build_vs_baseline(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  constexpr int kBlock = 8;
  const auto keys = keys_for(state);
  const auto nat = rcubic::EndCondition::natural();
  std::vector<double> spline_us, baseline_us, ratios;
  auto block_us = [](auto&& build) {
    const auto t0 = clock::now();
    for (int i = 0; i < kBlock; ++i)
      build();
    return std::chrono::duration<double, std::micro>(clock::now() - t0).count() / kBlock;
  };
  auto spline = [&] {
    const rcubic::CubicSpline s(keys, nat, nat);
    benchmark::DoNotOptimize(s.energy());
  };
  auto baseline = [&] {
    const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
    benchmark::DoNotOptimize(&base);
  };
  bool spline_first = true;
  for (auto _ : state) {
    double a = 0, b = 0;
    if (spline_first) {
      a = block_us(spline);
      b = block_us(baseline);
    } else {
      b = block_us(baseline);
      a = block_us(spline);
    }
    spline_first = !spline_first;
    spline_us.push_back(a);
    baseline_us.push_back(b);
    ratios.push_back(a / b);
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  state.counters["spline_us"] = median(spline_us);
  state.counters["baseline_us"] = median(baseline_us);
  state.counters["ratio"] = median(ratios);
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// The exact residual against a long double re-integration of the knot data
/// (tests/support/exact_residual.hpp) on hard irregular sets, natural ends: the build's time,
/// and as counters residual() (`reported`), the long double one (`true_residual`) and the
/// largest scaled difference of the segment ends (`discrepancy`). Arg: the set.
void BM_spline_exact_residual(benchmark::State& state) {
  struct Set {
    const char* name;
    std::vector<rcubic::Keyframe> keys;
  };
  auto walk = [](double amax, double ratio, unsigned seed) {
    return rcubic::test::irregular_walk(amax, ratio, seed);
  };
  const Set sets[] = {{"walk(1.0, 10, 6)", walk(1.0, 10, 6)},
                      {"walk(1.0, 10, 8)", walk(1.0, 10, 8)},
                      {"walk(1.5, 10, 3)", walk(1.5, 10, 3)},
                      {"walk(1.5, 10, 1)", walk(1.5, 10, 1)},
                      {"walk(2.5, 3, 1)", walk(2.5, 3, 1)},
                      {"walk(0.5, 1, 1)", walk(0.5, 1, 1)},
                      {"walk(1.0, 10, 1)", walk(1.0, 10, 1)},
                      {"walk(2.5, 10, 2)", walk(2.5, 10, 2)},
                      {"walk(2.5, 10, 5)", walk(2.5, 10, 5)},
                      {"smooth(0.8, 1)", rcubic::test::smooth_irregular_motion(0.8, 1)},
                      {"smooth(0.8, 4)", rcubic::test::smooth_irregular_motion(0.8, 4)}};
  const Set& set = sets[state.range(0)];
  const auto nat = rcubic::EndCondition::natural();
  for (auto _ : state) {
    const rcubic::CubicSpline s(set.keys, nat, nat);
    benchmark::DoNotOptimize(s.energy());
  }
  const rcubic::CubicSpline s(set.keys, nat, nat);
  const auto c = rcubic::test::check_exact_residual(s, set.keys);
  state.counters["reported"] = c.reported;
  state.counters["true_residual"] = c.long_double;
  state.counters["discrepancy"] = c.discrepancy;
  state.SetLabel(set.name);
}

/// One evaluate(t) (x, V, V', V'') at pseudo-random t, cycling through 1024 of them.
void BM_spline_evaluate(benchmark::State& state) {
  const auto keys = keys_for(state);
  const auto nat = rcubic::EndCondition::natural();
  const rcubic::CubicSpline s(keys, nat, nat);
  rcubic::bench::time_evaluations(state, s, keys.front().t, keys.back().t);
  state.SetLabel("step " + std::to_string(kSteps[state.range(1)]).substr(0, 3) + " rad");
}

/// Builds the natural spline through keys_of(seed) for seeds 1..seeds and records, in the
/// counters converged_of_<seeds>, slowest_converged_ms and slowest_failure_ms, how many
/// converged and the slowest wall time of each outcome (the last benchmark iteration's).
template <class KeysOf>
void count_converged(benchmark::State& state, unsigned seeds, KeysOf keys_of,
                     const rcubic::EndCondition& ends = rcubic::EndCondition::natural()) {
  int converged = 0;
  double slowest_ok = 0, slowest_fail = 0;
  for (auto _ : state) {
    converged = 0;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      const auto keys = keys_of(seed);
      const auto t0 = std::chrono::steady_clock::now();
      bool ok = true;
      try {
        const rcubic::CubicSpline s(keys, ends, ends);
        benchmark::DoNotOptimize(s.energy());
      } catch (const rcubic::convergence_error&) {
        ok = false;
      }
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      (ok ? slowest_ok : slowest_fail) = std::max(ok ? slowest_ok : slowest_fail, ms);
      converged += ok ? 1 : 0;
    }
  }
  state.counters["converged_of_" + std::to_string(seeds)] = converged;
  state.counters["slowest_converged_ms"] = slowest_ok;
  state.counters["slowest_failure_ms"] = slowest_fail;
}

/// One row of the convergence table (docs/benchmarks.md; row 5, ratio 30, is beyond issue
/// 10's classes, where sets fail): 8 seeds; counters: how many
/// converged, the slowest converged build and the slowest failure (wall ms).
void BM_spline_irregular_family(benchmark::State& state) {
  constexpr double rows[][2] = {{1.0, 10}, {1.5, 3}, {1.5, 10}, {2.5, 3}, {2.5, 10}, {2.5, 30}};
  const auto& row = rows[state.range(0)];
  count_converged(
      state, 8, [&](unsigned seed) { return rcubic::test::irregular_walk(row[0], row[1], seed); });
  state.SetLabel("0.2-" + std::to_string(row[0]).substr(0, 3) + " rad, ratio " +
                 std::to_string(static_cast<int>(row[1])));
}

/// The same walks closed into loops (the tests' irregular_loop), periodic ends; rows 0-2:
/// 0.2-1.0, 1.5, 2.5 rad, ratio 10; counters as above.
void BM_spline_irregular_loop(benchmark::State& state) {
  constexpr double amax[] = {1.0, 1.5, 2.5};
  const double a = amax[state.range(0)];
  count_converged(
      state, 8, [&](unsigned seed) { return rcubic::test::irregular_loop(a, 10, seed); },
      rcubic::EndCondition::periodic());
  state.SetLabel("0.2-" + std::to_string(a).substr(0, 3) + " rad, ratio 10, periodic");
}

/// n keyframes around the closed curve of rotation vectors r(phi) = a (cos phi, sin phi,
/// 0.3 sin 2 phi), a = 0.5 n / (2 pi), so that chords are at most about 0.5 rad; keyframe n is
/// keyframe 0; unit time steps.
std::vector<rcubic::Keyframe> loop_keys(int n) {
  const double a = 0.5 * n / (2 * M_PI);
  std::vector<rcubic::Keyframe> keys;
  for (int k = 0; k <= n; ++k) {
    const double phi = 2 * M_PI * k / n;
    const V3 r{a * std::cos(phi), a * std::sin(phi), 0.3 * a * std::sin(2 * phi)};
    keys.push_back({static_cast<double>(k), k == n ? keys.front().R : SO3<double>::exp(r)});
  }
  return keys;
}

/// args: n (segments), ends (0 natural, 1 periodic) on loop_keys(n).
void BM_spline_build_loop(benchmark::State& state) {
  const auto keys = loop_keys(static_cast<int>(state.range(0)));
  const bool periodic = state.range(1) == 1;
  const auto ends = periodic ? rcubic::EndCondition::periodic() : rcubic::EndCondition::natural();
  for (auto _ : state) {
    const rcubic::CubicSpline s(keys, ends, ends);
    benchmark::DoNotOptimize(s.energy());
  }
  const rcubic::CubicSpline s(keys, ends, ends);
  state.counters["newton_iterations"] = s.iterations();
  state.counters["residual"] = s.residual();
  state.SetLabel(periodic ? "periodic" : "natural");
}

/// Smooth motions up to 6 rad/s at irregular times (the tests' smooth_irregular_motion), the
/// longest interval 0.4 s (row 0) or 0.8 s (row 1), 6 seeds; counters as above.
void BM_spline_smooth_irregular(benchmark::State& state) {
  const double hmax = state.range(0) == 0 ? 0.4 : 0.8;
  count_converged(state, 6,
                  [&](unsigned seed) { return rcubic::test::smooth_irregular_motion(hmax, seed); });
  state.SetLabel("hmax " + std::to_string(hmax).substr(0, 3) + " s");
}

void spline_args(benchmark::internal::Benchmark* b) {
  for (int n : {10, 100, 1000}) {
    for (int step = 0; step < 3; ++step)
      b->Args({n, step});
  }
}

/// Long trajectories (issue 26), 0.1 and 0.5 rad steps: seconds per build at n = 10^5, so the
/// bench smoke test (bench/CMakeLists.txt) leaves these rows out, by their n of 5 digits or more.
void long_spline_args(benchmark::internal::Benchmark* b) {
  for (int n : {10000, 30000, 100000}) {
    for (int step = 0; step < 2; ++step)
      b->Args({n, step});
  }
}

}  // namespace

BENCHMARK(BM_spline_build)
    ->Apply(spline_args)
    ->Apply(long_spline_args)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_rotvec_baseline_build)
    ->Apply(spline_args)
    ->Apply(long_spline_args)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spline_build_vs_baseline)->ArgsProduct({{100}, {1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_spline_exact_residual)
    ->DenseRange(0, 10)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_spline_build_threads)
    ->ArgsProduct({{100, 200, 400, 1000, 10000, 100000}, {1}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spline_evaluate)->Apply(spline_args);
BENCHMARK(BM_spline_build_loop)
    ->ArgsProduct({{10, 100, 1000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_spline_irregular_family)
    ->DenseRange(0, 5)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_spline_irregular_loop)->DenseRange(0, 2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_spline_smooth_irregular)
    ->DenseRange(0, 1)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
