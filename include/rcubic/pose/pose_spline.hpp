#pragma once
/// @file pose/pose_spline.hpp
/// Pose splines on SO(3) x R^3: the attitude x(t) and the position p(t) through one set of
/// keyframes (t_i, R_i, p_i), critical for
///   J = int |V'|^2 + |p''|^2 / rho^2 dt
/// with the product metric (the bi-invariant one on SO(3), the Euclidean one on R^3, a length
/// scale rho between them). J is a sum of a term in x alone and a term in p alone, so its
/// critical curves through the keyframes decouple: the attitude is the Riemannian cubic spline
/// (`CubicSpline`, rcubic/spline.hpp) and the position the Euclidean cubic spline with the same
/// knots (pose/euclidean_spline.hpp), each with its own end conditions. rho changes neither
/// part; it weighs them where they are traded against each other (knot-time optimisation).
///
/// Frames: V is the body angular velocity (x' = x hat(V)), p and its derivatives are in the
/// world frame; the body-frame linear velocity is x^T p' (`linear_body_rates`).
/// Immutable after construction; safe to share read-only between threads.

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../cubic_state.hpp"
#include "../error.hpp"
#include "../spline.hpp"
#include "../validate.hpp"
#include "../vec3.hpp"
#include "euclidean_spline.hpp"

namespace rcubic {

/// What a pose spline does at one end: one condition per part. `PoseEndCondition` is the
/// double one. Periodic ends close both parts at both ends.
template <class S>
struct BasicPoseEndCondition {
  BasicEndCondition<S> attitude = BasicEndCondition<S>::natural();
  BasicLinearEndCondition<S> position = BasicLinearEndCondition<S>::natural();

  /// V' = 0 and p'' = 0 there.
  static BasicPoseEndCondition natural() noexcept { return BasicPoseEndCondition{}; }
  /// Both parts closed (a loop in attitude and position).
  static BasicPoseEndCondition periodic() noexcept {
    return BasicPoseEndCondition{BasicEndCondition<S>::periodic(),
                                 BasicLinearEndCondition<S>::periodic()};
  }
  [[nodiscard]] bool is_periodic() const noexcept {
    return attitude.is_periodic() || position.is_periodic();
  }
};
using PoseEndCondition = BasicPoseEndCondition<double>;

/// The end conditions of a pose spline at both ends, as planning rebuilds it
/// (planning/detail/rebuild.hpp): `scaled` is a time scaling's action on them (t -> k t divides
/// every clamped velocity, angular and linear, by the k of its interval).
template <class S>
struct BasicPoseEnds {
  BasicPoseEndCondition<S> start, end;

  [[nodiscard]] BasicPoseEnds scaled(S first, S last) const noexcept {
    BasicPoseEnds r = *this;
    r.start.attitude.V = r.start.attitude.V / first;  // natural, periodic: V is 0 and unused
    r.start.position.v = r.start.position.v / first;
    r.end.attitude.V = r.end.attitude.V / last;
    r.end.position.v = r.end.position.v / last;
    return r;
  }
};

/// A pose spline at one time: the attitude part (CubicState: x, V, V', V'', V''') and the
/// position p with p', p'', p''' (world frame; p''' jumps at knots as V'' does).
template <class S>
struct BasicPoseSample : CubicState<S> {
  Vec3<S> p, dp, ddp, dddp;
};
using PoseSample = BasicPoseSample<double>;

/// The linear rates of a pose sample in the body frame: x^T p', x^T p'', x^T p''' (the world
/// vectors in body axes).
template <class S>
struct LinearBodyRates {
  Vec3<S> velocity, acceleration, jerk;
};
template <class S>
LinearBodyRates<S> linear_body_rates(const BasicPoseSample<S>& s) noexcept {
  const SO3<S> xt = s.x.inverse();
  return LinearBodyRates<S>{xt * s.dp, xt * s.ddp, xt * s.dddp};
}

/// The pose spline through keyframes (t_i, R_i) and positions p_i (file comment).
template <class S = double>
class PoseSpline {
 public:
  using Scalar = S;
  using Sample = BasicPoseSample<S>;

