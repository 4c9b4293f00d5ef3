#pragma once
/// @file spline.hpp
/// Riemannian cubic splines in SO(3) (the paper's Example 3): the C^2 curve through keyframes
/// (t_i, R_i), i = 0..n, that is critical for J = int |V'|^2 dt, and the Hermite segment (one
/// cubic with x and V given at both ends).
///
/// A spline is a track sum of Riemannian cubics, one per interval, with x, V and V' continuous
/// at the knots (V'' jumps there), and at each end either natural (V' = 0) or clamped (V
/// given, in the body or the world frame), or periodic at both (a closed loop: x, V and V'
/// continuous across the wrap t_n -> t_0; spline/options.hpp). rcubic finds it by multiple
/// shooting: Newton's method on the 9n unknowns V, V', V'' at the knots t_0..t_{n-1}, with the
/// Jacobian from the variational equation (eq. 4, n = 1), reused across iterations while it serves
/// (chord steps), a block-structured linear solve whose cost is linear in n, and a damped line
/// search (spline/detail/damped_newton.hpp), started from the initial guess, the C^2
/// rotation-vector spline (spline/detail/initial_guess.hpp; the flat spline beyond 1.25 rad per
/// interval and for periodic ends); where that stalls, continuation in the keyframe angles from
/// the flat spline (spline/detail/continuation.hpp), and where that folds, Newton from a local
/// minimiser of a discretised J (spline/detail/energy_descent.hpp); spline/detail/solve_spline.hpp
/// is the driver. Each segment is integrated by a Taylor series method
/// (spline/detail/segment_flow.hpp). docs/architecture.md ("Splines") explains the design.
///
/// Units and conventions: t in any unit (seconds, say); V is the body angular velocity
/// (x' = x hat(V)) in rad per that unit, V' in rad per unit^2, J in rad^2 per unit^3;
/// quaternions are scalar-first (w, x, y, z). The scalar type S of `CubicSpline<S>` and
/// `HermiteSegment<S>` is double by default (deduced from the keyframes); long double works
/// too. Objects are immutable after construction: evaluation is const and touches no mutable
/// state, so a spline may be shared read-only between threads. The solver works in a
/// nondimensional time (spline/detail/time_scale.hpp), so the spline is the same in any time
/// unit: with times c t_i, V / c, V' / c^2, V'' / c^3 and J / c^3 to rounding, as long as these
/// are representable in S.
///
/// Branch choice. Keyframes are rotations, so q and -q (quaternions) are the same keyframe.
/// Between consecutive keyframes the spline follows the branch of the initial guess, which uses
/// the principal logarithm of R_i^T R_{i+1}: the relative rotation by the angle in [0, pi].
/// A relative rotation near pi is ambiguous (the two ways round are almost equally short);
/// rcubic takes the principal one, and at exactly pi the axis whose largest-magnitude
/// component is positive (`SO3::log`). Newton's method then converges to the spline nearest
/// that start (or, through the continuation, the one reached by continuing those branches from
/// the flat spline; where that branch folds, the one nearest a minimiser of the discretised J
/// descended from the rotation-vector spline of those chords), so two inputs whose relative
/// rotation crosses pi give splines that turn opposite ways (tests/test_spline.cpp, "near pi").

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cubic_state.hpp"
#include "error.hpp"
#include "lie_quadratic.hpp"
#include "so3.hpp"
#include "spline/detail/damped_newton.hpp"
#include "spline/detail/flat_model.hpp"
#include "spline/detail/hermite_system.hpp"
#include "spline/detail/input_checks.hpp"
#include "spline/detail/knot_data_rebuild.hpp"
#include "spline/detail/piecewise_cubic.hpp"
#include "spline/detail/problem.hpp"
#include "spline/detail/sampling.hpp"
#include "spline/detail/solve_spline.hpp"
#include "spline/detail/spline_evaluation.hpp"
#include "spline/detail/time_scale.hpp"
#include "spline/extrapolation.hpp"
#include "spline/knot_data.hpp"
#include "spline/options.hpp"
#include "validate.hpp"
#include "vec3.hpp"

