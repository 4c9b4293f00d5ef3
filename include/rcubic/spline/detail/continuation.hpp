#pragma once
/// @file spline/detail/continuation.hpp
/// The globalisation of the spline solve: continuation (homotopy) in the keyframe angles.
///
/// Newton's method from the direct start (initial_guess.hpp: the rotation-vector spline up to
/// 1.25 rad per interval, else the flat spline) converges when the chords are moderate; on
/// keyframes with large angles and irregular timing it can stagnate far from the solution.
/// Then the keyframes are deformed toward the data: with the principal chords
/// theta_k = log(R_k^T R_{k+1}),
///   R_0(s) = R_0,   R_{k+1}(s) = R_k(s) exp(s theta_k),   0 < s <= 1,
/// so s -> 0 is the flat (nearly geodesic) limit where the flat start is accurate, and s = 1
/// is the data. The solutions z(s) form a curve (the branch) that starts at z = 0 (the knot
/// data vanish with the angles). It is followed by stages s_1 < s_2 < ... : the first is
/// solved from the flat start, each later one by damped_newton from the tangent predictor
/// z(s_done) + ds dz/ds (branch_tangent: one extra residual and back substitution with the
/// factorised Newton system of the stage just solved), and accepted only if Newton's
/// correction is small against the predicted step: on the branch it is second order in ds,
/// so a correction comparable to the step means Newton converged to a point off the curve (it
/// jumped to another branch) or the curve bends faster than the step resolves; both count as
/// a failed stage. A failed stage halves ds; an accepted one rescales it so that the ratio of
/// correction to step aims at kBranchGuard / 2. The result is the spline reached by
/// continuing the principal branch of each chord from the flat spline: the branch rcubic
/// documents. Where that curve turns back (a fold in s: the Jacobian is singular there, so
/// the tangent grows without bound and the step collapses), the data have no spline on the
/// branch: continue_in_angles's error says so, and solve_spline then tries the energy descent
/// (energy_descent.hpp; include/rcubic/spline/README.md, "Globalisation").
///
/// Periodic ends: a deformed loop does not close (R_n(s) != R_0 for s < 1), so each stage keeps
/// its own R_n(s) and the wrap conditions (V, V' at t_n equal V_0, V'_0, in body coordinates)
/// close it up to the constant rotation R_n(s) R_0^T, under which a cubic stays a cubic with
/// the same body velocity (ShootingProblem). The family is continuous in s, its flat limit is
/// the periodic flat spline of the chords, and at s = 1 the loop closes exactly.

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "damped_newton.hpp"
#include "flat_model.hpp"
#include "newton_system.hpp"
#include "problem.hpp"
#include "shot.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// The max-norm distance of two sets of knot data in radians (V h, V' h^2, V'' h^3 with h the
/// segment's length, as the residuals are scaled); `where` receives the knot that attains it.
template <class S>
S scaled_distance(const ShootingProblem<S>& pb, const std::vector<KnotData<S>>& a,
                  const std::vector<KnotData<S>>& b, std::size_t* where = nullptr) {
  S worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const S h = pb.h[k];
    const S d = std::max({max_abs(a[k].V - b[k].V) * h, max_abs(a[k].dV - b[k].dV) * (h * h),
                          max_abs(a[k].ddV - b[k].ddV) * (h * h * h)});
    if (d > worst) {
      worst = d;
      if (where != nullptr) *where = k;
    }
  }
  return worst;
}

/// The tangent dz/ds of the branch at a solution z of `at` (stage s), into `tangent`: with
/// `system` linearised near z, the Newton steps for the residuals of z at s + eps (`ahead`)
/// and at s differ by -J^{-1} (F(s + eps) - F(s)) = eps dz/ds to first order (J dz/ds =
/// -dF/ds). Two plain integrations and two back substitutions; false if either fails.
template <class S>
bool branch_tangent(const ShootingProblem<S>& at, const ShootingProblem<S>& ahead, S eps,
                    const std::vector<KnotData<S>>& z, NewtonSystem<S>& system,
                    std::vector<KnotData<S>>& tangent) {
  NewtonSystem<S>* none = nullptr;
  Shot<S> here, there;
  shoot(at, z, here, none);
  shoot(ahead, z, there, none);
  std::vector<KnotData<S>> d_here, d_there;
  if (!here.ok || !there.ok || !system.direction(at, z, here, d_here) ||
      !system.direction(ahead, z, there, d_there)) {
    return false;
  }
  tangent.resize(z.size());
  for (std::size_t k = 0; k < z.size(); ++k) {
    tangent[k] =
        KnotData<S>{(d_there[k].V - d_here[k].V) / eps, (d_there[k].dV - d_here[k].dV) / eps,
                    (d_there[k].ddV - d_here[k].ddV) / eps};
  }
  return true;
}

