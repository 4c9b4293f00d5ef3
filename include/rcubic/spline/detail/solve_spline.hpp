#pragma once
/// @file spline/detail/solve_spline.hpp
/// The spline solver's driver: the initial guess, Newton, and where Newton stalls the
/// globalisers in order (docs/architecture.md, "Splines": the pipeline); and the re-solve from
/// a previous spline's knot data.

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "../options.hpp"
#include "continuation.hpp"
#include "damped_newton.hpp"
#include "energy_descent.hpp"
#include "initial_guess.hpp"
#include "newton_system.hpp"
#include "problem.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// Solves `pb` (the data, s = 1). First damped_newton from initial_guess(pb) (the rotation-vector
/// spline, or the flat spline beyond 1.25 rad per interval and for periodic ends); if that stops
/// far from the solution (residual above kStageTolerance, and SplineOptions::globalise), the
/// continuation in the keyframe angles (continue_in_angles, below); if that stops
/// at a fold, Newton's method from minimisers of a discretised J (solve_by_descent,
/// energy_descent.hpp). `z` receives the knot data, `dense` the final integration's steps;
/// returns the Newton steps taken in all.
/// @throws rcubic::convergence_error (iterations(): every Newton step taken, direct, continued
///         and polished) with continue_in_angles's message (which segment blocks the branch,
///         and what the user can do), when the descent does not converge either.
template <class S>
int solve_spline(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                 const SplineOptions& opt, StepStore<S>& dense, S& residual) {
  int spent = 0;
  std::size_t blocking = 0;    // the direct attempt's worst segment, until the branch says more
  double direct_residual = 0;  // the smallest residual reached on the data (s = 1)
  {
    NewtonSystem<S> system;
    z = initial_guess(pb, opt.threads);
    try {
      return damped_newton(who, pb, z, opt, dense, system, residual, &blocking);
    } catch (const convergence_error& e) {
      // Near the solution the failure is one of precision (a tolerance below what the scalar
      // resolves), and without globalisers the caller asked for the direct solve's result:
      // both are reported as they are. Otherwise Newton stalled far away: fall through to the
      // globalisers.
      if (e.residual() <= kStageTolerance || !opt.globalise) throw;
      spent = e.iterations();
      direct_residual = e.residual();
    }
  }
  try {
    return continue_in_angles(who, pb, z, opt, dense, residual, spent, blocking, direct_residual);
  } catch (const convergence_error& e) {
    int total = e.iterations();
    S polished = 0;  // the smallest residual a polish of the descent reached
    if (solve_by_descent(who, pb, z, opt, dense, residual, total, polished)) return total;
    throw convergence_error(std::string(e.what()) +
                                "; Newton's method from minimisers of a discretised J "
                                "(energy descent) did not converge either",
                            total, std::min(e.residual(), static_cast<double>(polished)));
  }
}

/// Re-solves `pb` from `previous` (the knot data of a solved spline through the same keyframes,
/// rescaled per interval: CubicSpline's re-solving constructor) by damped_newton with at most
/// kResolveIterations steps (a cap); if that fails, by solve_spline above from the initial
/// guess, so a poor previous spline costs time, not the solution. Returns the Newton steps taken in
/// all (the abandoned ones included), and a convergence_error from that solve counts them too.
template <class S>
int resolve_spline(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                   const SplineOptions& opt, StepStore<S>& dense, S& residual,
                   const std::vector<KnotData<S>>& previous) {
  int spent = 0;
  {
    NewtonSystem<S> system;
    SplineOptions resolve_opt = opt;
    resolve_opt.max_iterations = std::min(opt.max_iterations, kResolveIterations);
    z = previous;
    try {
      return damped_newton(who, pb, z, resolve_opt, dense, system, residual, nullptr,
                           NewtonBudget::cap);
    } catch (const convergence_error& e) {
      spent = e.iterations();
    }
  }
  try {
    return spent + solve_spline(who, pb, z, opt, dense, residual);
  } catch (const convergence_error& e) {
    throw convergence_error(e.what(), spent + e.iterations(), e.residual());
  }
}

}  // namespace rcubic::detail
