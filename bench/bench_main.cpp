// rcubic-bench: cost per evaluation of numerical and (later) closed-form Riemannian cubics.
// Every benchmark varies its input across iterations so that nothing can be hoisted.
#include <benchmark/benchmark.h>

#include <rcubic/cvode.hpp>
#include <vector>

namespace {

using V3 = rcubic::Vec3<double>;

const rcubic::LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                              V3{0.0125, 0.0125, 0.0125});

/// CVODE from t0 to a single output time (a fresh solve every iteration); arg = -log10(rtol).
void BM_cvode_single_time(benchmark::State& state) {
  rcubic::CvodeOptions opts;
  opts.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  opts.atol = opts.rtol * 1e-3;
  rcubic::CvodeSolver solver(opts);
  double t = 0.5;
  for (auto _ : state) {
    t = t > 9.5 ? 0.5 : t + 0.37;
    const double tt[1] = {t};
    auto sol = solver.solve(kExample10, rcubic::SO3<double>(), tt);
    benchmark::DoNotOptimize(sol.samples.back().x);
  }
}
BENCHMARK(BM_cvode_single_time)->Arg(6)->Arg(8)->Arg(10)->Arg(12);

}  // namespace

BENCHMARK_MAIN();