namespace rcubic {

/// A keyframe: the attitude x(t) = R required at time t. `Keyframe` is the double one.
template <class S>
struct BasicKeyframe {
  S t = 0;
  SO3<S> R;
};
using Keyframe = BasicKeyframe<double>;

/// Keyframes from times and scalar-first quaternions (w, x, y, z). q and -q give the same
/// keyframe. Each quaternion must have norm within 1e-6 of 1 (SO3::default_tolerance) and is
/// normalised.
/// @throws rcubic::invalid_argument if the sizes differ.
/// @throws rcubic::not_a_rotation naming the keyframe if a quaternion is not unit or finite.
/// The scalar S is double unless given (`keyframes_from_quaternions<long double>(t, q)`).
template <class S = double>
std::vector<BasicKeyframe<S>> keyframes_from_quaternions(
    std::span<const std::type_identity_t<S>> times,
    std::span<const std::array<std::type_identity_t<S>, 4>> quaternions) {
  if (times.size() != quaternions.size()) {
    throw invalid_argument("keyframes_from_quaternions: " + std::to_string(times.size()) +
                           " times but " + std::to_string(quaternions.size()) + " quaternions");
  }
  std::vector<BasicKeyframe<S>> keys;
  keys.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto& q = quaternions[i];
    try {
      keys.push_back(BasicKeyframe<S>{times[i], SO3<S>::from_quaternion(q[0], q[1], q[2], q[3])});
    } catch (const not_a_rotation& e) {
      throw not_a_rotation("keyframe " + std::to_string(i) + ": " + e.what());
    }
  }
  return keys;
}

/// The spline (or Hermite segment) at one time. `SplineSample` is the double one.
template <class S>
using BasicSplineSample =
    CubicState<S>;  // V'' jumps at knots: the segment that starts at t is used
using SplineSample = BasicSplineSample<double>;

/// The Riemannian cubic on [t0, t1] with x(t0) = x0, V(t0) = V0, x(t1) = x1, V(t1) = V1.
///
/// Found by Newton's method on the 6 unknowns V'(t0), V''(t0) with the 6 x 6 Jacobian from
/// the variational equation, from the flat Hermite cubic as the start. The relative rotation
/// x0^T x1 is reached along the branch of its principal logarithm (see the file comment).
/// Immutable after construction; safe to share read-only between threads.
template <class S = double>
class HermiteSegment {
 public:
  /// @throws rcubic::invalid_argument for non-finite input or t1 <= t0, or bad options.
  /// @throws rcubic::convergence_error if Newton's method does not reach the tolerance.
  HermiteSegment(std::type_identity_t<S> t0, const SO3<S>& x0,
                 const Vec3<std::type_identity_t<S>>& V0, std::type_identity_t<S> t1,
                 const SO3<std::type_identity_t<S>>& x1, const Vec3<std::type_identity_t<S>>& V1,
                 const SplineOptions& options = {})
      : t0_(t0), t1_(t1) {
    constexpr const char* who = "HermiteSegment";
    detail::validate_options(who, options);
    if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0)) {
      throw invalid_argument(std::string(who) + ": need finite t0 < t1, got " +
                             detail::describe("t0", t0) + ", " + detail::describe("t1", t1));
    }
    detail::require_finite(who, "V0", V0);
    detail::require_finite(who, "V1", V1);
    std::vector<S> tau;
    scale_ = detail::time_scale_of(who, std::vector<S>{t0, t1}, tau);
    const Vec3<S> w0 = scale_.to_solver(V0, 1), w1 = scale_.to_solver(V1, 1);
    const detail::ShootingProblem<S> pb(std::move(tau), {x0, x1}, BasicEndCondition<S>::clamped(w0),
                                        BasicEndCondition<S>::clamped(w1));
    std::vector<detail::KnotData<S>> z = detail::flat_initial_guess(pb);
    detail::StepStore<S> dense;
    detail::HermiteNewtonSystem<S> system{pb.h[0], w1, detail::SegmentJacobian<S>::Zero()};
    iterations_ = detail::damped_newton(who, pb, z, options, dense, system, residual_);
    data_ = z[0];
    // The knot correction in the solver's time, as the dense output is (spline_evaluation.hpp).
    ends_ = detail::correct_knots(dense, std::span<const S>(pb.t), std::span<const SO3<S>>(pb.R),
                                  std::span<const detail::KnotData<S>>(z), &w1, nullptr);
    cubic_ = detail::PiecewiseCubic<S>(std::move(dense), t0, t1);
    energy_ = scale_.to_physical(cubic_.energy(), 3);
    detail::require_representable(who, energy_, scale_, std::span<const detail::KnotData<S>>(z));
  }

  /// The cubic at t in [t0, t1], meeting x1 and V1 at t1 to rounding (CubicSpline::evaluate
  /// says how); a t within 4 epsilon max(|t0|, |t1|) outside is evaluated at that end, and
  /// with Extrapolation::continue_cubic a time farther outside on the cubic continued.
  /// @throws rcubic::invalid_argument for t not finite or farther outside [t0, t1] without
  ///         continue_cubic.
  [[nodiscard]] BasicSplineSample<S> evaluate(
      S t, Extrapolation extrapolation = Extrapolation::none) const {
    return detail::sample_at(cubic_, scale_, ends_, t, extrapolation, "HermiteSegment::evaluate");
  }
  /// out[k] = evaluate(t[k], extrapolation) for every k, bitwise (CubicSpline's batch evaluate).
  void evaluate(std::span<const S> t, std::span<BasicSplineSample<S>> out,
                Extrapolation extrapolation = Extrapolation::none) const {
    detail::sample_all(cubic_, scale_, ends_, t, out, extrapolation, "HermiteSegment::evaluate");
  }
  /// (t0, V(t0), V'(t0), V''(t0)): the initial data of the cubic.
  [[nodiscard]] LieQuadratic<S> initial_data() const {
    return LieQuadratic<S>(t0_, scale_.to_physical(data_.V, 1), scale_.to_physical(data_.dV, 2),
                           scale_.to_physical(data_.ddV, 3));
  }
  [[nodiscard]] S t0() const noexcept { return t0_; }
  [[nodiscard]] S t1() const noexcept { return t1_; }
  /// J = int_{t0}^{t1} |V'|^2 dt.
  [[nodiscard]] S energy() const noexcept { return energy_; }
  /// Newton iterations taken (0 if the initial guess already met the tolerance).
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  /// The final max-norm of the scaled residual (see SplineOptions::residual_tolerance).
  [[nodiscard]] S residual() const noexcept { return residual_; }

 private:
  S t0_, t1_;
  detail::TimeScale<S> scale_;
  detail::KnotData<S> data_;         ///< in the solver's time (scale_)
  detail::PiecewiseCubic<S> cubic_;  ///< its steps too
  detail::ContinuedEnds<S> ends_;    ///< in the solver's time too
  S energy_ = 0;
  S residual_ = 0;
  int iterations_ = 0;
};

