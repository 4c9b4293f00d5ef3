// Where a spline build's time goes (docs/benchmarks.md, "Where a build's time goes"): for the 0.5
// rad random walk of BM_spline_build/<n>/1 (same keyframes), the CPU time of one pass over all
// segments from the rotation-vector warm start (detail::shoot) at each flow tolerance, with
// and without the variational equation, of the warm start and of one Newton direction (best
// of 30 each); then the chord iteration from that start with every residual integrated at
// the full accuracy (flow tolerance 1e-14) and the variational equation at 1e-3 and 1e-7,
// from that start and from the refined one (refine_initial_guess): the contraction the Jacobian
// strategy gets when no truncation error enters the residuals. First, what each structure of a
// build holds on the heap per keyframe (bench_memory.hpp: bytes requested through operator new,
// reserved capacity included) and which pass holds it, and the minor page faults of a whole build.
// Not a benchmark (no repetitions or statistics): a breakdown.
//
// Usage: rcubic-spline-passes [n, default 100] [memory: the heap table alone]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include <rcubic/spline.hpp>

#include <sys/resource.h>

#include "bench_memory.hpp"
#include "bench_random_walk.hpp"

namespace {

using V3 = rcubic::Vec3<double>;
using rcubic::SO3;
namespace d = rcubic::detail;

using rcubic::bench::random_walk;

/// Best CPU time of 30 calls of f, in ms.
template <class F>
double best_ms(F f) {
  double best = 1e300;
  for (int r = 0; r < 30; ++r) {
    const auto t0 = std::clock();
    f();
    best = std::min(best, 1e3 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC);
  }
  return best;
}

/// What each structure of a build holds per keyframe, and the build's page faults.
void print_memory(int n, const std::vector<rcubic::Keyframe>& keys,
                  const d::ShootingProblem<double>& pb) {
  using rcubic::bench::heap_use;
  const auto nat = rcubic::EndCondition::natural();
  d::NewtonSystem<double>* none = nullptr;
  const auto start = d::rotvec_initial_guess(pb);
  const std::span<const d::KnotData<double>> zs(start);
  auto line = [n](const char* what, const char* held_by, std::size_t bytes) {
    std::printf("%-44s %-28s %8.0f\n", what, held_by,
                static_cast<double>(bytes) / static_cast<double>(n));
  };
  std::printf("n = %d, 0.5 rad walk: heap bytes per keyframe\n", n);
  std::printf("%-44s %-28s %8s\n", "structure", "held by", "B/key");
  line("problem (times, keyframes, chords, scales)", "the whole build",
       heap_use([&] { return d::ShootingProblem<double>(pb.t, pb.R, nat, nat); }).held);
  line("knot data z (one copy: z, trial, step)", "Newton, 3 copies",
       heap_use([&] { return d::rotvec_initial_guess(pb); }).held);
  line("one pass's shot (segment ends, residuals)", "Newton, 2 (current, trial)",
       heap_use([&] {
         d::Shot<double> shot;
         d::shoot(pb, zs, shot, none);
         return shot;
       }).held);
  line("Newton system (condensed blocks, block LU)", "Newton, every iteration",
       heap_use([&] {
         d::NewtonSystem<double> system;
         d::Shot<double> shot;
         std::vector<d::KnotData<double>> dz;
         d::FlowAccuracy<double> lin;
         lin.jacobian = d::kNewtonJacobianTolerance<double>;
         d::shoot(pb, zs, shot, &system, nullptr, lin);
         (void)system.direction(pb, zs, shot, dz);
         return system;
       }).held);
  d::StepStore<double> dense;
  d::Shot<double> shot;
  d::shoot(pb, zs, shot, none, &dense);
  std::printf("%-44s %-28s %8.0f (%.2f steps, %.1f coefficients each)\n",
              "dense output in use (steps, coefficients)", "the exact pass, the spline",
              static_cast<double>(dense.steps.size() * sizeof(d::StepRecord<double>) +
                                  dense.coefs.size() * sizeof(d::Coef<double>)) /
                  n,
              static_cast<double>(dense.steps.size()) / n,
              static_cast<double>(dense.coefs.size()) / static_cast<double>(dense.steps.size()));
  rusage before{}, after{};
  const rcubic::CubicSpline warm(keys, nat, nat);  // malloc's state as in a loop of builds
  getrusage(RUSAGE_SELF, &before);
  const auto build = heap_use([&] { return rcubic::CubicSpline(keys, nat, nat); });
  getrusage(RUSAGE_SELF, &after);
  line("whole build, at its peak", "", build.peak);
  line("the finished spline (reserved capacity incl.)", "the spline", build.held);
  std::printf("minor page faults per keyframe of one build: %.2f\n\n",
              static_cast<double>(after.ru_minflt - before.ru_minflt) / n);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  if (n < 2) {
    std::fprintf(stderr, "rcubic-spline-passes: n must be at least 2\n");
    return 2;
  }
  const auto keys = random_walk(n, 0.5, 1000 + static_cast<std::uint64_t>(n) * 10 + 1);
  std::vector<double> t;
  std::vector<SO3<double>> R;
  for (const auto& k : keys) {
    t.push_back(k.t);
    R.push_back(k.R);
  }
  const auto nat = rcubic::EndCondition::natural();
  const d::ShootingProblem<double> pb(t, R, nat, nat);
  const std::vector<d::KnotData<double>> z = d::rotvec_initial_guess(pb);
  const std::span<const d::KnotData<double>> zs(z);
  d::NewtonSystem<double> system;
  d::NewtonSystem<double>* none = nullptr;
  d::Shot<double> shot;
  d::StepStore<double> dense;

  print_memory(n, keys, pb);
  if (argc > 2 && std::string_view(argv[2]) == "memory") return 0;
  std::printf("n = %d, 0.5 rad walk, from the rotation-vector start (best of 30, CPU ms)\n", n);
  std::vector<d::KnotData<double>> start;
  std::printf("%-52s %8.3f\n", "warm start (rotvec_initial_guess)",
              best_ms([&] { start = d::rotvec_initial_guess(pb); }));
  for (double tol : {1e-14, 1e-13, 1e-12, 1e-10, 1e-8, 1e-7, 1e-6}) {
    d::FlowAccuracy<double> acc;
    acc.taylor = tol;
    char name[64];
    std::snprintf(name, sizeof name, "plain pass, flow %.0e", tol);
    std::printf("%-52s %8.3f\n", name,
                best_ms([&] { d::shoot(pb, zs, shot, none, nullptr, acc); }));
  }
  std::printf("%-52s %8.3f\n", "plain pass, flow 1e-14, storing the dense output", best_ms([&] {
                dense.clear();
                d::shoot(pb, zs, shot, none, &dense);
              }));
  for (double jac : {1e-3, 1e-5}) {
    d::FlowAccuracy<double> acc;
    acc.taylor = 1e-7;
    acc.jacobian = jac;
    char name[80];
    std::snprintf(name, sizeof name, "linearised pass, flow 1e-07, variational %.0e", jac);
    std::printf("%-52s %8.3f\n", name,
                best_ms([&] { d::shoot(pb, zs, shot, &system, nullptr, acc); }));
  }
  std::vector<d::KnotData<double>> dz;
  std::printf("%-52s %8.3f\n", "Newton direction (back substitution)",
              best_ms([&] { (void)system.direction(pb, zs, shot, dz); }));
  std::printf("steps of the exact pass: %zu for %d segments\n", dense.steps.size(), n);

  std::vector<d::KnotData<double>> refined;
  std::printf("%-52s %8.3f\n", "refinement (refine_initial_guess: a pass at 1e-4 and the step)",
              best_ms([&] {
                refined = start;
                d::refine_initial_guess(pb, refined);
              }));

  // The chord iteration with exact residuals: one linearisation at the start, then steps
  // with that Jacobian, every residual at flow tolerance 1e-14; from the rotation-vector
  // start and from the refined one (the solver's).
  for (const bool refine : {false, true})
    for (double jac : {1e-3, 1e-7}) {
      std::vector<d::KnotData<double>> zc = refine ? refined : d::rotvec_initial_guess(pb);
      d::FlowAccuracy<double> lin;
      lin.jacobian = jac;
      d::shoot(pb, std::span<const d::KnotData<double>>(zc), shot, &system, nullptr, lin);
      std::printf("chord from the %s start, exact residuals, variational %.0e: %.2e",
                  refine ? "refined" : "rotation-vector", jac, shot.max_residual);
      for (int it = 0; it < 5 && shot.max_residual > 1e-13; ++it) {
        if (!system.direction(pb, zc, shot, dz)) break;
        for (std::size_t k = 0; k < zc.size(); ++k) {
          zc[k].V += dz[k].V;
          zc[k].dV += dz[k].dV;
          zc[k].ddV += dz[k].ddV;
        }
        d::shoot(pb, std::span<const d::KnotData<double>>(zc), shot, none);
        std::printf(" -> %.2e", shot.max_residual);
      }
      std::printf("\n");
    }
  return 0;
}
