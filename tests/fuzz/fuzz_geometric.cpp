// libFuzzer target: the geometric integrator (rcubic/integrators/geometric.hpp), fixed-step and
// adaptive, on arbitrary data, times and options (finite and non-finite).
//
// Properties: every rejection is rcubic::invalid_argument (bad times or options) or
// rcubic::integration_error (too many steps, step-size underflow, non-finite state); on
// success there is one sample per output time, at that time, with V, V', V'', V''' finite,
// V''' = V'' x V, and x a rotation to rounding: ||x^T x - I||_F <= 16 eps (1 + steps), the
// linear worst case of the split update x + x (exp(Omega) - I), a few ulps per step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

#include <rcubic/integrators/geometric.hpp>

#include "fuzz_input.hpp"

namespace {

using rcubic::fuzz::finite;
using rcubic::fuzz::require;
using V3 = rcubic::Vec3<double>;

/// Bounds the work of one input (the options themselves are fuzzed below these caps).
constexpr long kMaxSteps = 2000;

void check_solution(const rcubic::GeometricSolution<double>& sol,
                    const std::vector<double>& times) {
  require(sol.samples.size() == times.size(), "one sample per output time",
          static_cast<double>(sol.samples.size()));
  const double eps = std::numeric_limits<double>::epsilon();
  const double drift_bound = 16 * eps * (1 + static_cast<double>(sol.stats.steps));
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto& s = sol.samples[i];
    require(s.t == times[i], "sample time differs from the output time", s.t);
    require(finite(s.V) && finite(s.dV) && finite(s.ddV) && finite(s.dddV), "non-finite state",
            s.t);
    const V3 third = rcubic::LieQuadratic<double>::third_derivative(s.V, s.ddV);
    require(third[0] == s.dddV[0] && third[1] == s.dddV[1] && third[2] == s.dddV[2],
            "V''' != V'' x V");
    rcubic::fuzz::require_rotation(s.x.matrix(), drift_bound, "x drifted off SO(3)");
  }
}

template <class F>
void solve_or_reject(const char* what, F&& f, const std::vector<double>& times) {
  try {
    check_solution(f(), times);
  } catch (const rcubic::invalid_argument&) {
  } catch (const rcubic::integration_error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s threw an undocumented exception: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rcubic::fuzz::ByteReader in(data, size);
  const std::uint8_t mode = in.byte();
  const double t0 = in.any_double();
  const V3 V = in.any_vec3(), dV = in.any_vec3(), ddV = in.any_vec3();
  const auto x0 = rcubic::SO3<double>::exp(V3{in.finite_double(), in.finite_double(), 0.25});
  std::vector<double> times;
  const int n = 1 + in.byte() % 6;
  double t = t0;
  for (int i = 0; i < n; ++i) {
    // Mostly increasing offsets (the valid regime), sometimes arbitrary values.
    const std::uint8_t how = in.byte();
    const double v = in.any_double();
    t = (how & 3) != 0 ? t + std::abs(v) : v;
    times.push_back(t);
    in.note("time", t);
  }

  std::optional<rcubic::LieQuadratic<double>> lq;
  try {
    lq.emplace(t0, V, dV, ddV);
  } catch (const rcubic::invalid_argument&) {
    return 0;
  }
  if ((mode & 1) == 0) {
    rcubic::GeometricFixedOptions<double> opt;
    opt.steps_per_unit = (mode & 2) != 0 ? in.any_double() : opt.steps_per_unit;
    const long fuzzed_max = static_cast<long>(in.u16()) - 100;
    opt.max_steps_between_outputs = std::min(fuzzed_max, kMaxSteps / n);
    in.note("steps_per_unit", opt.steps_per_unit);
    in.note("max_steps", static_cast<double>(opt.max_steps_between_outputs));
    solve_or_reject(
        "solve_geometric_fixed", [&] { return rcubic::solve_geometric_fixed(*lq, x0, times, opt); },
        times);
  } else {
    rcubic::GeometricAdaptiveOptions<double> opt;
    if ((mode & 2) != 0) opt.rtol = in.any_double();
    if ((mode & 4) != 0) opt.atol = in.any_double();
    if ((mode & 8) != 0) opt.initial_step = in.any_double();
    const long fuzzed_max = static_cast<long>(in.u16()) - 100;
    opt.max_attempts_between_outputs = std::min(fuzzed_max, kMaxSteps / n);
    in.note("rtol", opt.rtol);
    in.note("atol", opt.atol);
    in.note("initial_step", opt.initial_step);
    in.note("max_steps", static_cast<double>(opt.max_attempts_between_outputs));
    solve_or_reject(
        "solve_geometric_adaptive",
        [&] { return rcubic::solve_geometric_adaptive(*lq, x0, times, opt); }, times);
  }
  return 0;
}