/// The Riemannian cubic spline through keyframes with the given end conditions.
///
/// Immutable after construction; safe to share read-only between threads.
template <class S = double>
class CubicSpline {
 public:
  /// Periodic ends: both `start` and `end` must be periodic, and the first and last keyframes
  /// the same rotation to 1e-6 rad (q or -q); the last is then taken to be exactly the first.
  /// @throws rcubic::invalid_argument for fewer than 2 keyframes, non-finite or not strictly
  ///         increasing times, a non-finite clamped velocity, one end periodic and the other
  ///         not, periodic ends on keyframes that differ, or bad options.
  /// @throws rcubic::convergence_error if no globaliser reaches the tolerance: with a budget
  ///         below the default 50 steps, or stalling within 1e-6 of a solution (a tolerance
  ///         below what S resolves), the direct solve's error as it is (its residual and
  ///         worst segment); otherwise "no spline found on the branch continued from the flat
  ///         spline", naming the segment that blocks it and the remedies (a keyframe inside
  ///         it, or respaced times). iterations() counts every Newton step taken, residual()
  ///         is the smallest residual reached on the data.
  CubicSpline(std::span<const BasicKeyframe<S>> keys,
              const BasicEndCondition<std::type_identity_t<S>>& start,
              const BasicEndCondition<std::type_identity_t<S>>& end,
              const SplineOptions& options = {})
      : CubicSpline(keys, start, end, options, nullptr) {}

