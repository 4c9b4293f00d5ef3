#pragma once
/// @file spline/options.hpp
/// What a spline solve is asked for: the end conditions and the solver options. Public types
/// (namespace rcubic), in their own header so that the solver internals (spline/detail/) use
/// them too instead of copies.

#include "../so3.hpp"
#include "../vec3.hpp"

namespace rcubic {

/// What a spline does at one end. `EndCondition` is the double one.
///
/// Frames: V is the body angular velocity (x' = x hat(V)), omega = x V the world one. At an end
/// the attitude is the keyframe R there, so a world-frame clamp omega is the body clamp
/// V = R^T omega (`body_velocity`).
template <class S>
struct BasicEndCondition {
  enum class Kind { natural, clamped, clamped_world, periodic };
  Kind kind = Kind::natural;
  /// The given angular velocity: body V for `clamped`, world omega for `clamped_world`.
  Vec3<S> V{};

  /// V' = 0 there (the criticality condition of a free end, Example 3).
  static BasicEndCondition natural() noexcept { return BasicEndCondition{}; }
  /// V = `velocity` there (body angular velocity, rad per time unit).
  static BasicEndCondition clamped(const Vec3<S>& velocity) noexcept {
    return BasicEndCondition{Kind::clamped, velocity};
  }
  /// The same, from an Eigen 3-vector or a std::array of 3 (Vec3Like, rcubic/vec3.hpp).
  template <Vec3Like<S> V>
  static BasicEndCondition clamped(const V& velocity) noexcept {
    return clamped(to_vec3<S>(velocity));
  }
  /// omega = x V = `omega` there (world angular velocity, rad per time unit): V = R^T omega
  /// with R the keyframe at that end.
  static BasicEndCondition clamped_world(const Vec3<S>& omega) noexcept {
    return BasicEndCondition{Kind::clamped_world, omega};
  }
  /// The same, from an Eigen 3-vector or a std::array of 3 (Vec3Like, rcubic/vec3.hpp).
  template <Vec3Like<S> V>
  static BasicEndCondition clamped_world(const V& omega) noexcept {
    return clamped_world(to_vec3<S>(omega));
  }
  /// A closed loop: both ends must be periodic and the first and last keyframes the same
  /// rotation (to 1e-6 rad, q or -q); x, V and V' are then continuous across the wrap
  /// t_n -> t_0 (docs/architecture.md, "Periodic ends").
  static BasicEndCondition periodic() noexcept { return BasicEndCondition{Kind::periodic, {}}; }

  /// V is given there (in either frame).
  [[nodiscard]] bool is_clamped() const noexcept {
    return kind == Kind::clamped || kind == Kind::clamped_world;
  }
  [[nodiscard]] bool is_periodic() const noexcept { return kind == Kind::periodic; }
  /// The clamped body velocity at an end whose keyframe is `R`: V, or R^T omega.
  [[nodiscard]] Vec3<S> body_velocity(const SO3<S>& R) const noexcept {
    return kind == Kind::clamped_world ? R.inverse() * V : V;
  }
  /// "natural", "clamped", "clamped_world" or "periodic" (for messages).
  [[nodiscard]] const char* name() const noexcept {
    switch (kind) {
      case Kind::clamped:
        return "clamped";
      case Kind::clamped_world:
        return "clamped_world";
      case Kind::periodic:
        return "periodic";
      case Kind::natural:
        break;
    }
    return "natural";
  }
};
using EndCondition = BasicEndCondition<double>;

struct SplineOptions {
  /// Newton stops when every scaled residual is at most this (> 0): the rotation mismatches
  /// log(R_{i+1}^T x(t_{i+1}^-)) in radians, the velocity mismatches (continuity, clamped
  /// ends) times the knot's time scale h, and the acceleration mismatches (continuity,
  /// natural ends) times h^2. h is the adjacent interval, or the mean of the two at an
  /// interior knot.
  double residual_tolerance = 1e-10;
  /// Newton steps (>= 1) after which the direct solve (from the rotation-vector spline, or the
  /// flat spline beyond 1.25 rad per interval and for periodic ends) stops unless it is still
  /// converging: past this count it goes on while its residual fell by a factor of 10 over the
  /// last 3 steps (a guard against stagnation, not a cliff: a contracting solve is not cut
  /// off). The globalisers take their own budgets: 8 Newton steps per stage of the
  /// continuation in the keyframe angles and 20 per Newton polish of the energy descent
  /// (spline/detail/tuning.hpp).
  int max_iterations = 50;
  /// Threads (>= 1) over which each integration pass of the shooting solve splits the
  /// segments, in contiguous ranges of at least 64 segments (so a spline of fewer than 128
  /// segments is built on the calling thread; the speed-up measured per size is in
  /// docs/benchmarks.md). An int down to the threading code, so that a negative count is
  /// rejected with invalid_argument instead of wrapping to a huge unsigned one. 1, the
  /// default, uses only the calling thread: the library starts no thread of its own unless
  /// asked here. The
  /// solution is the same to the tolerance, but not bitwise: each range chooses its own first
  /// step length, so the rounding depends on the number of ranges (it is deterministic for a
  /// given number). The energy descent's own iteration (spline/detail/energy_descent.hpp),
  /// which only the hardest keyframe sets reach, runs on the calling thread; its Newton
  /// polish takes this option.
  int threads = 1;
  /// Where the direct solve stops far from the solution (its residual above 1e-6), the
  /// globalisers take over: the continuation in the keyframe angles from the flat spline, then
  /// Newton from minimisers of a discretised J (include/rcubic/spline/README.md, "Globalisation").
  /// false reports the direct solve's failure as it is: bounded work (the globalisers can take
  /// hundreds of Newton steps on the hardest sets), as a fuzzer or a real-time caller needs.
  bool globalise = true;
};

}  // namespace rcubic