  /// `keys` give t_i and R_i, `positions` p_i (one per keyframe). Each end condition has an
  /// attitude part (natural, clamped body or world frame) and a position part (natural,
  /// clamped world-frame velocity); periodic ends must close both parts at both ends, with
  /// the first and last keyframes the same rotation (CubicSpline) and the same position
  /// (EuclideanCubicSpline).
  /// @throws rcubic::invalid_argument for positions of the wrong length (none at all with a
  ///         linear clamp says so), a non-finite position or linear velocity, periodic ends not
  ///         closing both parts or whose first and last positions differ; what CubicSpline
  ///         throws.
  PoseSpline(std::span<const BasicKeyframe<S>> keys, std::span<const Vec3<S>> positions,
             const BasicPoseEndCondition<std::type_identity_t<S>>& start,
             const BasicPoseEndCondition<std::type_identity_t<S>>& end,
             const SplineOptions& options = {})
      : attitude_(checked_attitude(keys, positions, start, end, options, nullptr)),
        position_(attitude_.times(), positions, start.position, end.position),
        start_(start),
        end_(end) {}

  /// The same pose spline, its attitude warm-started from `warm_start`'s (CubicSpline's
  /// warm-start constructor: the same spline to the solve's tolerance, at a lower cost).
  PoseSpline(std::span<const BasicKeyframe<S>> keys, std::span<const Vec3<S>> positions,
             const BasicPoseEndCondition<std::type_identity_t<S>>& start,
             const BasicPoseEndCondition<std::type_identity_t<S>>& end,
             const SplineOptions& options, const PoseSpline& warm_start)
      : attitude_(checked_attitude(keys, positions, start, end, options, &warm_start.attitude_)),
        position_(attitude_.times(), positions, start.position, end.position),
        start_(start),
        end_(end) {}

  /// The pose spline of its two parts, fitted or rebuilt (CubicSpline from knot data,
  /// EuclideanCubicSpline from moments: Python's pickle, no solve). The end conditions are the
  /// parts' own.
  /// @throws rcubic::invalid_argument unless both parts have the same knot times (bit for bit)
  ///         and are periodic together or not at all.
  PoseSpline(CubicSpline<S> attitude, EuclideanCubicSpline<S> position)
      : attitude_(std::move(attitude)),
        position_(std::move(position)),
        start_{attitude_.start_condition(), position_.start_condition()},
        end_{attitude_.end_condition(), position_.end_condition()} {
    constexpr const char* who = "PoseSpline (from parts)";
    const std::span<const S> ta = attitude_.times(), tp = position_.times();
    if (ta.size() != tp.size()) {
      throw invalid_argument(std::string(who) + ": the attitude has " + std::to_string(ta.size()) +
                             " knots and the position " + std::to_string(tp.size()));
    }
    for (std::size_t i = 0; i < ta.size(); ++i) {
      if (!(ta[i] == tp[i])) {
        const std::string k = "[" + std::to_string(i) + "]";
        throw invalid_argument(std::string(who) + ": the parts' knot times differ: attitude " +
                               detail::describe(("t" + k).c_str(), ta[i]) + ", position " +
                               detail::describe(("t" + k).c_str(), tp[i]));
      }
    }
    if (start_.attitude.is_periodic() != start_.position.is_periodic()) {
      throw invalid_argument(
          std::string(who) + ": periodic ends close both parts, got an attitude " +
          start_.attitude.name() + " / " + end_.attitude.name() + " and a position " +
          start_.position.name() + " / " + end_.position.name());
    }
  }