  /// The same spline, re-solved from `previous`: a spline through the same rotations
  /// (keyframe i of `keys` is `previous.keyframe(i)`) at other times, such as the spline
  /// being retimed or the last iterate of a knot-time optimisation.
  ///
  /// A Riemannian cubic keeps its shape under t -> k t with V -> V/k, V' -> V'/k^2 and
  /// V'' -> V''/k^3 (planning/retiming.hpp), so the knot data of `previous`'s segment i,
  /// scaled with k_i = h_i (new) / h_i (old), start Newton's method (exact when every k_i is
  /// the same: no Newton step is taken then); a clamped start velocity is the one given.
  /// Newton gets at most 10 steps from there (detail::kResolveIterations); if it has not
  /// converged, the solve starts again as the other constructor's does (from its initial
  /// guess). The
  /// result is then the spline the other constructor finds, to the solver's tolerance
  /// (tests/test_spline_warm_start.cpp), and only the cost differs. The step budget is a
  /// guard, not a proof: a start far from that spline (another end condition, very different
  /// times) that converges within 10 steps to another critical spline is not detected, so
  /// `previous` should be a spline with the same end conditions at nearby times.
  /// @throws as the other constructor, and rcubic::invalid_argument if `previous` has
  ///         another number of keyframes or a keyframe that is not the same rotation as that
  ///         of `keys` (to 1e-6 rad, q or -q, as for periodic ends).
  CubicSpline(std::span<const BasicKeyframe<S>> keys,
              const BasicEndCondition<std::type_identity_t<S>>& start,
              const BasicEndCondition<std::type_identity_t<S>>& end, const SplineOptions& options,
              const CubicSpline& previous)
      : CubicSpline(keys, start, end, options, &previous) {}

  /// The spline of `data` without a Newton solve: the knot data read out of a spline by
  /// knot_data(), here or in another process (spline/knot_data.hpp). Every segment is
  /// integrated from its knot data by the solver's final pass, with data.options.threads as
  /// the solve split it, so a spline rebuilt from another's knot data has its dense output
  /// and evaluates, integrates J and reports residual() bit for bit like it; iterations() is 0.
  /// The data are checked: the segments must meet the next keyframes, V and V' must be
  /// continuous and the end conditions hold, all within data.options.residual_tolerance in the
  /// solver's scaled residual (SplineOptions::residual_tolerance).
  /// @throws rcubic::invalid_argument for malformed data (sizes that do not match, fewer
  ///         than 2 knot times, non-finite numbers, times not strictly increasing, periodic
  ///         ends at one end only or with a last rotation other than the first) or bad options;
  ///         rcubic::not_a_rotation for a rotation matrix not orthonormal to 64 epsilon.
  /// @throws rcubic::knot_data_mismatch (an invalid_argument) naming the segment with the
  ///         largest residual if the data are not a spline to the tolerance.
  explicit CubicSpline(const BasicSplineKnotData<S>& data) {
    constexpr const char* who = "CubicSpline (from knot data)";
    detail::validate_options(who, data.options);
    detail::RebuiltSpline<S> r = detail::rebuild_from_knot_data(who, data);
    times_ = data.times;
    scale_ = r.scale;
    knots_ = std::move(r.knots);
    ends_ = corrected_knots(r.problem, r.dense, data.options.threads);
    keys_ = std::move(r.problem.R);
    cubic_ = detail::PiecewiseCubic<S>(std::move(r.dense), times_.front(), times_.back());
    energy_ = scale_.to_physical(cubic_.energy(), 3);
    detail::require_representable(who, energy_, scale_,
                                  std::span<const detail::KnotData<S>>(knots_));
    start_ = data.start;
    end_ = data.end;
    options_ = data.options;
    residual_ = r.residual;
  }

