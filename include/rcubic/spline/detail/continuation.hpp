#pragma once
/// @file spline/detail/continuation.hpp
/// The globalisation of the spline solve: continuation (homotopy) in the keyframe angles.
///
/// Newton's method from the flat warm start converges when the chords are moderate; on
/// keyframes with large angles and irregular timing it can stagnate far from the solution.
/// Then the keyframes are deformed toward the data: with the principal chords
/// theta_k = log(R_k^T R_{k+1}),
///   R_0(s) = R_0,   R_{k+1}(s) = R_k(s) exp(s theta_k),   0 < s <= 1,
/// so s -> 0 is the flat (nearly geodesic) limit where the flat start is accurate, and s = 1
/// is the data. Each stage is solved by damped_newton warm-started from the previous stage's
/// knot data scaled by s_new / s_old (the solution is linear in the angles to first order);
/// a stage that fails halves the step in s. The result is the spline reached by continuing
/// the principal branch of each chord from the flat spline: the branch rcubic documents.

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "shooting.hpp"
#include "warm_start.hpp"

namespace rcubic::detail {

/// Smallest step in s before the continuation gives up.
inline constexpr double kMinContinuationStep = 1.0 / 64;
/// Newton steps allowed per intermediate stage, solved to kStageTolerance.
inline constexpr int kStageIterations = 30;
inline constexpr double kStageTolerance = 1e-6;
/// SplineOptions::max_iterations's default: a smaller budget disables the continuation.
inline constexpr int kDefaultIterations = 50;

/// Solves `pb` (the data, s = 1). First damped_newton from the flat start; if that stops far
/// from the solution (residual above kStageTolerance, and not on an iteration budget below the
/// default), the continuation above, each stage allowed min(max_iterations, 30) steps. `z` receives
/// the knot data, `dense` the final integration's steps; returns the Newton steps taken in all.
/// @throws rcubic::convergence_error naming the segment with the largest residual at the
///         stage where the continuation stopped, and what the user can do.
template <class S>
int solve_spline(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                 const SplineOptions& opt, StepStore<S>& dense, S& residual) {
  {
    NewtonSystem<S> system;
    z = warm_start(pb);
    try {
      return damped_newton(who, pb, z, opt, dense, system, residual);
    } catch (const convergence_error& e) {
      // Near the solution the failure is one of precision (a tolerance below what the scalar
      // resolves), and a small iteration budget is the caller's choice: both are reported as
      // they are. Otherwise Newton stalled far away: fall through to the continuation.
      if (e.residual() <= kStageTolerance) throw;
      if (e.iterations() >= opt.max_iterations && opt.max_iterations < kDefaultIterations) throw;
    }
  }
  const std::size_t n = pb.segments();
  std::vector<Vec3<S>> theta(n);
  for (std::size_t k = 0; k < n; ++k)
    theta[k] = (pb.R[k].inverse() * pb.R[k + 1]).log();
  auto deformed = [&](S s) {
    std::vector<SO3<S>> R(n + 1);
    R[0] = pb.R[0];
    for (std::size_t k = 0; k < n; ++k)
      R[k + 1] = R[k] * SO3<S>::exp(s * theta[k]);
    R[n] = s == S(1) ? pb.R[n] : R[n];
    BasicEndCondition<S> a = pb.start, b = pb.end;
    a.V = a.V * s;  // clamped velocities deform with the angles
    b.V = b.V * s;
    return ShootingProblem<S>(pb.t, std::move(R), a, b);
  };
  int total = 0;
  S s_done = 0, ds = S(0.25);
  std::vector<KnotData<S>> z_done;  // the solution at s_done (empty: none yet)
  StepStore<S> scratch;
  std::size_t blocking = 0;
  S blocking_residual = 0;
  while (true) {
    const S s = std::min(S(1), s_done + ds);
    const bool final_stage = s == S(1);
    const ShootingProblem<S> stage = final_stage ? pb : deformed(s);
    std::vector<KnotData<S>> trial_z;
    if (z_done.empty()) {
      trial_z = flat_warm_start(stage);
    } else {
      trial_z = z_done;
      const S f = s / s_done;
      for (KnotData<S>& k : trial_z)
        k = KnotData<S>{k.V * f, k.dV * f, k.ddV * f};
    }
    NewtonSystem<S> system;
    const SplineOptions stage_opt =
        final_stage ? opt
                    : SplineOptions{std::max(opt.tolerance, kStageTolerance),
                                    std::min(opt.max_iterations, kStageIterations)};
    S stage_residual = 0;
    try {
      total += damped_newton(who, stage, trial_z, stage_opt, final_stage ? dense : scratch, system,
                             stage_residual, &blocking);
      z_done = std::move(trial_z);
      s_done = s;
      if (final_stage) {
        z = std::move(z_done);
        residual = stage_residual;
        return total;
      }
      ds = std::min(S(2) * ds, S(0.5));
    } catch (const convergence_error& e) {
      total += e.iterations();
      blocking_residual = static_cast<S>(e.residual());
      ds /= 2;
      if (ds < S(kMinContinuationStep)) {
        std::ostringstream os;
        os.precision(3);
        os << who << ": no spline found: continuation from the flat spline in the keyframe "
           << "angles stopped at s = " << static_cast<double>(s_done) << " of 1 (step below "
           << kMinContinuationStep << "); segment " << blocking << " [t = " << pb.t[blocking]
           << ", " << pb.t[blocking + 1] << "] blocks it (residual "
           << static_cast<double>(blocking_residual)
           << "): insert a keyframe inside it or respace the times around it";
        throw convergence_error(os.str(), total, static_cast<double>(blocking_residual));
      }
    }
  }
}

}  // namespace rcubic::detail