  /// The attitude part: the Riemannian cubic spline through (t_i, R_i).
  [[nodiscard]] const CubicSpline<S>& attitude() const noexcept { return attitude_; }
  /// The position part: the Euclidean cubic spline through (t_i, p_i).
  [[nodiscard]] const EuclideanCubicSpline<S>& position() const noexcept { return position_; }

  [[nodiscard]] const BasicPoseEndCondition<S>& start_condition() const noexcept { return start_; }
  [[nodiscard]] const BasicPoseEndCondition<S>& end_condition() const noexcept { return end_; }

  /// The pose at t in [t_0, t_n], with CubicSpline::evaluate's rule at the knots (the segment
  /// starting there) and its end clamping (a t within 4 epsilon outside is the end's).
  /// @throws rcubic::invalid_argument as CubicSpline::evaluate.
  [[nodiscard]] Sample evaluate(S t) const {
    const CubicState<S> a = attitude_.evaluate(t);
    return with_position(a, position_.segment_at(a.t));
  }

  /// out[k] = evaluate(t[k]) for every k, bitwise; non-decreasing times cost O(1) a point
  /// (CubicSpline's batch evaluate, and the position segments walked forward). All times are
  /// checked before anything is written.
  /// @throws rcubic::invalid_argument if the sizes differ or for a time evaluate rejects.
  void evaluate(std::span<const S> t, std::span<Sample> out) const {
    constexpr const char* who = "PoseSpline::evaluate";
    if (t.size() != out.size()) {
      throw invalid_argument(std::string(who) + ": " + std::to_string(t.size()) +
                             " times but room for " + std::to_string(out.size()) + " samples");
    }
    for (const S tk : t)
      (void)attitude_.evaluate(tk);  // the checks (and their messages) of the attitude part
    constexpr std::size_t kChunk = 256;
    std::vector<CubicState<S>> chunk(std::min(kChunk, t.size()));
    std::size_t segment = EuclideanCubicSpline<S>::no_hint;
    for (std::size_t i = 0; i < t.size(); i += kChunk) {
      const std::size_t m = std::min(kChunk, t.size() - i);
      attitude_.evaluate(t.subspan(i, m), std::span(chunk).first(m));
      for (std::size_t k = 0; k < m; ++k) {
        segment = position_.segment_at(chunk[k].t, segment);
        out[i + k] = with_position(chunk[k], segment);
      }
    }
  }

  /// Number of segments n (keyframes - 1).
  [[nodiscard]] std::size_t segments() const noexcept { return attitude_.segments(); }
  /// Knot times t_0..t_n.
  [[nodiscard]] std::span<const S> times() const noexcept { return attitude_.times(); }
  /// Keyframe i's rotation R_i.
  [[nodiscard]] const SO3<S>& keyframe(std::size_t i) const { return attitude_.keyframe(i); }
  /// Keyframe i's position p_i.
  [[nodiscard]] const Vec3<S>& keyframe_position(std::size_t i) const { return position_.point(i); }
  /// The attitude's data (t_i, V, V', V'') of segment i at its start (CubicSpline).
  [[nodiscard]] LieQuadratic<S> segment_data(std::size_t i) const {
    return attitude_.segment_data(i);
  }
  /// J_att = int |V'|^2 dt (rad^2 per time unit^3).
  [[nodiscard]] S attitude_energy() const noexcept { return attitude_.energy(); }
  /// J_pos = int |p''|^2 dt (length^2 per time unit^3).
  [[nodiscard]] S position_energy() const noexcept { return position_.energy(); }
  /// J = J_att + J_pos / rho^2 with the length scale rho > 0 (file comment).
  /// @throws rcubic::invalid_argument unless rho is finite and > 0.
  [[nodiscard]] S energy(S length_scale) const {
    detail::require_positive("PoseSpline::energy", "length scale rho (must be finite and > 0)",
                             length_scale);
    return attitude_.energy() + position_.energy() / (length_scale * length_scale);
  }
  /// The attitude solve's Newton iterations and final residual (CubicSpline).
  [[nodiscard]] int iterations() const noexcept { return attitude_.iterations(); }
  [[nodiscard]] S residual() const noexcept { return attitude_.residual(); }

