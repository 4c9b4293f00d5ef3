// Closed forms (Theorems 2-4): cost per evaluation at one t, coefficients already built, and
// construction cost. t cycles through 64 times in [t0, t0 + 2] so nothing can be hoisted; each
// row's counters give the max error over those times against CVODE at rtol 1e-13.
#include <benchmark/benchmark.h>

#include "bench_cases.hpp"

namespace {

using rcubic::bench::Case;
using rcubic::bench::V3;

constexpr int kTimes = 64;

struct Fixture {
  const Case& c;
  rcubic::NearlyGeodesic<double> ng;
  std::vector<double> times;
  std::vector<rcubic::CubicState<double>> ref;
  explicit Fixture(const Case& cs)
      : c(cs),
        ng(cs.data, cs.x0, cs.D),
        times(rcubic::bench::grid(cs.data.t0(), rcubic::bench::kShortSpan, kTimes)),
        ref(rcubic::bench::reference(cs, times)) {}
};

const Fixture& fixture(int i) {
  static const std::vector<Fixture> f{Fixture(rcubic::bench::cases()[0]),
                                      Fixture(rcubic::bench::cases()[1])};
  return f[static_cast<std::size_t>(i)];
}

template <class Eval, class Error>
void run(benchmark::State& state, Eval eval, Error error) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = eval(f.ng, f.times[i]);
    benchmark::DoNotOptimize(r);
    i = (i + 1) & (kTimes - 1);
  }
  double worst = 0;
  for (std::size_t k = 0; k < f.times.size(); ++k) {
    worst = std::max(worst, error(f.ng, f.times[k], f.ref[k]));
  }
  state.counters["max_error"] = worst;
}

void BM_V1(benchmark::State& state) {
  run(
      state, [](const auto& ng, double t) { return ng.V1(t); },
      [](const auto& ng, double t, const rcubic::CubicState<double>& s) {
        return rcubic::norm(ng.V1(t) - s.V);
      });
}
void BM_V2(benchmark::State& state) {
  run(
      state, [](const auto& ng, double t) { return ng.V2(t); },
      [](const auto& ng, double t, const rcubic::CubicState<double>& s) {
        return rcubic::norm(ng.V2(t) - s.V);
      });
}
void BM_V2_jet(benchmark::State& state) {
  run(
      state, [](const auto& ng, double t) { return ng.V2_jet(t); },
      [](const auto& ng, double t, const rcubic::CubicState<double>& s) {
        const auto j = ng.V2_jet(t);
        return std::max(
            {rcubic::norm(j[0] - s.V), rcubic::norm(j[1] - s.dV), rcubic::norm(j[2] - s.ddV)});
      });
}
void BM_xhat(benchmark::State& state) {
  run(
      state, [](const auto& ng, double t) { return ng.x(t); },
      [](const auto& ng, double t, const rcubic::CubicState<double>& s) {
        return rcubic::bench::attitude_error(ng.x(t).matrix(), s.x.matrix());
      });
}
void BM_xhat_with_angular_velocity(benchmark::State& state) {
  run(
      state,
      [](const auto& ng, double t) { return std::make_pair(ng.x(t), ng.x_angular_velocity(t)); },
      [](const auto& ng, double t, const rcubic::CubicState<double>& s) {
        return rcubic::bench::attitude_error(ng.x(t).matrix(), s.x.matrix());
      });
}
void BM_construction(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  state.SetLabel(f.c.name);
  double scale = 1.0;
  for (auto _ : state) {
    scale = scale > 1.5 ? 1.0 : scale + 1e-3;  // vary the data so nothing is hoisted
    const rcubic::LieQuadratic<double> lq(f.c.data.t0(), f.c.data.V0(), scale * f.c.data.dV0(),
                                          f.c.data.ddV0());
    rcubic::NearlyGeodesic<double> ng(lq, f.c.x0, f.c.D);
    benchmark::DoNotOptimize(ng);
  }
}

BENCHMARK(BM_V1)->DenseRange(0, 1);
BENCHMARK(BM_V2)->DenseRange(0, 1);
BENCHMARK(BM_V2_jet)->DenseRange(0, 1);
BENCHMARK(BM_xhat)->DenseRange(0, 1);
BENCHMARK(BM_xhat_with_angular_velocity)->DenseRange(0, 1);
BENCHMARK(BM_construction)->DenseRange(0, 1);

}  // namespace