/// The continuation in the keyframe angles (the header comment) for `pb`, after a direct
/// attempt that took `spent` Newton steps, stopped at `direct_residual` and found `blocking`
/// its worst segment. Each intermediate stage is allowed kStageIterations steps (a cap), the
/// final one (the data) max_iterations as a guard.
/// Returns the Newton steps taken in all (`spent` included).
/// @throws rcubic::convergence_error (iterations(): every Newton step taken) naming the
///         segment whose knot data changed fastest along the branch at the stage where the
///         continuation stopped, and what the user can do.
template <class S>
int continue_in_angles(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                       const SplineOptions& opt, StepStore<S>& dense, S& residual, int spent,
                       std::size_t blocking, double direct_residual) {
  int total = spent;
  const std::size_t n = pb.segments();
  auto deformed = [&](S s) {
    std::vector<SO3<S>> R(n + 1);
    R[0] = pb.R[0];
    for (std::size_t k = 0; k < n; ++k)
      R[k + 1] = R[k] * SO3<S>::exp(s * pb.theta[k]);
    R[n] = s == S(1) ? pb.R[n] : R[n];
    BasicEndCondition<S> a = pb.start, b = pb.end;
    a.V = a.V * s;  // clamped velocities deform with the angles
    b.V = b.V * s;
    return ShootingProblem<S>(pb.t, std::move(R), a, b);
  };
  // The last point on the branch, (s_done, z_done), and the tangent dz/ds there; the branch
  // starts at (0, 0).
  S s_done = 0, ds = S(kFirstContinuationStep);
  std::vector<KnotData<S>> z_done, tangent;
  S first_slope = 0, last_slope = 0;  // |dz/ds| (scaled) at the first and the last stage
  StepStore<S> scratch;
  while (true) {
    const S s = std::min(S(1), s_done + ds);
    const bool final_stage = s == S(1);
    const ShootingProblem<S> stage = final_stage ? pb : deformed(s);
    std::vector<KnotData<S>> predicted;
    if (z_done.empty()) {
      predicted = flat_initial_guess(stage);
    } else {
      predicted = z_done;
      for (std::size_t k = 0; k < n; ++k) {
        predicted[k] =
            KnotData<S>{z_done[k].V + ds * tangent[k].V, z_done[k].dV + ds * tangent[k].dV,
                        z_done[k].ddV + ds * tangent[k].ddV};
      }
    }
    std::vector<KnotData<S>> trial_z = predicted;
    NewtonSystem<S> system;
    SplineOptions stage_opt = opt;
    if (!final_stage) {
      stage_opt.residual_tolerance = std::max(opt.residual_tolerance, kStageTolerance);
      stage_opt.max_iterations = kStageIterations;
    }
    S stage_residual = 0;
    bool accepted = false;
    S ratio = 0;  // Newton's correction / the predicted step (from the second stage on)
    try {
      total += damped_newton(who, stage, trial_z, stage_opt, final_stage ? dense : scratch, system,
                             stage_residual, &blocking,
                             final_stage ? NewtonBudget::guard : NewtonBudget::cap);
      // On the branch, the correction is second order in the step (the tangent's error), so
      // a correction comparable to the step means Newton left the branch. The first stage,
      // from the flat spline (on the branch to first order in s), is not guarded.
      if (!z_done.empty()) {
        ratio = scaled_distance(pb, trial_z, predicted) / scaled_distance(pb, predicted, z_done);
      }
      accepted = ratio <= S(kBranchGuard);
    } catch (const convergence_error& e) {
      total += e.iterations();
    }
    if (accepted && final_stage) {
      z = std::move(trial_z);
      residual = stage_residual;
      return total;
    }
    std::vector<KnotData<S>> new_tangent;
    if (accepted) {
      const S eps = S(kTangentStep);
      accepted = branch_tangent(stage, deformed(s + eps), eps, trial_z, system, new_tangent);
    }
    if (accepted) {
      last_slope = scaled_distance(pb, new_tangent, std::vector<KnotData<S>>(n, KnotData<S>{}));
      if (z_done.empty()) first_slope = last_slope;
      z_done = std::move(trial_z);
      tangent = std::move(new_tangent);
      s_done = s;
      // The ratio is proportional to the step: aim the next one at kBranchGuard / 2.
      const S grow = ratio > 0 ? std::clamp(S(kBranchGuard / 2) / ratio, S(0.5), S(2)) : S(2);
      ds = std::min(ds * grow, S(kMaxContinuationStep));
      continue;
    }
    ds /= 2;
    if (ds >= S(kMinContinuationStep)) continue;
    // The step collapsed: name the knot whose data move fastest along the branch (near a
    // fold the tangent is the Jacobian's null vector).
    if (!z_done.empty()) {
      scaled_distance(pb, tangent, std::vector<KnotData<S>>(n, KnotData<S>{}), &blocking);
    }
    const S speedup = first_slope > 0 ? last_slope / first_slope : S(0);
    std::ostringstream os;
    os.precision(3);
    os << who << ": no spline found on the branch continued from the flat spline: "
       << "continuation in the keyframe angles stopped at s = " << static_cast<double>(s_done)
       << " of 1 (step below " << kMinContinuationStep << "), where the solutions change "
       << static_cast<double>(speedup) << " times faster with s than at the start";
    // Near a fold the tangent is the Jacobian's null vector, and the segment where it peaks is
    // the one to change; without a fold the branch is not blocked by one segment.
    if (speedup > S(kFoldSpeedup)) {
      os << " (as where the branch turns back, a fold); segment " << blocking
         << " [t = " << pb.t[blocking] << ", " << pb.t[blocking + 1]
         << "] blocks it: insert a keyframe inside it or respace the times around it";
    } else {
      os << " (no fold, so no one segment blocks it; the solutions change fastest at segment "
         << blocking << " [t = " << pb.t[blocking] << ", " << pb.t[blocking + 1]
         << "]): insert keyframes or respace the times where the angles or the speeds between "
         << "keyframes change most";
    }
    throw convergence_error(os.str(), total, direct_residual);
  }
}

}  // namespace rcubic::detail
