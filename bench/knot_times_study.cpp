// rcubic-knot-times: optimise_times and retimed on issue 20's families, with their defaults,
// one line per case: iterations, converged, J before and after, relative gradient, solves, and
// the per-segment retiming's iterations, convergence and duration (docs/benchmarks.md, "Knot
// times"). Usage: rcubic-knot-times (no arguments).
#include <cstdio>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <vector>

#include "support/planning_keyframes.hpp"

namespace {

using Spline = rcubic::CubicSpline<>;

template <class R>
int solves_of(const R& r) {
  if constexpr (requires { r.solves; }) {
    return r.solves;
  } else {
    return -1;  // the result does not say
  }
}

template <class R>
int converged_of(const R& r) {
  if constexpr (requires { r.converged; }) {
    return r.converged ? 1 : 0;
  } else {
    return -1;  // the result does not say
  }
}

void report(const char* name, const Spline& s) {
  const auto o = rcubic::optimise_times(s);
  std::printf(
      "%-16s optimise_times iterations=%d converged=%d J_before=%.10g J_after=%.10g "
      "relative_gradient=%.3g solves=%d\n",
      name, o.iterations, converged_of(o), o.energy_before, o.energy_after,
      o.relative_energy_gradient, solves_of(o));
  const rcubic::Limits limits{.max_rate = 0.6 * rcubic::max_rate(s).value,
                              .max_acceleration = 0.6 * rcubic::max_acceleration(s).value};
  const auto r = rcubic::retimed(s, limits);
  std::printf("%-16s retimed iterations=%d converged=%d duration=%.10g uniform=%.10g\n", name,
              r.iterations, converged_of(r), r.spline.times().back() - r.spline.times().front(),
              r.uniform_duration);
  std::fflush(stdout);
}

}  // namespace

int main() {
  char name[32];
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::snprintf(name, sizeof name, "mild/%u", seed);
    const auto keys = rcubic::test::mild_walk(seed);
    report(name, Spline(keys, rcubic::EndCondition::natural(), rcubic::EndCondition::natural()));
  }
  const auto slew = rcubic::test::slew_keys();
  report("slew/natural",
         Spline(slew, rcubic::EndCondition::natural(), rcubic::EndCondition::natural()));
  report("slew/rest",
         Spline(slew, rcubic::EndCondition::clamped({}), rcubic::EndCondition::clamped({})));
}
