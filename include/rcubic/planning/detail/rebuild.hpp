#pragma once
/// @file rebuild.hpp
/// A spline of the same type through the same rotations at new knot times: the one place
/// where planning constructs splines. Each rebuild is warm-started (the spline's warm-start
/// constructor) from a spline through the same rotations: the given one, or the caller's
/// latest iterate, rescaled per interval to the new times. The end conditions are the spline's
/// own (`start_condition()`, `end_condition()`), so periodic and world-frame clamped ends
/// survive a rebuild.
///
/// A spline type that carries more than an attitude (rcubic::PoseSpline) supplies its own end
/// conditions, `planning_ends()` (a type with `scaled(first, last)`, the action of a time
/// scaling on them), and its own rebuild, `rebuilt(t, ends, options, warm)`; planning then uses
/// those, and takes no end conditions from the caller for it.

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "../../error.hpp"
#include "../../spline.hpp"
#include "../../validate.hpp"
#include "../spline_ends.hpp"

namespace rcubic {
namespace detail {

/// The spline's knot times.
template <class Spline>
std::vector<spline_scalar_t<Spline>> knot_times(const Spline& s) {
  const auto t = s.times();
  return std::vector<spline_scalar_t<Spline>>(t.begin(), t.end());
}

/// The spline's own end conditions (`planning_ends()` where the spline type has it).
template <class Spline>
auto ends_of(const Spline& s) {
  if constexpr (requires { s.planning_ends(); }) {
    return s.planning_ends();
  } else {
    return SplineEndsOf<Spline>{s.start_condition(), s.end_condition()};
  }
}

/// The same rotations at times `t` (t.size() == segments() + 1), with end conditions `ends`,
/// warm-started from `warm` (a spline through the same rotations; `s` itself by default). The
/// warm start changes the cost, not the spline (to the solve's tolerance).
template <class Spline, class Ends>
Spline rebuild(const Spline& s, std::span<const spline_scalar_t<Spline>> t, const Ends& ends,
               const SplineOptions& options, const Spline* warm = nullptr) {
  if constexpr (requires { s.rebuilt(t, ends, options, s); }) {
    return s.rebuilt(t, ends, options, warm != nullptr ? *warm : s);
  } else {
    using Key = BasicKeyframe<spline_scalar_t<Spline>>;
    std::vector<Key> keys;
    keys.reserve(t.size());
    for (std::size_t i = 0; i < t.size(); ++i)
      keys.push_back(Key{t[i], s.keyframe(i)});
    return Spline(keys, ends.start, ends.end, options, warm != nullptr ? *warm : s);
  }
}

/// Throws invalid_argument if `ends` cannot be the end conditions `s` was built with: a
/// clamped V must match V at that end (a world-frame clamp omega must match x V; to 1e-6
/// relative to the rate scale), a natural end must have V' = 0 there (to 1e-6 relative to the
/// acceleration scale of its segment), and periodic ends must be given for a periodic spline
/// and only for one.
template <class Spline>
void check_ends(const char* who, const Spline& s, const SplineEndsOf<Spline>& ends) {
  using S = spline_scalar_t<Spline>;
  const auto t = s.times();
  auto check = [&](const BasicEndCondition<S>& e, S at, std::size_t seg, const char* which) {
    const auto p = s.evaluate(at);
    const auto d = s.segment_data(seg);
    const S h = t[seg + 1] - t[seg];
    const S rate_scale = std::max(norm(p.V), norm(d.V0())) + S(1e-300);
    const S accel_scale = std::max({norm(d.dV0()), norm(d.ddV0()) * h, rate_scale / h}) + S(1e-300);
    bool ok = true;
    if (e.is_periodic() || s.start_condition().is_periodic()) {
      ok = e.is_periodic() && s.start_condition().is_periodic();
    } else if (e.is_clamped()) {
      const auto V = e.kind == BasicEndCondition<S>::Kind::clamped_world ? p.x * p.V : p.V;
      ok = norm(V - e.V) <= 1e-6 * std::max(rate_scale, norm(e.V));
    } else {
      ok = norm(p.dV) <= 1e-6 * accel_scale;
    }
    if (!ok) {
      throw invalid_argument(std::string(who) + ": the " + which + " end condition given (" +
                             e.name() + ") is not the one the spline was built with (" +
                             describe("V", p.V) + ", " + describe("V'", p.dV) + " there)");
    }
  };
  check(ends.start, t.front(), 0, "start");
  check(ends.end, t.back(), s.segments() - 1, "end");
}

/// The end conditions to rebuild with: `given` (checked against the spline), or the spline's own.
/// A spline type with its own `planning_ends()` takes none from the caller.
template <class Spline>
auto resolve_ends(const char* who, const Spline& s,
                  const std::optional<SplineEndsOf<Spline>>& given) -> decltype(ends_of(s)) {
  if (!given) return ends_of(s);
  if constexpr (requires { s.planning_ends(); }) {
    throw invalid_argument(std::string(who) +
                           ": this spline type's end conditions are its own (it carries more "
                           "than an attitude): give none");
  } else {
    check_ends(who, s, *given);
    return *given;
  }
}

}  // namespace detail
}  // namespace rcubic
