#pragma once
/// @file error.hpp
/// The exception hierarchy of rcubic (see docs/architecture.md, "Error policy"), and
/// `detail::describe`, the one formatter of numbers in error messages (17 significant digits,
/// so that a tolerance of 1e-9 does not read "0.000000" as with std::to_string).
///
/// Layer 0: includes nothing of rcubic. The checks that throw these types are in
/// rcubic/validate.hpp.
///
/// Every check that can throw is active in every build type: rcubic never relies on `assert`
/// for input validation. All types derive from `rcubic::error`, itself a `std::runtime_error`,
/// so `catch (const rcubic::error&)` catches everything the library throws on purpose.

#include <cstddef>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace rcubic {

namespace detail {

/// `value` with 17 significant digits, for error messages: the one number formatter. Integers
/// print as integers.
template <class S>
std::string describe(S value) {
  std::ostringstream os;
  os.precision(17);
  if constexpr (std::is_integral_v<S>) {
    os << value;
  } else {
    os << static_cast<long double>(value);
  }
  return os.str();
}

/// "name = value" (describe(value)).
template <class S>
std::string describe(const char* name, S value) {
  return std::string(name) + " = " + describe(value);
}

}  // namespace detail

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
  static std::string make_message(const std::string& name, double t, const std::string& why) {
    return "CVODE failed with " + name + " at " + detail::describe("t", t) +
           (why.empty() ? "" : ": " + why);
  }

  int flag_;
  std::string flag_name_;
  double t_reached_;
};

/// Why the geometric integrator (rcubic/integrators/geometric.hpp) stopped short of an output
/// time.
enum class IntegrationFailure {
  non_finite_state,     ///< V, V', V'' or x became inf or NaN (data too large for the scalar)
  too_many_steps,       ///< the options' step limit between two consecutive output times was hit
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
  static std::string make_message(IntegrationFailure f, double t, const std::string& why) {
    return std::string("geometric integrator failed (") + failure_name(f) + ") at " +
           detail::describe("t", t) + (why.empty() ? "" : ": " + why);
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

/// Knot data (rcubic/spline/knot_data.hpp) that are not a spline: a segment integrated from
/// them misses the next keyframe, a continuity condition or an end condition by more than the
/// tolerance (in the solver's scaled residual), or cannot be integrated. Carries that segment
/// (the one with the largest residual) and the residual.
class knot_data_mismatch : public invalid_argument {
 public:
  knot_data_mismatch(const std::string& what, std::size_t segment, double residual)
      : invalid_argument(what), segment_(segment), residual_(residual) {}

  /// The segment whose conditions have the largest residual (or that cannot be integrated).
  [[nodiscard]] std::size_t segment() const noexcept { return segment_; }
  /// The max-norm of the scaled residual (infinity if a segment cannot be integrated).
  [[nodiscard]] double residual() const noexcept { return residual_; }

 private:
  std::size_t segment_;
  double residual_;
};

/// A problem of a batch fit (rcubic/spline/batch_fit.hpp) failed. Carries its index in the
/// batch and the exception it threw (`cause()`, for std::rethrow_exception); the message is
/// "<who>: problem <index>: " followed by that exception's.
class batch_error : public error {
 public:
  batch_error(const std::string& what, std::size_t index, std::exception_ptr cause)
      : error(what), index_(index), cause_(std::move(cause)) {}

  /// The index of the failed problem (the lowest failed one).
  [[nodiscard]] std::size_t index() const noexcept { return index_; }
  /// What its fit threw.
  [[nodiscard]] const std::exception_ptr& cause() const noexcept { return cause_; }

 private:
  std::size_t index_;
  std::exception_ptr cause_;
};

}  // namespace rcubic