 private:
  /// The solve behind both public constructors (previous may be null).
  CubicSpline(std::span<const BasicKeyframe<S>> keys,
              const BasicEndCondition<std::type_identity_t<S>>& start,
              const BasicEndCondition<std::type_identity_t<S>>& end, const SplineOptions& options,
              const CubicSpline* previous) {
    constexpr const char* who = "CubicSpline";
    detail::validate_options(who, options);
    if (keys.size() < 2) {
      throw invalid_argument(std::string(who) + ": need at least 2 keyframes, got " +
                             std::to_string(keys.size()));
    }
    std::vector<S> t;
    std::vector<SO3<S>> R;
    t.reserve(keys.size());
    R.reserve(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const S ti = keys[i].t;
      if (!std::isfinite(ti)) {
        throw invalid_argument(std::string(who) + ": keyframe " + std::to_string(i) + ": " +
                               detail::describe("t", ti) + " is not finite");
      }
      t.push_back(ti);
      R.push_back(keys[i].R);
    }
    detail::require_strictly_increasing(who, "keyframe times", "t", std::span<const S>(t));
    if (start.is_clamped()) detail::require_finite(who, "clamped start velocity", start.V);
    if (end.is_clamped()) detail::require_finite(who, "clamped end velocity", end.V);
    if (start.is_periodic() || end.is_periodic()) close_loop(who, start, end, R);
    std::vector<S> tau;
    scale_ = detail::time_scale_of(who, t, tau);
    const detail::ShootingProblem<S> pb(std::move(tau), std::move(R),
                                        detail::in_solver_time(start, scale_),
                                        detail::in_solver_time(end, scale_));
    std::vector<detail::KnotData<S>> z;
    detail::StepStore<S> dense;
    if (previous == nullptr) {
      iterations_ = detail::solve_spline(who, pb, z, options, dense, residual_);
    } else {
      iterations_ = detail::resolve_spline(who, pb, z, options, dense, residual_,
                                           scaled_knot_data(who, pb, *previous));
    }
    times_ = std::move(t);
    keys_ = pb.R;
    knots_ = std::move(z);
    ends_ = corrected_knots(pb, dense, options.threads);
    cubic_ = detail::PiecewiseCubic<S>(std::move(dense), times_.front(), times_.back());
    energy_ = scale_.to_physical(cubic_.energy(), 3);
    detail::require_representable(who, energy_, scale_,
                                  std::span<const detail::KnotData<S>>(knots_));
    start_ = start;
    end_ = end;
    options_ = options;
  }

  /// Folds the knot correction into `dense` (spline/detail/spline_evaluation.hpp), in the
  /// solver's time as `dense` and knots_ are: the last segment's end goes to the end
  /// condition (V' = 0, the clamped V, or across the wrap V_0, V'_0).
  /// On `threads` threads as the solve's passes. @return the states the ends are continued from.
  detail::ContinuedEnds<S> corrected_knots(const detail::ShootingProblem<S>& pb,
                                           detail::StepStore<S>& dense, int threads) const {
    const Vec3<S> zero{};
    const bool periodic = pb.end.is_periodic(), clamped = pb.end.is_clamped();
    return detail::correct_knots(dense, std::span<const S>(pb.t), std::span<const SO3<S>>(pb.R),
                                 std::span<const detail::KnotData<S>>(knots_),
                                 periodic  ? &knots_[0].V
                                 : clamped ? &pb.end.V
                                           : nullptr,
                                 periodic  ? &knots_[0].dV
                                 : clamped ? nullptr
                                           : &zero,
                                 threads);
  }

  /// previous's knot data rescaled to pb's intervals (the re-solving constructor's comment).
  static std::vector<detail::KnotData<S>> scaled_knot_data(const char* who,
                                                           const detail::ShootingProblem<S>& pb,
                                                           const CubicSpline& w) {
    if (w.times_.size() != pb.t.size()) {
      throw invalid_argument(std::string(who) + ": the previous spline has " +
                             std::to_string(w.times_.size()) + " keyframes, not " +
                             std::to_string(pb.t.size()));
    }
    for (std::size_t i = 0; i < pb.R.size(); ++i) {
      if (!same_rotation(w.keys_[i], pb.R[i])) {
        throw invalid_argument(std::string(who) + ": keyframe " + std::to_string(i) +
                               " is not the previous spline's (a spline is re-solved "
                               "through the same rotations)");
      }
    }
    // Both sets of knot data are in their own solver's time: the ratio of the intervals there
    // is the physical one's (the scales' powers of two cancel).
    std::vector<detail::KnotData<S>> z(w.knots_.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
      const S k = pb.h[i] / (w.scale_.to_solver(w.times_[i + 1]) - w.scale_.to_solver(w.times_[i]));
      const detail::KnotData<S>& d = w.knots_[i];
      z[i] = detail::KnotData<S>{d.V / k, d.dV / (k * k), d.ddV / (k * k * k)};
    }
    if (pb.start.is_clamped()) z[0].V = pb.start.V;
    return z;
  }

 public:
  /// The end conditions the spline was built with, as given (a world-frame clamp stays one).
  [[nodiscard]] const BasicEndCondition<S>& start_condition() const noexcept { return start_; }
  [[nodiscard]] const BasicEndCondition<S>& end_condition() const noexcept { return end_; }
  /// The options of the solve (kept for a rebuild from knot_data()).
  [[nodiscard]] const SplineOptions& options() const noexcept { return options_; }

