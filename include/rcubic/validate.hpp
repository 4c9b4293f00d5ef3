#pragma once
/// @file validate.hpp
/// The one set of argument checks of rcubic: finite scalars and vectors, option ranges,
/// strictly increasing times and output-time grids. Every check throws `rcubic::invalid_argument`
/// with a message of the form
///   "<who>: <what is wrong> <name> = <value>"
/// where <who> is the public function or constructor that was called and every number is
/// printed by `describe` (17 significant digits). Every check runs in every build type.
///
/// Adopting it (solver or spline code): call `detail::validate_output_times(who, t0, times)`
/// for a sorted time grid, `detail::require_finite(who, name, v)` for data, and
/// `require_positive` / `require_at_least` / `require_nonnegative` / `require_positive_count`
/// for options, naming options as "Type::field" so that the message says which one.

#include <cstddef>
#include <span>
#include <string>

#include "error.hpp"
#include "math/cmath.hpp"
#include "vec3.hpp"

namespace rcubic::detail {

/// "name = (v0, v1, v2)", each component as describe(value) (error.hpp) formats it.
template <class S>
std::string describe(const char* name, const Vec3<S>& v) {
  return std::string(name) + " = (" + describe(v[0]) + ", " + describe(v[1]) + ", " +
         describe(v[2]) + ")";
}

/// "who: " + message, or the message alone when who is empty.
inline std::string prefixed(const char* who, const std::string& message) {
  return (who == nullptr || *who == '\0') ? message : std::string(who) + ": " + message;
}

template <class Value>
[[noreturn]] void throw_invalid(const char* who, const char* problem, const char* name,
                                const Value& value) {
  throw invalid_argument(prefixed(who, std::string(problem) + describe(name, value)));
}

/// Throws unless `value` is finite. Usable in constant expressions (the throwing path is never
/// reached there).
template <class S>
constexpr void require_finite(const char* who, const char* name, S value) {
  if (!detail::isfinite(value)) throw_invalid(who, "non-finite ", name, value);
}

/// Throws unless every component of `v` is finite.
template <class S>
constexpr void require_finite(const char* who, const char* name, const Vec3<S>& v) {
  if (!rcubic::isfinite(v)) throw_invalid(who, "non-finite component in ", name, v);
}

/// Throws unless `value` is finite and > 0. `name` should state the rule, e.g.
/// "CvodeOptions::rtol (must be finite and > 0)".
template <class S>
constexpr void require_positive(const char* who, const char* name, S value) {
  if (!(value > S(0)) || !detail::isfinite(value)) throw_invalid(who, "", name, value);
}

/// Throws unless `value` is finite and >= 0.
template <class S>
constexpr void require_nonnegative(const char* who, const char* name, S value) {
  if (!(value >= S(0)) || !detail::isfinite(value)) throw_invalid(who, "", name, value);
}

/// Throws unless `value` is finite and >= `lower`.
template <class S>
constexpr void require_at_least(const char* who, const char* name, S value, S lower) {
  if (!(value >= lower) || !detail::isfinite(value)) throw_invalid(who, "", name, value);
}

/// Throws unless the count `n` (steps, iterations) is > 0.
template <class Integer>
constexpr void require_positive_count(const char* who, const char* name, Integer n) {
  if (!(n > Integer(0))) throw_invalid(who, "", name, n);
}

/// The first i >= 1 with t[i] not above t[i - 1] (a NaN is not above anything), or t.size()
/// when t is strictly increasing: the one strictly-increasing test (require_strictly_increasing
/// throws on it; the tools report its index their own way).
template <class S>
std::size_t first_not_increasing(std::span<const S> t) noexcept {
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) return i;
  }
  return t.size();
}

/// @throws rcubic::invalid_argument "who: <what> must be strictly increasing: <name>[i] = a <=
///         <name>[i-1] = b" at first_not_increasing(t).
template <class S>
void require_strictly_increasing(const char* who, const char* what, const char* name,
                                 std::span<const S> t) {
  const std::size_t i = first_not_increasing(t);
  if (i == t.size()) return;
  auto element = [&](std::size_t k) {
    return describe((std::string(name) + "[" + std::to_string(k) + "]").c_str(), t[k]);
  };
  throw invalid_argument(prefixed(who, std::string(what) + " must be strictly increasing: " +
                                           element(i) + " <= " + element(i - 1)));
}

/// Output times of an integrator started at t0: at least one, finite, >= t0 and strictly
/// increasing (a time equal to t0 returns the initial data).
template <class S>
void validate_output_times(const char* who, S t0, std::span<const S> times) {
  if (times.empty()) throw invalid_argument(prefixed(who, "no output times given"));
  S prev = t0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const S t = times[i];
    if (detail::isfinite(t) && t >= t0 && (i == 0 || t > prev)) {
      prev = t;
      continue;
    }
    // The name is formed only for the message: the loop runs once per output.
    const std::string name = "times[" + std::to_string(i) + "]";
    if (!detail::isfinite(t)) throw_invalid(who, "non-finite ", name.c_str(), t);
    if (t < t0) {
      throw invalid_argument(
          prefixed(who, describe(name.c_str(), t) + " is before " + describe("t0", t0)));
    }
    throw invalid_argument(
        prefixed(who, "times are not strictly increasing at " + describe(name.c_str(), t)));
  }
}

}  // namespace rcubic::detail