  /// Both ends' conditions, for planning's rebuilds (planning/detail/rebuild.hpp).
  [[nodiscard]] BasicPoseEnds<S> planning_ends() const noexcept {
    return BasicPoseEnds<S>{start_, end_};
  }
  /// The same keyframes at times `t` with end conditions `ends`, warm-started from `warm`
  /// (a pose spline through the same keyframes): planning's rebuild of a pose spline.
  [[nodiscard]] PoseSpline rebuilt(std::span<const S> t, const BasicPoseEnds<S>& ends,
                                   const SplineOptions& options, const PoseSpline& warm) const {
    if (t.size() != segments() + 1) {
      throw invalid_argument("PoseSpline::rebuilt: " + std::to_string(t.size()) + " times for " +
                             std::to_string(segments() + 1) + " keyframes");
    }
    std::vector<BasicKeyframe<S>> keys(t.size());
    std::vector<Vec3<S>> p(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      keys[i] = BasicKeyframe<S>{t[i], keyframe(i)};
      p[i] = keyframe_position(i);
    }
    return PoseSpline(keys, p, ends.start, ends.end, options, warm);
  }

 private:
  /// The checks that involve both parts, then the attitude solve.
  static CubicSpline<S> checked_attitude(std::span<const BasicKeyframe<S>> keys,
                                         std::span<const Vec3<S>> positions,
                                         const BasicPoseEndCondition<S>& start,
                                         const BasicPoseEndCondition<S>& end,
                                         const SplineOptions& options, const CubicSpline<S>* warm) {
    constexpr const char* who = "PoseSpline";
    if (positions.empty() && (start.position.is_clamped() || end.position.is_clamped())) {
      throw invalid_argument(std::string(who) +
                             ": a clamped linear velocity needs positions, but none were given");
    }
    if (positions.size() != keys.size()) {
      throw invalid_argument(std::string(who) + ": " + std::to_string(positions.size()) +
                             " positions for " + std::to_string(keys.size()) + " keyframes");
    }
    const bool periodic = start.attitude.is_periodic() && end.attitude.is_periodic() &&
                          start.position.is_periodic() && end.position.is_periodic();
    if (!periodic && (start.is_periodic() || end.is_periodic())) {
      throw invalid_argument(std::string(who) +
                             ": periodic ends close both parts at both ends, got attitude " +
                             start.attitude.name() + " / " + end.attitude.name() + ", position " +
                             start.position.name() + " / " + end.position.name());
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
      detail::require_finite(who, ("position of keyframe " + std::to_string(i)).c_str(),
                             positions[i]);
    }
    if (start.position.is_clamped()) {
      detail::require_finite(who, "clamped start linear velocity", start.position.v);
    }
    if (end.position.is_clamped()) {
      detail::require_finite(who, "clamped end linear velocity", end.position.v);
    }
    // The positions' periodic check before the attitude solve, so that no solve is spent on
    // keyframes it rejects.
    if (periodic) detail::require_same_ends(who, positions);
    return warm == nullptr ? CubicSpline<S>(keys, start.attitude, end.attitude, options)
                           : CubicSpline<S>(keys, start.attitude, end.attitude, options, *warm);
  }

  Sample with_position(const CubicState<S>& a, std::size_t segment) const noexcept {
    const LinearState<S> l = position_.evaluate_in(segment, a.t);
    return Sample{a, l.p, l.dp, l.ddp, l.dddp};
  }

  CubicSpline<S> attitude_;
  EuclideanCubicSpline<S> position_;
  BasicPoseEndCondition<S> start_, end_;
};

// The planning functions take a pose spline as they take its attitude (rcubic/spline.hpp).
static_assert(AttitudeSpline<PoseSpline<double>> && AttitudeSpline<PoseSpline<long double>>);

}  // namespace rcubic
