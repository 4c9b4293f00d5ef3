#pragma once
/// @file error.hpp
/// The exception hierarchy of rcubic (see docs/architecture.md, "Error policy").
///
/// Every check that can throw is active in every build type: rcubic never relies on `assert`
/// for input validation. All types derive from `rcubic::error`, itself a `std::runtime_error`,
/// so `catch (const rcubic::error&)` catches everything the library throws on purpose.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "math/cmath.hpp"

namespace rcubic {

/// Base class of every exception rcubic throws on purpose.
class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument is malformed: non-finite, out of its documented range, or inconsistent
/// with the other arguments. The message names the argument and its value.
class invalid_argument : public error {
 public:
  using error::error;
};

/// A matrix or quaternion that should represent a rotation does not (not orthonormal,
/// determinant -1, or not of unit norm beyond the documented tolerance).
class not_a_rotation : public invalid_argument {
 public:
  using invalid_argument::invalid_argument;
};

/// The input is well formed but the requested quantity does not exist for it, for example
/// `d = |D| = 0` in Theorem 2, or `B = 0` where Theorem 4 divides by beta.
class degenerate_input : public error {
 public:
  using error::error;
};

/// The frame S(X1, X2) of Definition 3 is undefined because X1 and X2 are (numerically)
/// linearly dependent.
class undefined_frame : public error {
 public:
  using error::error;
};

/// SUNDIALS CVODE reported a failure. Carries the CVODE flag, its name, and the time reached.
class solver_error : public error {
 public:
  solver_error(int flag, std::string flag_name, double t_reached, const std::string& detail)
      : error(make_message(flag_name, t_reached, detail)),
        flag_(flag),
        flag_name_(std::move(flag_name)),
        t_reached_(t_reached) {}

  /// The CVODE return flag, e.g. -1 for CV_TOO_MUCH_WORK.
  [[nodiscard]] int flag() const noexcept { return flag_; }
  /// The symbolic name of the flag, e.g. "CV_TOO_MUCH_WORK".
  [[nodiscard]] const std::string& flag_name() const noexcept { return flag_name_; }
  /// The last time the integrator reached successfully.
  [[nodiscard]] double t_reached() const noexcept { return t_reached_; }

 private:
  static std::string make_message(const std::string& name, double t, const std::string& detail) {
    std::ostringstream os;
    os.precision(17);
    os << "CVODE failed with " << name << " at t = " << t;
    if (!detail.empty()) os << ": " << detail;
    return os.str();
  }

  int flag_;
  std::string flag_name_;
  double t_reached_;
};

/// Why the geometric integrator (rcubic/geometric.hpp) stopped short of an output time.
enum class IntegrationFailure {
  non_finite_state,     ///< V, V', V'' or x became inf or NaN (data too large for the scalar)
  too_many_steps,       ///< more than `max_steps` steps between two consecutive output times
  step_size_underflow,  ///< the adaptive step fell below 16 eps |t|: tolerance unattainable
};

/// The geometric integrator failed. Carries the reason and the last time reached.
class integration_error : public error {
 public:
  integration_error(IntegrationFailure failure, double t_reached, const std::string& detail)
      : error(make_message(failure, t_reached, detail)), failure_(failure), t_reached_(t_reached) {}

  [[nodiscard]] IntegrationFailure failure() const noexcept { return failure_; }
  /// The last time the integrator reached with a finite state.
  [[nodiscard]] double t_reached() const noexcept { return t_reached_; }

  static const char* failure_name(IntegrationFailure f) noexcept {
    switch (f) {
      case IntegrationFailure::non_finite_state:
        return "non-finite state";
      case IntegrationFailure::too_many_steps:
        return "too many steps";
      case IntegrationFailure::step_size_underflow:
        return "step size underflow";
    }
    return "unknown failure";
  }

 private:
  static std::string make_message(IntegrationFailure f, double t, const std::string& detail) {
    std::ostringstream os;
    os.precision(17);
    os << "geometric integrator failed (" << failure_name(f) << ") at t = " << t;
    if (!detail.empty()) os << ": " << detail;
    return os.str();
  }

  IntegrationFailure failure_;
  double t_reached_;
};

/// An iterative method (the Newton iteration of a spline or Hermite segment) stopped without
/// reaching its tolerance. Carries the iterations taken and the best residual reached; no
/// partial result is returned.
class convergence_error : public error {
 public:
  convergence_error(const std::string& what, int iterations, double residual)
      : error(what), iterations_(iterations), residual_(residual) {}

  /// Newton iterations taken before giving up.
  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  /// The smallest residual reached (max-norm of the scaled residual, see spline.hpp).
  [[nodiscard]] double residual() const noexcept { return residual_; }

 private:
  int iterations_;
  double residual_;
};

namespace detail {

/// Formats "name = value" with full precision, for error messages.
template <class S>
std::string describe(const char* name, S value) {
  std::ostringstream os;
  os.precision(17);
  os << name << " = " << static_cast<long double>(value);
  return os.str();
}

template <class S>
[[noreturn]] void throw_non_finite(const char* name, S value) {
  throw invalid_argument(std::string("non-finite argument: ") + describe(name, value));
}

/// Throws rcubic::invalid_argument naming `name` unless `value` is finite. Usable in constant
/// expressions (the throwing path is never reached there).
template <class S>
constexpr void require_finite(const char* name, S value) {
  if (!detail::isfinite(value)) throw_non_finite(name, value);
}

}  // namespace detail
}  // namespace rcubic