  /// The knot data: times, keyframes, V, V', V'' of every segment at its start, the end
  /// conditions and the options. CubicSpline(knot_data()) is this spline, bit for bit.
  [[nodiscard]] BasicSplineKnotData<S> knot_data() const {
    BasicSplineKnotData<S> d{times_, keys_, {}, {}, {}, start_, end_, options_};
    d.V.reserve(knots_.size());
    d.dV.reserve(knots_.size());
    d.ddV.reserve(knots_.size());
    for (const detail::KnotData<S>& k : knots_) {  // exact: scale_ is a power of two
      d.V.push_back(scale_.to_physical(k.V, 1));
      d.dV.push_back(scale_.to_physical(k.dV, 2));
      d.ddV.push_back(scale_.to_physical(k.ddV, 3));
    }
    return d;
  }

  /// The spline at t in [t_0, t_n]. At a knot, V'' is that of the segment starting there
  /// (at t_n, of the last segment).
  ///
  /// The evaluated curve: on each segment the integrated cubic from its knot data (the dense
  /// output of the solve) with the knot correction of spline/detail/knot_correction.hpp, a
  /// rotation vector of the size of the solver's residual that vanishes with its first three
  /// derivatives at the segment's start (where x, V, V', V'' are keyframe i and
  /// segment_data(i) exactly) and takes the segment's end to keyframe i + 1 and to the next
  /// segment's V, V' (at t_n: to R_n and the end condition, V' = 0, the clamped V, or across
  /// the wrap V_0, V'_0). So x(t_i) = R_i at every keyframe, and x, V, V' are continuous
  /// across the knots, to rounding (tests/test_spline_batch.cpp).
  ///
  /// End clamping: a t outside [t_0, t_n] by at most 4 epsilon max(|t_0|, |t_n|) (4 to 8 ulps
  /// of the larger end, the rounding of a computed time such as t_0 + k dt; epsilon of S) is
  /// evaluated at that end, and the sample's t is the end's. Decided exactly. With
  /// Extrapolation::continue_cubic every finite t outside [t_0, t_n] is evaluated on the end
  /// segment's cubic continued from the curve's state at t_0 or t_n (spline/extrapolation.hpp);
  /// the cost grows with the distance from the end.
  /// @throws rcubic::invalid_argument for t not finite, or farther outside [t_0, t_n] without
  ///         continue_cubic (or too far for it: more than 2000 Taylor steps).
  [[nodiscard]] BasicSplineSample<S> evaluate(
      S t, Extrapolation extrapolation = Extrapolation::none) const {
    return detail::sample_at(cubic_, scale_, ends_, t, extrapolation, "CubicSpline::evaluate");
  }

  /// Batch evaluation: out[k] = evaluate(t[k], extrapolation) for every k, bitwise equal (the
  /// same step of the dense output, the same correction and the same arithmetic).
  /// Non-decreasing times cost O(1) a point: each one's step is found by walking forward from
  /// the previous one's, instead of a binary search; times in any order work (a search for
  /// each time behind its predecessor). All times are checked before anything is written, so
  /// on a throw `out` is untouched.
  /// @throws rcubic::invalid_argument if t.size() != out.size(), or for a time evaluate(t)
  ///         rejects.
  void evaluate(std::span<const S> t, std::span<BasicSplineSample<S>> out,
                Extrapolation extrapolation = Extrapolation::none) const {
    detail::sample_all(cubic_, scale_, ends_, t, out, extrapolation, "CubicSpline::evaluate");
  }

  /// Number of segments n (keyframes - 1).
  [[nodiscard]] std::size_t segments() const noexcept { return knots_.size(); }
  /// Knot times t_0..t_n.
  [[nodiscard]] std::span<const S> times() const noexcept { return times_; }
  /// Keyframe i (i <= n). With periodic ends keyframe n is keyframe 0.
  [[nodiscard]] const SO3<S>& keyframe(std::size_t i) const { return keys_.at(i); }
  /// The data (t_i, V, V', V'') of segment i at its start, i < n: the Riemannian cubic on
  /// [t_i, t_{i+1}] is the one with these initial data and x(t_i) = keyframe(i).
  [[nodiscard]] LieQuadratic<S> segment_data(std::size_t i) const {
    const auto& k = knots_.at(i);
    return LieQuadratic<S>(times_[i], scale_.to_physical(k.V, 1), scale_.to_physical(k.dV, 2),
                           scale_.to_physical(k.ddV, 3));
  }
  /// J = int_{t_0}^{t_n} |V'|^2 dt.
  [[nodiscard]] S energy() const noexcept { return energy_; }
  /// Newton iterations taken (0 if the initial guess already met the tolerance, or rebuilt
  /// from knot data).
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  /// The final max-norm of the scaled residual (see SplineOptions::residual_tolerance).
  [[nodiscard]] S residual() const noexcept { return residual_; }

