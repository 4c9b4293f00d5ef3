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
/// search (spline/detail/shooting.hpp), started from the C^2 rotation-vector spline
/// (spline/detail/warm_start.hpp; from the flat spline beyond 1.25 rad per interval and for
/// periodic ends); where that stalls, continuation in the keyframe angles from the flat spline
/// (spline/detail/continuation.hpp), and where that folds, Newton from a local minimiser of a
/// discretised J (spline/detail/energy_descent.hpp). Each segment is
/// integrated by a Taylor series method (spline/detail/segment_flow.hpp). docs/architecture.md
/// ("Splines") explains the design.
///
/// Units and conventions: t in any unit (seconds, say); V is the body angular velocity
/// (x' = x hat(V)) in rad per that unit, V' in rad per unit^2, J in rad^2 per unit^3;
/// quaternions are scalar-first (w, x, y, z). The scalar type S of `CubicSpline<S>` and
/// `HermiteSegment<S>` is double by default (deduced from the keyframes); long double works
/// too. Objects are immutable after construction: evaluation is const and touches no mutable
/// state, so a spline may be shared read-only between threads.
///
/// Branch choice. Keyframes are rotations, so q and -q (quaternions) are the same keyframe.
/// Between consecutive keyframes the spline follows the branch of the warm start, which uses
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
#include <cstddef>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cubic_state.hpp"
#include "error.hpp"
#include "lie_quadratic.hpp"
#include "so3.hpp"
#include "spline/detail/continuation.hpp"
#include "spline/detail/piecewise_cubic.hpp"
#include "spline/detail/segment_flow.hpp"
#include "spline/detail/shooting.hpp"
#include "spline/detail/spline_evaluation.hpp"
#include "spline/extrapolation.hpp"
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
inline std::vector<Keyframe> keyframes_from_quaternions(
    std::span<const double> times, std::span<const std::array<double, 4>> quaternions) {
  if (times.size() != quaternions.size()) {
    throw invalid_argument("keyframes_from_quaternions: " + std::to_string(times.size()) +
                           " times but " + std::to_string(quaternions.size()) + " quaternions");
  }
  std::vector<Keyframe> keys;
  keys.reserve(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto& q = quaternions[i];
    try {
      keys.push_back(Keyframe{times[i], SO3<double>::from_quaternion(q[0], q[1], q[2], q[3])});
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

namespace detail {

inline void validate_options(const char* who, const SplineOptions& o) {
  require_positive(who, "SplineOptions::tolerance (must be finite and > 0)", o.tolerance);
  require_positive_count(who, "SplineOptions::max_iterations (must be >= 1)", o.max_iterations);
  require_positive_count(who, "SplineOptions::threads (must be >= 1)", o.threads);
}

/// J is summed from step polynomials in powers of the step length; for intervals so long that
/// those powers overflow (fuzz finding: keys at t = 5 and t = 1e19) the sum is not finite, and
/// the solve is rejected rather than returning J = NaN.
template <class S>
void require_finite_energy(const char* who, S J) {
  if (!std::isfinite(J)) {
    throw invalid_argument(
        std::string(who) +
        ": the energy J is not representable in the scalar type for these keyframe "
        "times (an interval is too long)");
  }
}

template <class S>
BasicSplineSample<S> make_sample(S t, const FlowPoint<S>& p) {
  return make_cubic_state(t, rotation_of(p.q), p.V, p.dV, p.ddV);
}

/// Whether t is evaluated by continuing an end cubic: outside [t_0, t_n] and finite, with
/// Extrapolation::continue_cubic.
template <class S>
bool continues(const PiecewiseCubic<S>& c, S t, Extrapolation extrapolation) noexcept {
  return extrapolation == Extrapolation::continue_cubic && std::isfinite(t) &&
         (t < c.t_begin() || t > c.t_end());
}

/// The sample at t: in [t_0, t_n] (or at the end t is within the end slack of: its t is then
/// that end's; spline/detail/piecewise_cubic.hpp states the rule) the dense output; outside,
/// with Extrapolation::continue_cubic, the end cubic continued.
/// @throws rcubic::invalid_argument for t not finite, or farther outside without
///         continue_cubic (or too far for it: spline/detail/end_extrapolation.hpp).
template <class S>
BasicSplineSample<S> sample_at(const PiecewiseCubic<S>& c, const ContinuedEnds<S>& ends, S t,
                               Extrapolation extrapolation, const char* who) {
  if (continues(c, t, extrapolation)) return make_sample(t, ends.continued(t, who));
  const S tc = c.checked_time(t, who);
  return make_sample(tc, c.evaluate_in(c.step_at(tc), tc));
}

/// out[k] = sample_at(c, ends, t[k], extrapolation, who) for every k, bitwise: the same step
/// and the same arithmetic. Every time is checked before anything is written (no partial
/// result); the step of each time is found by walking from the previous time's, so
/// non-decreasing times cost O(1) a point, and times in any other order a binary search each.
/// @throws rcubic::invalid_argument if the sizes differ or a time is rejected by sample_at.
template <class S>
void sample_all(const PiecewiseCubic<S>& c, const ContinuedEnds<S>& ends, std::span<const S> t,
                std::span<BasicSplineSample<S>> out, Extrapolation extrapolation, const char* who) {
  if (t.size() != out.size()) {
    throw invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                           " times but room for " + std::to_string(out.size()) + " samples");
  }
  for (const S tk : t) {
    if (!continues(c, tk, extrapolation)) (void)c.checked_time(tk, who);
  }
  std::size_t step = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (continues(c, t[k], extrapolation)) {
      out[k] = make_sample(t[k], ends.continued(t[k], who));
      continue;
    }
    const S tk = c.checked_time(t[k], who);
    step = c.step_at(tk, step);
    out[k] = make_sample(tk, c.evaluate_in(step, tk));
  }
}

}  // namespace detail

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
      std::ostringstream os;
      os.precision(17);
      os << who << ": need finite t0 < t1, got t0 = " << t0 << ", t1 = " << t1;
      throw invalid_argument(os.str());
    }
    detail::require_finite(who, "V0", V0);
    detail::require_finite(who, "V1", V1);
    const detail::ShootingProblem<S> pb({t0, t1}, {x0, x1}, BasicEndCondition<S>::clamped(V0),
                                        BasicEndCondition<S>::clamped(V1));
    std::vector<detail::KnotData<S>> z = detail::flat_warm_start(pb);
    detail::StepStore<S> dense;
    System system{t1 - t0, V1, detail::SegmentJacobian<S>::Zero()};
    iterations_ = detail::damped_newton(who, pb, z, options, dense, system, residual_);
    data_ = z[0];
    const std::array<S, 2> times{t0, t1};
    const std::array<SO3<S>, 2> keys{x0, x1};
    ends_ = detail::correct_knots(dense, std::span<const S>(times), std::span<const SO3<S>>(keys),
                                  std::span<const detail::KnotData<S>>(z), &V1, nullptr);
    cubic_ = detail::PiecewiseCubic<S>(std::move(dense), t0, t1);
    detail::require_finite_energy(who, cubic_.energy());
  }

  /// The cubic at t in [t0, t1], meeting x1 and V1 at t1 to rounding (CubicSpline::evaluate
  /// says how); a t within 4 epsilon max(|t0|, |t1|) outside is evaluated at that end, and
  /// with Extrapolation::continue_cubic a time farther outside on the cubic continued.
  /// @throws rcubic::invalid_argument for t not finite or farther outside [t0, t1] without
  ///         continue_cubic.
  [[nodiscard]] BasicSplineSample<S> evaluate(
      S t, Extrapolation extrapolation = Extrapolation::none) const {
    return detail::sample_at(cubic_, ends_, t, extrapolation, "HermiteSegment::evaluate");
  }
  /// out[k] = evaluate(t[k], extrapolation) for every k, bitwise (CubicSpline's batch evaluate).
  void evaluate(std::span<const S> t, std::span<BasicSplineSample<S>> out,
                Extrapolation extrapolation = Extrapolation::none) const {
    detail::sample_all(cubic_, ends_, t, out, extrapolation, "HermiteSegment::evaluate");
  }
  /// (t0, V(t0), V'(t0), V''(t0)): the initial data of the cubic.
  [[nodiscard]] LieQuadratic<S> initial_data() const {
    return LieQuadratic<S>(t0_, data_.V, data_.dV, data_.ddV);
  }
  [[nodiscard]] S t0() const noexcept { return t0_; }
  [[nodiscard]] S t1() const noexcept { return t1_; }
  /// J = int_{t0}^{t1} |V'|^2 dt.
  [[nodiscard]] S energy() const noexcept { return cubic_.energy(); }
  /// Newton iterations taken (0 if the warm start already met the tolerance).
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  /// The final max-norm of the scaled residual (see SplineOptions::tolerance).
  [[nodiscard]] S residual() const noexcept { return residual_; }

 private:
  /// The 6 x 6 Newton system in (V'(t0), V''(t0)) with V(t0) fixed.
  struct System {
    S h;
    Vec3<S> V1;
    detail::SegmentJacobian<S> G;

    bool linearise(const detail::ShootingProblem<S>&, std::span<const detail::KnotData<S>>,
                   const detail::Shot<S>&, std::size_t, const detail::SegmentJacobian<S>& J) {
      G = J;
      return true;
    }
    void begin_linearisation(const detail::ShootingProblem<S>&) noexcept {}
    /// Rows (rho, h (V(t1) - V1)) and unknowns (h^2 dV', h^3 dV''): both in radians.
    bool direction(const detail::ShootingProblem<S>&, std::span<const detail::KnotData<S>>,
                   const detail::Shot<S>& s, std::vector<detail::KnotData<S>>& dz) const {
      detail::Mat6e<S> Hw;
      Hw.template topRows<3>() =
          detail::to_e(inverse_right_jacobian(s.rho[0])) * G.template block<3, 6>(0, 3);
      Hw.template bottomRows<3>() = G.template block<3, 6>(3, 3);
      detail::ScaledSegmentBlock<S> block;
      if (!block.factorise(h, Hw)) return false;
      detail::Vec6e<S> r;
      r << detail::to_e(s.rho[0]), detail::to_e(s.ends[0].V - V1);
      const detail::Vec6e<S> dw = block.solve(-r);
      dz.assign(1, detail::KnotData<S>{Vec3<S>{}, detail::from_e(dw.template head<3>()),
                                       detail::from_e(dw.template tail<3>())});
      return isfinite(dz[0].dV) && isfinite(dz[0].ddV);
    }
  };

  S t0_, t1_;
  detail::KnotData<S> data_;
  detail::PiecewiseCubic<S> cubic_;
  detail::ContinuedEnds<S> ends_;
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

  /// The same spline, warm-started from `warm_start`: a spline through the same rotations
  /// (keyframe i of `keys` is `warm_start.keyframe(i)`) at other times, such as the spline
  /// being retimed or the last iterate of a knot-time optimisation.
  ///
  /// A Riemannian cubic keeps its shape under t -> k t with V -> V/k, V' -> V'/k^2 and
  /// V'' -> V''/k^3 (planning/retiming.hpp), so the knot data of `warm_start`'s segment i,
  /// scaled with k_i = h_i (new) / h_i (old), start Newton's method (exact when every k_i is
  /// the same: no Newton step is taken then); a clamped start velocity is the one given.
  /// Newton gets at most 10 steps from there (detail::kWarmStartIterations); if it has not
  /// converged, the solve starts again as the other constructor's does (its cold start). The
  /// result is then the spline the other constructor finds, to the solver's tolerance
  /// (tests/test_spline_warm_start.cpp), and only the cost differs. The step budget is a
  /// guard, not a proof: a start far from that spline (another end condition, very different
  /// times) that converges within 10 steps to another critical spline is not detected, so
  /// the warm start should be a spline with the same end conditions at nearby times.
  /// @throws as the other constructor, and rcubic::invalid_argument if `warm_start` has
  ///         another number of keyframes or a keyframe farther than 1e-6 (Frobenius norm of the
  ///         difference) from that of `keys`.
  CubicSpline(std::span<const BasicKeyframe<S>> keys,
              const BasicEndCondition<std::type_identity_t<S>>& start,
              const BasicEndCondition<std::type_identity_t<S>>& end, const SplineOptions& options,
              const CubicSpline& warm_start)
      : CubicSpline(keys, start, end, options, &warm_start) {}

 private:
  /// The solve behind both public constructors (warm_start may be null).
  CubicSpline(std::span<const BasicKeyframe<S>> keys,
              const BasicEndCondition<std::type_identity_t<S>>& start,
              const BasicEndCondition<std::type_identity_t<S>>& end, const SplineOptions& options,
              const CubicSpline* warm_start) {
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
      if (i > 0 && !(ti > t.back())) {
        std::ostringstream os;
        os.precision(17);
        os << who << ": keyframe times must be strictly increasing: t[" << i << "] = " << ti
           << " <= t[" << i - 1 << "] = " << t.back();
        throw invalid_argument(os.str());
      }
      t.push_back(ti);
      R.push_back(keys[i].R);
    }
    if (start.is_clamped()) detail::require_finite(who, "clamped start velocity", start.V);
    if (end.is_clamped()) detail::require_finite(who, "clamped end velocity", end.V);
    if (start.is_periodic() || end.is_periodic()) close_loop(who, start, end, R);
    const detail::ShootingProblem<S> pb(std::move(t), std::move(R), start, end);
    std::vector<detail::KnotData<S>> z;
    detail::StepStore<S> dense;
    if (warm_start == nullptr) {
      iterations_ = detail::solve_spline(who, pb, z, options, dense, residual_);
    } else {
      iterations_ = detail::solve_spline(who, pb, z, options, dense, residual_,
                                         scaled_knot_data(who, pb, *warm_start));
    }
    times_ = pb.t;
    keys_ = pb.R;
    knots_ = std::move(z);
    // The end condition the last segment's end is corrected to (spline_evaluation.hpp).
    const Vec3<S> zero{};
    const bool periodic = end.is_periodic(), clamped = end.is_clamped();
    ends_ = detail::correct_knots(dense, std::span<const S>(times_), std::span<const SO3<S>>(keys_),
                                  std::span<const detail::KnotData<S>>(knots_),
                                  periodic  ? &knots_[0].V
                                  : clamped ? &pb.end.V
                                            : nullptr,
                                  periodic  ? &knots_[0].dV
                                  : clamped ? nullptr
                                            : &zero);
    cubic_ = detail::PiecewiseCubic<S>(std::move(dense), times_.front(), times_.back());
    detail::require_finite_energy(who, cubic_.energy());
    start_ = start;
    end_ = end;
  }

  /// warm_start's knot data rescaled to pb's intervals (the warm-start constructor's comment).
  static std::vector<detail::KnotData<S>> scaled_knot_data(const char* who,
                                                           const detail::ShootingProblem<S>& pb,
                                                           const CubicSpline& w) {
    if (w.times_.size() != pb.t.size()) {
      throw invalid_argument(std::string(who) + ": the warm start has " +
                             std::to_string(w.times_.size()) + " keyframes, not " +
                             std::to_string(pb.t.size()));
    }
    for (std::size_t i = 0; i < pb.R.size(); ++i) {
      if (!(frobenius_norm(w.keys_[i].matrix() - pb.R[i].matrix()) <= S(1e-6))) {
        throw invalid_argument(std::string(who) + ": keyframe " + std::to_string(i) +
                               " is not the warm start's (a warm start must go through the "
                               "same rotations)");
      }
    }
    std::vector<detail::KnotData<S>> z(w.knots_.size());
    for (std::size_t i = 0; i < z.size(); ++i) {
      const S k = pb.h[i] / (w.times_[i + 1] - w.times_[i]);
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
    return detail::sample_at(cubic_, ends_, t, extrapolation, "CubicSpline::evaluate");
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
    detail::sample_all(cubic_, ends_, t, out, extrapolation, "CubicSpline::evaluate");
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
    return LieQuadratic<S>(times_[i], k.V, k.dV, k.ddV);
  }
  /// J = int_{t_0}^{t_n} |V'|^2 dt.
  [[nodiscard]] S energy() const noexcept { return cubic_.energy(); }
  /// Newton iterations taken (0 if the warm start already met the tolerance).
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  /// The final max-norm of the scaled residual (see SplineOptions::tolerance).
  [[nodiscard]] S residual() const noexcept { return residual_; }

 private:
  /// Periodic ends: both, and R_n = R_0 to 1e-6 rad (then made exact).
  static void close_loop(const char* who, const BasicEndCondition<S>& start,
                         const BasicEndCondition<S>& end, std::vector<SO3<S>>& R) {
    if (!(start.is_periodic() && end.is_periodic())) {
      throw invalid_argument(std::string(who) +
                             ": periodic ends must be periodic at both ends, got " + start.name() +
                             " at the start and " + end.name() + " at the end");
    }
    const S gap = norm((R.front().inverse() * R.back()).log());
    if (!(gap <= S(1e-6))) {
      std::ostringstream os;
      os.precision(17);
      os << who << ": periodic ends need the first and last keyframes to be the same rotation "
         << "(to 1e-6 rad, q or -q), but they differ by " << static_cast<double>(gap) << " rad";
      throw invalid_argument(os.str());
    }
    R.back() = R.front();
  }

  std::vector<S> times_;
  std::vector<SO3<S>> keys_;
  std::vector<detail::KnotData<S>> knots_;
  detail::PiecewiseCubic<S> cubic_;
  detail::ContinuedEnds<S> ends_;
  BasicEndCondition<S> start_, end_;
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

}  // namespace rcubic
