#pragma once
/// @file spline/detail/damped_newton.hpp
/// Newton's method on the shooting residual: chord steps while a Jacobian serves, a damped line
/// search, the flow integrated only as accurately as the iteration needs, and the stagnation
/// guard of SplineOptions::max_iterations.

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../../error.hpp"
#include "../options.hpp"
#include "problem.hpp"
#include "shot.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// How damped_newton's step count SplineOptions::max_iterations ends a solve: as a guard
/// against stagnation (past it the iteration goes on while its residual still contracts by
/// kGuardContraction over kGuardWindow steps), or as a cap (a trial from a start that may be
/// abandoned for another: a continuation stage, a re-solve from a previous spline, a polish
/// of the energy descent).
enum class NewtonBudget { guard, cap };

/// Newton's method on the shooting residual, with the Jacobian reused while it serves
/// (chord steps) and the flow integrated only as accurately as the iteration needs.
///
/// - Jacobian: `system` is linearised during a shot (linearise(), see shoot) and gives steps
///   for the residual of any later shot (direction()). A step with an older linearisation is
///   a chord step, which converges linearly at a rate of order |z - z_lin| (the Jacobian's
///   change since). Integrating with the variational equation costs 3-7 plain passes (more
///   at loose flow tolerances), so the trial is integrated with it only when the last step
///   contracted the residual by less than a factor kChordRefresh = 0.01 and one more chord step at
///   that rate would not reach the tolerance (a chord step at 2e-2 finished the n = 1000,
///   0.1 rad walk, where a refresh cost a linearised pass at full accuracy), or when a chord
///   step failed (then the current point is linearised and the step repeated with a line
///   search).
/// - Line search: full steps when they reduce the sum of squares of the scaled residual
///   enough (Armijo, kArmijo = 1e-4), halving otherwise, with a Jacobian taken at the current
///   point.
/// - Accuracy: the start is integrated with kStartFlowTolerance, a trial with the flow
///   tolerance kFlowToleranceFactor (1e-4) times its predicted residual (the current one
///   times the last contraction, at most 1e-2; kFirstContraction for the first), between
///   kTaylorTolerance and kLooseTaylorTolerance, so the truncation error never decides the
///   comparison of merits nor spoils the next step. The trial predicted to be the last
///   (below a tenth of the tolerance) is integrated at
///   kTaylorTolerance, storing its steps (the dense output). The iteration stops only on a
///   residual computed at kTaylorTolerance: the final residual is the exact one.
/// @return the number of steps taken; `residual` receives the final max-norm of the scaled
///         residual; on failure `worst_segment` (if given) the segment named in the message.
/// - Budget: past opt.max_iterations steps, a `guard` budget goes on while the residual fell by
///   kGuardContraction over the last kGuardWindow steps (a converging iteration is not cut off;
///   a stagnating one stops), a `cap` stops there.
/// @throws rcubic::convergence_error if the tolerance is not reached within the budget,
///         the line search fails (the residual stagnates, e.g. below what the precision can
///         resolve), the Newton system is singular, or the start cannot be integrated. The
///         message names the segment with the largest residual.
template <class S, class System>
int damped_newton(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                  const SplineOptions& opt, StepStore<S>& dense, System& system, S& residual,
                  std::size_t* worst_segment = nullptr, NewtonBudget budget = NewtonBudget::guard) {
  const S tol = static_cast<S>(opt.residual_tolerance);
  const int threads = opt.threads;
  System* none = nullptr;
  Shot<S> cur, trial;
  auto accuracy_for = [&](S predicted) {
    FlowAccuracy<S> a;
    a.taylor = std::clamp(kFlowToleranceFactor<S> * predicted, kTaylorTolerance<S>,
                          kLooseTaylorTolerance<S>);
    a.jacobian = kNewtonJacobianTolerance<S>;
    return a;
  };
  // The dense output's room, from the counts of the pass before: the exact pass takes about
  // a third more steps and coefficients than one at 1e-12 (0.5 rad walks, n = 100 and 1000:
  // 299 -> 399 and 2999 -> 3998 steps), so half again is reserved (with an eighth, as before,
  // the store was reallocated and copied in the exact pass).
  auto reserve_dense = [&](const Shot<S>& like) {
    std::size_t steps = 0, coefs = 0;
    for (const SegmentEnd<S>& e : like.ends) {
      steps += e.steps;
      coefs += e.coefs;
    }
    dense.clear();
    dense.reserve(steps + steps / 2 + 4, coefs + coefs / 2 + 64);
  };
  int it = 0;
  auto fail = [&](const std::string& why) {
    std::ostringstream os;
    os.precision(3);
    os << who << ": Newton's method stopped after " << it << " iterations with residual "
       << cur.max_residual << " > tolerance " << opt.residual_tolerance << ": " << why;
    if (pb.segments() > 1) {
      os << "; the largest residual is at segment " << cur.worst_segment
         << " [t = " << pb.t[cur.worst_segment] << ", " << pb.t[cur.worst_segment + 1] << "]";
      if (cur.max_residual >= S(kBlameDominance) * cur.runner_up) {
        os << ", " << kBlameDominance << " times any other's: insert a keyframe inside it or "
           << "respace the times around it";
      } else {
        os << ", within a factor " << kBlameDominance << " of another segment's (no one "
           << "segment is the cause)";
      }
    }
    if (worst_segment != nullptr) *worst_segment = cur.worst_segment;
    throw convergence_error(os.str(), it, static_cast<double>(cur.max_residual));
  };
  // The start, linearised, at kStartFlowTolerance (its residual is not known yet).
  FlowAccuracy<S> start_accuracy;
  start_accuracy.taylor = kStartFlowTolerance<S>;
  start_accuracy.jacobian = kNewtonJacobianTolerance<S>;
  shoot(pb, z, cur, &system, nullptr, start_accuracy, threads);
  if (!cur.ok) {
    throw convergence_error(std::string(who) + ": the initial guess cannot be integrated", 0,
                            static_cast<double>(cur.max_residual));
  }
  // A start near the solution has a residual at the start pass's noise floor: measure it
  // again at the accuracy that residual calls for, so that an exact start (keyframes on one
  // geodesic at constant speed, or a spline rescaled in time) takes no Newton step.
  for (int k = 0; k < 3 && cur.ok && cur.max_residual > tol &&
                  cur.max_residual <= S(100) * kStartFlowTolerance<S>;
       ++k) {
    const S before = cur.max_residual;
    shoot(pb, z, cur, &system, nullptr, accuracy_for(before), threads);
    if (!(cur.max_residual < S(0.1) * before)) break;  // a real residual, not noise
  }
  if (!cur.ok) {
    throw convergence_error(std::string(who) + ": the initial guess cannot be integrated", 0,
                            static_cast<double>(cur.max_residual));
  }
  // history[k]: the residual after k steps (the guard's window).
  std::vector<S> history{cur.max_residual};
  auto contracting = [&] {
    return budget == NewtonBudget::guard && it >= kGuardWindow &&
           cur.max_residual <=
               kGuardContraction<S> * history[static_cast<std::size_t>(it - kGuardWindow)];
  };
  bool linearised_here = cur.linearised;  // the system's Jacobian is at z
  bool have_dense = false;                // `dense` holds the integration at z
  S rate = kFirstContraction<S>;          // the last contraction r_new / r_old
  std::vector<KnotData<S>> dz, zt(z.size());
  auto try_step = [&](S lambda, bool linearise, const FlowAccuracy<S>& acc) {
    for (std::size_t k = 0; k < z.size(); ++k) {
      zt[k] = KnotData<S>{z[k].V + lambda * dz[k].V, z[k].dV + lambda * dz[k].dV,
                          z[k].ddV + lambda * dz[k].ddV};
    }
    const bool store = acc.exact();
    if (store) reserve_dense(cur);
    shoot(pb, zt, trial, linearise ? &system : none, store ? &dense : nullptr, acc, threads);
    return trial.ok && trial.merit <= (1 - kArmijo<S> * lambda) * cur.merit;
  };
  while (!(cur.exact && cur.max_residual <= tol)) {
    if (it >= opt.max_iterations && !contracting()) {
      fail(budget == NewtonBudget::cap
               ? "iteration limit reached"
               : "iteration limit reached, and the residual no longer contracts (by less than a "
                 "factor " +
                     std::to_string(static_cast<int>(1 / kGuardContraction<double>)) +
                     " over the last " + std::to_string(kGuardWindow) + " steps)");
    }
    const S r = cur.max_residual;
    if (r <= tol) {  // met at a loose accuracy: confirm at the exact one
      reserve_dense(cur);
      shoot(pb, z, cur, none, &dense, FlowAccuracy<S>{}, threads);
      have_dense = true;
      if (!cur.ok) fail("the solution cannot be integrated at full accuracy");
      // This pass did not touch the system: its Jacobian is still the one it held at z. (If
      // the exact residual is just above tol, the iteration goes on from there; reading the
      // pass's own `linearised` flag here reported that case as a singular Newton system.)
      cur.linearised = linearised_here;
      continue;
    }
    const S predicted = r * std::min(rate, S(1e-2));
    const FlowAccuracy<S> acc =
        predicted <= S(0.1) * tol ? FlowAccuracy<S>{} : accuracy_for(predicted);
    const bool refresh = !linearised_here && rate > kChordRefresh<S> && r * rate > tol;
    if (!cur.linearised && linearised_here) fail("the Newton system is singular");
    if (!system.direction(pb, z, cur, dz)) {
      if (linearised_here) fail("the Newton system is singular");
      shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);  // retry with a fresh Jacobian
      linearised_here = true;
      if (!cur.linearised || !system.direction(pb, z, cur, dz))
        fail("the Newton system is singular");
    }
    bool accepted = try_step(1, refresh, acc);
    bool linearised_trial = refresh && trial.linearised;
    if (!accepted && !linearised_here) {
      // The chord step failed: linearise at z, and take Newton steps with a line search.
      shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);
      linearised_here = true;
      if (!cur.linearised || !system.direction(pb, z, cur, dz))
        fail("the Newton system is singular");
      accepted = try_step(1, false, acc);
      linearised_trial = false;
    }
    S lambda = 1;
    for (int tries = 1; tries < kLineSearchHalvings && !accepted; ++tries) {
      if (linearised_trial) {  // the system now holds the rejected trial's Jacobian
        shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);
        if (!cur.linearised || !system.direction(pb, z, cur, dz))
          fail("the Newton system is singular");
        linearised_trial = false;
      }
      lambda /= 2;
      accepted = try_step(lambda, false, acc);
    }
    if (!accepted) fail("the line search found no decrease (the residual has stagnated)");
    have_dense = acc.exact();
    rate = trial.max_residual / r;
    linearised_here = linearised_trial;
    z.swap(zt);
    std::swap(cur, trial);
    ++it;
    history.push_back(cur.max_residual);
  }
  if (!have_dense) {
    reserve_dense(cur);
    shoot(pb, z, trial, none, &dense, FlowAccuracy<S>{},
          threads);  // the same integration as cur's, repeated
  }
  residual = cur.max_residual;
  return it;
}

}  // namespace rcubic::detail