 private:
  /// The angle of a^T b (rad; q and -q alike), and the one "same rotation" test of this class:
  /// within 1e-6 rad (periodic ends' first and last keyframes, a re-solve's keyframes against
  /// the previous spline's).
  static S rotation_gap(const SO3<S>& a, const SO3<S>& b) { return norm((a.inverse() * b).log()); }
  static bool same_rotation(const SO3<S>& a, const SO3<S>& b) {
    return rotation_gap(a, b) <= S(1e-6);
  }

  /// Periodic ends: both, and R_n = R_0 (same_rotation; then made exact).
  static void close_loop(const char* who, const BasicEndCondition<S>& start,
                         const BasicEndCondition<S>& end, std::vector<SO3<S>>& R) {
    if (!(start.is_periodic() && end.is_periodic())) {
      throw invalid_argument(std::string(who) +
                             ": periodic ends must be periodic at both ends, got " + start.name() +
                             " at the start and " + end.name() + " at the end");
    }
    if (!same_rotation(R.front(), R.back())) {
      throw invalid_argument(std::string(who) +
                             ": periodic ends need the first and last keyframes to be the same "
                             "rotation (to 1e-6 rad, q or -q), but they differ by " +
                             detail::describe(rotation_gap(R.front(), R.back())) + " rad");
    }
    R.back() = R.front();
  }

  std::vector<S> times_;
  std::vector<SO3<S>> keys_;
  detail::TimeScale<S> scale_;
  std::vector<detail::KnotData<S>> knots_;  ///< in the solver's time (scale_)
  detail::PiecewiseCubic<S> cubic_;         ///< its steps too
  detail::ContinuedEnds<S> ends_;           ///< in the solver's time too
  BasicEndCondition<S> start_, end_;
  S energy_ = 0;
  SplineOptions options_{};
  S residual_ = 0;
  int iterations_ = 0;
};

/// Class template argument deduction: `CubicSpline s(keys, start, end)` takes its scalar type
/// from the keyframes (a vector or span of `BasicKeyframe<S>`), so the double spelling needs no
/// `<>`.
template <class S, class... Rest>
CubicSpline(const std::vector<BasicKeyframe<S>>&, Rest&&...) -> CubicSpline<S>;
template <class S, class... Rest>
CubicSpline(std::span<BasicKeyframe<S>>, Rest&&...) -> CubicSpline<S>;

/// The scalar type S of a spline type (the element type of its `times()`).
template <class Spline>
using spline_scalar_t = std::remove_cvref_t<decltype(std::declval<const Spline&>().times()[0])>;

/// A spline with an attitude, read through the public API of `CubicSpline<S>`: knot times,
/// keyframes, each segment's initial data (t_i, V, V', V'') and evaluation at one time. What the
/// planning functions (rcubic/planning.hpp) take; `CubicSpline<S>` and `PoseSpline<S>`
/// (rcubic/pose.hpp) are ones, for any S the spline solves in (double, long double).
template <class Spline>
concept AttitudeSpline = requires(const Spline& s, std::size_t i, spline_scalar_t<Spline> t) {
  requires std::floating_point<spline_scalar_t<Spline>>;
  { s.segments() } -> std::same_as<std::size_t>;
  { s.times() } -> std::same_as<std::span<const spline_scalar_t<Spline>>>;
  { s.keyframe(i) } -> std::convertible_to<SO3<spline_scalar_t<Spline>>>;
  { s.segment_data(i) } -> std::same_as<LieQuadratic<spline_scalar_t<Spline>>>;
  { s.evaluate(t) } -> std::derived_from<CubicState<spline_scalar_t<Spline>>>;
};

static_assert(AttitudeSpline<CubicSpline<double>> && AttitudeSpline<CubicSpline<long double>>);

}  // namespace rcubic

// rcubic::precompiled: this area's instantiations for double, declared extern.
#if defined(RCUBIC_PRECOMPILED)
#define RCUBIC_PRECOMPILE_SPLINE
#include "precompiled/instantiations.hpp"
#endif
