#pragma once
/// @file spline/options.hpp
/// What a spline solve is asked for: the end conditions and the solver options. Public types
/// (namespace rcubic), in their own header so that the solver internals (spline/detail/) use
/// them too instead of copies.

#include "../vec3.hpp"

namespace rcubic {

/// What a spline does at one end. `EndCondition` is the double one.
template <class S>
struct BasicEndCondition {
  enum class Kind { natural, clamped };
  Kind kind = Kind::natural;
  Vec3<S> V{};  ///< the body angular velocity, for clamped ends

  /// V' = 0 there (the criticality condition of a free end, Example 3).
  static BasicEndCondition natural() noexcept { return BasicEndCondition{}; }
  /// V = `velocity` there (body angular velocity, rad per time unit).
  static BasicEndCondition clamped(const Vec3<S>& velocity) noexcept {
    return BasicEndCondition{Kind::clamped, velocity};
  }
  [[nodiscard]] bool is_clamped() const noexcept { return kind == Kind::clamped; }
};
using EndCondition = BasicEndCondition<double>;

struct SplineOptions {
  /// Newton stops when every scaled residual is at most this (> 0): the rotation mismatches
  /// log(R_{i+1}^T x(t_{i+1}^-)) in radians, the velocity mismatches (continuity, clamped
  /// ends) times the knot's time scale h, and the acceleration mismatches (continuity,
  /// natural ends) times h^2. h is the adjacent interval, or the mean of the two at an
  /// interior knot.
  double tolerance = 1e-10;
  /// Newton iterations allowed (>= 1) per solve: the direct solve from the flat start and,
  /// if that stalls far from the solution, each stage of the continuation in the keyframe
  /// angles (spline/detail/continuation.hpp). A budget below the default 50 disables the
  /// continuation (the first failure is reported).
  int max_iterations = 50;
};

}  // namespace rcubic
