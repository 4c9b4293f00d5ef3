#pragma once
/// @file integrators/geometric.hpp
/// Numerical Riemannian cubics without SUNDIALS: a geometric (Lie-group) integrator for the
/// Lie quadratic V''' = V'' x V (eq. 3) together with x' = x hat(V) (left trivialisation).
///
/// Method: Runge-Kutta-Munthe-Kaas of order 4 (classical RK4 tableau, dexp^{-1} correction for
/// the SO(3) part; see integrators/detail/rkmk4.hpp). It was chosen over fourth-order Magnus with
/// Gauss points because V is not known in advance: it is itself the solution of eq. (3), and RK4's
/// stages produce V exactly at the nodes RKMK4 needs (0, h/2, h/2, h), whereas Magnus would need
/// V at the Gauss points c = 1/2 -+ sqrt(3)/6, i.e. a second integrator or an interpolant of
/// matching order for V. The vector part (V, V', V'') uses the same RK4 stages.
///
/// x is advanced only by right multiplication with rotations, x <- x exp(Omega), so it stays on
/// SO(3) to rounding and is never projected. The update is formed as x + x (exp(Omega) - I)
/// (SO3::exp_minus_identity): forming I + (small) and multiplying would commit the same
/// rounding error in nearly every step (Omega hardly changes from step to step), and the drift
/// ||x^T x - I||_F would grow linearly (about 2000 eps after 1e4 float steps); this way it grows
/// like a random walk, about 50 eps after 1e4 steps in every precision. Templated on the scalar
/// S (float, double, long double); the stepping loops allocate nothing.
///
/// Two drivers, both hitting every output time exactly (no interpolation):
///  - `solve_geometric_fixed`: a given number of steps per unit time;
///  - `solve_geometric_adaptive`: step-size control on an embedded third-order estimate.
/// Both are pure functions of their arguments: safe to call from several threads at once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../cubic_state.hpp"
#include "../error.hpp"
#include "../lie_quadratic.hpp"
#include "../so3.hpp"
#include "../validate.hpp"
#include "detail/rkmk4.hpp"

namespace rcubic {

struct GeometricStats {
  long steps = 0;           ///< accepted steps
  long rejected_steps = 0;  ///< steps rejected by the error test (adaptive driver only)
  long rhs_evals = 0;       ///< evaluations of f(V, V', V'') = (V', V'', V'' x V)
};

template <class S>
struct GeometricSolution {
  /// One per output time, in the same order; x is on SO(3) to rounding and never projected.
  std::vector<CubicState<S>> samples;
  GeometricStats stats;
  /// The adaptive driver's proposal for the step after the last output time (as
  /// GeometricAdaptiveOptions::initial_step it continues the integration where this one
  /// stopped); 0 from the fixed driver.
  S next_step = 0;
};

/// Options of `solve_geometric_fixed`.
template <class S>
struct GeometricFixedOptions {
  /// N > 0, finite. The interval between two consecutive output times (t0 before the first),
  /// of length L, is cut into ceil(N L) >= 1 equal steps: h <= 1/N (up to the rounding of the
  /// times), and every output time is the end of a step.
  S steps_per_unit = S(100);
  /// Most steps in one such interval, > 0 (checked for every interval before integrating).
  long max_steps_between_outputs = 10'000'000;
};

/// Options of `solve_geometric_adaptive`. The tolerances bound the estimated LOCAL error of
/// the steps (as in CVODE): a step is accepted when
///   |e_i| <= atol + rtol * max(|y_i(t)|, |y_i(t + h)|)  for each of the 9 components of
///            (V, V', V''), and
///   |e_Omega| <= atol + rtol                            for the rotation, where |e_Omega| is
///            the estimated error of the step's rotation angle in rad (x has entries of size
///            1, so rtol acts as a relative tolerance on it).
/// One kind of step is taken without the estimate: a step cut short to end at an output time,
/// at most half the controller's proposal h, and ending within h of the last step whose
/// estimate was accepted. The proposal is sized for an estimate of 0.9^4 of the tolerance
/// (0.9: the controller's safety factor); the local error is O(h^5), so the short step's is
/// predicted at most 2^-5 of that. Skipping it leaves h as proposed (its estimate could only
/// have lengthened h), and dense outputs, several per proposal, are not paid for with an
/// estimate each.
/// The global error is typically a small multiple of the tolerance over intervals of order 1
/// to 10 (tests/test_geometric.cpp measures it); tolerances near the rounding level of S
/// cannot be met globally.
template <class S>
struct GeometricAdaptiveOptions {
  /// Relative tolerance, finite and >= epsilon of S.
  S rtol = std::max(S(1e-10), S(1000) * std::numeric_limits<S>::epsilon());
  /// Absolute tolerance, finite and > 0.
  S atol = std::max(S(1e-14), std::numeric_limits<S>::epsilon());
  /// Most step attempts (accepted and rejected) between two consecutive output times, > 0.
  long max_attempts_between_outputs = 100000;
  /// First trial step, finite and >= 0; 0 chooses it from the data (Hairer, Norsett, Wanner,
  /// Solving ODEs I, sec. II.4). Raised to 32 eps max(|t0|, |t1|) if smaller.
  S initial_step = 0;
};

namespace detail {

template <class S>
bool isfinite(const Jet<S>& y) noexcept {
  return rcubic::isfinite(y.V) && rcubic::isfinite(y.dV) && rcubic::isfinite(y.ddV);
}

template <class S>
CubicState<S> make_geometric_sample(S t, const Jet<S>& y, const Mat3<S>& x) noexcept {
  return make_cubic_state(t, SO3<S>::from_orthonormal_unchecked(x), y.V, y.dV, y.ddV);
}

/// x <- x exp(omega), as x + x (exp(omega) - I) (see the file comment).
template <class S>
void rotate_right(Mat3<S>& x, const Vec3<S>& omega) noexcept {
  x += x * SO3<S>::exp_minus_identity(omega);
}

/// The number of equal steps for the interval [a, b] at `per_unit` steps per unit time:
/// ceil(per_unit (b - a)), at least 1, up to the rounding of the times. Grids like 0:0.1:25 put
/// an error of a few ulps of |b| into b - a, so 4 eps max(|a|, |b|) + 16 eps (b - a) is taken
/// off first; otherwise an interval meant to be 1/N long would get two steps.
template <class S>
long fixed_step_count(S a, S b, S per_unit, long max_steps) {
  constexpr S eps = std::numeric_limits<S>::epsilon();
  const S length = b - a;
  const S raw = length * per_unit;
  // 2^62 keeps the conversion to long defined whatever max_steps is.
  if (!(raw <= std::min(static_cast<S>(max_steps), S(4.6e18)))) {
    throw integration_error(
        IntegrationFailure::too_many_steps, static_cast<double>(a),
        describe("interval length", length) + " needs " + describe("steps", raw) + " > " +
            describe("GeometricFixedOptions::max_steps_between_outputs", max_steps));
  }
  const S slack =
      per_unit * (S(4) * eps * std::max(detail::abs(a), detail::abs(b)) + S(16) * eps * length);
  const S n = std::ceil(raw - slack);
  return n < S(1) ? 1L : static_cast<long>(n);
}

/// The scaled max-norm of the embedded error estimate (see GeometricAdaptiveOptions); NaN if
/// any part of the estimate is NaN.
template <class S>
S scaled_error(const Jet<S>& y0, const Rkmk4Step<S>& st, S rtol, S atol) noexcept {
  S err = norm(st.omega_err) / (atol + rtol);
  bool nan = err != err;
  // Branch-free maxima, the NaN test once at the end: this runs once per step.
  const auto worst = [&](const Vec3<S>& from, const Vec3<S>& to, const Vec3<S>& e) {
    for (std::size_t i = 0; i < 3; ++i) {
      const S a = detail::abs(from[i]), b = detail::abs(to[i]);
      const S ei = detail::abs(e[i]) / (atol + rtol * (a > b ? a : b));
      nan |= ei != ei;
      err = ei > err ? ei : err;
    }
  };
  worst(y0.V, st.y.V, st.y_error.V);
  worst(y0.dV, st.y.dV, st.y_error.dV);
  worst(y0.ddV, st.y.ddV, st.y_error.ddV);
  return nan ? std::numeric_limits<S>::quiet_NaN() : err;
}

/// A first trial step from the data (Hairer, Norsett, Wanner I, sec. II.4), with max-norms so
/// that no square can overflow. The rotation counts as a component of size 1 moving at |V|.
template <class S>
S initial_step(const Jet<S>& y0, const Jet<S>& f0, S rtol, S atol) noexcept {
  const S rot_scale = atol + rtol;
  const auto scaled = [rtol, atol](const Jet<S>& v, const Jet<S>& ref) {
    S m = 0;
    for (const auto& [a, r] :
         {std::pair{&v.V, &ref.V}, std::pair{&v.dV, &ref.dV}, std::pair{&v.ddV, &ref.ddV}}) {
      for (std::size_t i = 0; i < 3; ++i) {
        const S s = detail::abs((*a)[i]) / (atol + rtol * detail::abs((*r)[i]));
        if (s > m) m = s;
      }
    }
    return m;
  };
  const S d0 = std::max(scaled(y0, y0), S(1) / rot_scale);
  const S d1 = std::max(scaled(f0, y0), norm(y0.V) / rot_scale);
  const S h0 = (d0 < S(1e-5) || d1 < S(1e-5)) ? S(1e-6) : S(0.01) * d0 / d1;
  const Jet<S> f1 = cubic_rhs(axpy(y0, h0, f0));
  const Jet<S> df{f1.V - f0.V, f1.dV - f0.dV, f1.ddV - f0.ddV};
  // |x''| = |x (hat(V)^2 + hat(V'))| <= |V|^2 + |V'|.
  const S d2 = std::max(scaled(df, y0) / h0, (squared_norm(y0.V) + norm(y0.dV)) / rot_scale);
  const S dmax = std::max(d1, d2);
  const S h1 =
      dmax <= S(1e-15) ? std::max(S(1e-6), h0 * S(1e-3)) : std::pow(S(0.01) / dmax, S(1) / S(5));
  return std::min(S(100) * h0, h1);
}

/// Hairer's controller for an embedded pair of orders 4(3): the next step is the last one times
/// kStepSafety err^(-1/4), clamped to [0.2, limit] (limit kStepGrowLimit, or 1 right after a
/// rejection).
template <class S>
inline constexpr S kStepSafety = S(0.9);
template <class S>
inline constexpr S kStepGrowLimit = S(5);
template <class S>
S step_factor(S err, S limit) noexcept {
  const S shrink_limit = S(0.2);
  // At or below (safety / limit)^4 the factor is limit, without the pow: the common case of a
  // step shortened to land on a close output time.
  const S q = (limit / kStepSafety<S>)*(limit / kStepSafety<S>);
  if (!(err > S(0)) || err * q * q <= S(1)) return limit;
  // err^(-1/4) by two square roots rather than pow: this runs once per step.
  return std::min(limit, std::max(shrink_limit, kStepSafety<S> / std::sqrt(std::sqrt(err))));
}

/// The step the controller of `solve_geometric_adaptive` would settle on at y: initial_step's
/// guess, corrected by a trial step's error estimate (two RKMK4 steps of work) and again for as
/// long as the correction is the controller's whole growth limit, up to kEstimateTrials trials:
/// one trial can leave the guess short by that limit, and the hybrid's cost rule prices
/// integration with this step.
template <class S>
S estimated_step(const Jet<S>& y, S rtol, S atol) noexcept {
  constexpr int kEstimateTrials = 4;
  const Jet<S> k1 = cubic_rhs(y);
  S h = initial_step(y, k1, rtol, atol);
  for (int trial = 0; trial < kEstimateTrials; ++trial) {
    const S err = scaled_error(y, rkmk4_step<true>(y, k1, h), rtol, atol);
    if (!isfinite(err)) break;
    const S factor = step_factor(err, kStepGrowLimit<S>);
    h *= factor;
    if (factor < kStepGrowLimit<S>) break;
  }
  return h;
}

[[noreturn]] inline void throw_non_finite_state(double t) {
  throw integration_error(IntegrationFailure::non_finite_state, t,
                          "V, V', V'' or x is no longer finite (data too large for the scalar "
                          "type?)");
}

}  // namespace detail

/// Integrates from (t0 = lq.t0(), x0) with a fixed number of RKMK4 steps per unit time and
/// returns V, V', V'', V''' and x at every time in `times` (finite, >= t0, strictly
/// increasing; a time equal to t0 returns the initial data). Four evaluations of eq. (3) per
/// step; global error O(h^4).
/// @throws rcubic::invalid_argument for bad `times` or options (the message names them).
/// @throws rcubic::integration_error with `too_many_steps` (before integrating) if an interval
///         needs more than `options.max_steps_between_outputs` steps, or `non_finite_state`
///         if the solution overflows.
template <class S>
GeometricSolution<S> solve_geometric_fixed(
    const LieQuadratic<S>& lq, const SO3<S>& x0, std::type_identity_t<std::span<const S>> times,
    const GeometricFixedOptions<std::type_identity_t<S>>& options = {}) {
  const char* who = "solve_geometric_fixed";
  detail::require_positive(who, "GeometricFixedOptions::steps_per_unit (must be finite and > 0)",
                           options.steps_per_unit);
  detail::require_positive_count(who,
                                 "GeometricFixedOptions::max_steps_between_outputs (must be > 0)",
                                 options.max_steps_between_outputs);
  detail::validate_output_times(who, lq.t0(), times);
  const long max_steps = options.max_steps_between_outputs;
  S from = lq.t0();
  for (const S tout : times) {  // every step count is checked before any work is done
    if (tout > from) {
      (void)detail::fixed_step_count(from, tout, options.steps_per_unit, max_steps);
    }
    from = tout;
  }

  GeometricSolution<S> out;
  out.samples.reserve(times.size());
  detail::Jet<S> y{lq.V0(), lq.dV0(), lq.ddV0()};
  Mat3<S> x = x0.matrix();
  S t = lq.t0();
  for (const S tout : times) {
    if (tout > t) {
      const long m = detail::fixed_step_count(t, tout, options.steps_per_unit, max_steps);
      const S start = t;
      const S h_nominal = (tout - start) / static_cast<S>(m);
      for (long j = 1; j <= m; ++j) {
        const S t_next = j == m ? tout : start + static_cast<S>(j) * h_nominal;
        const auto st = detail::rkmk4_step<false>(y, detail::cubic_rhs(y), t_next - t);
        if (!detail::isfinite(st.y) || !isfinite(st.omega)) {
          detail::throw_non_finite_state(static_cast<double>(t));
        }
        y = st.y;
        detail::rotate_right(x, st.omega);
        t = t_next;
      }
      out.stats.steps += m;
      out.stats.rhs_evals += 4 * m;
    }
    // V''' = V'' x V enters every sample (also that of an output time equal to t0, where no
    // step was taken), and can overflow where V, V', V'' did not (fuzz findings).
    out.samples.push_back(detail::make_geometric_sample(tout, y, x));
    if (!isfinite(out.samples.back().dddV)) detail::throw_non_finite_state(static_cast<double>(t));
  }
  return out;
}

/// Integrates like `solve_geometric_fixed`, but chooses each step from the embedded error
/// estimate so that the local error meets `options.rtol` and `options.atol` (see
/// GeometricAdaptiveOptions for their exact meaning, and for the short steps that skip the
/// estimate). Steps are shortened to end exactly at every output time. Four evaluations of
/// eq. (3) per attempted step (the last stage is reused).
/// @throws rcubic::invalid_argument for bad `times` or options (the message names them).
/// @throws rcubic::integration_error with `too_many_steps` (more than
///         `options.max_attempts_between_outputs` attempts between two output times),
///         `step_size_underflow` (the step the tolerance
///         needs is below 16 eps |t|), or `non_finite_state`; `t_reached()` is the last time
///         reached.
template <class S>
GeometricSolution<S> solve_geometric_adaptive(
    const LieQuadratic<S>& lq, const SO3<S>& x0, std::type_identity_t<std::span<const S>> times,
    const GeometricAdaptiveOptions<std::type_identity_t<S>>& options = {}) {
  const char* who = "solve_geometric_adaptive";
  constexpr S eps = std::numeric_limits<S>::epsilon();
  detail::require_at_least(
      who, "GeometricAdaptiveOptions::rtol (must be finite and >= epsilon of the scalar type)",
      options.rtol, eps);
  detail::require_positive(who, "GeometricAdaptiveOptions::atol (must be finite and > 0)",
                           options.atol);
  detail::require_positive_count(
      who, "GeometricAdaptiveOptions::max_attempts_between_outputs (must be > 0)",
      options.max_attempts_between_outputs);
  detail::require_nonnegative(who,
                              "GeometricAdaptiveOptions::initial_step (must be finite and >= 0)",
                              options.initial_step);
  detail::validate_output_times(who, lq.t0(), times);

  const S grow_limit = detail::kStepGrowLimit<S>;
  const auto factor = detail::step_factor<S>;

  GeometricSolution<S> out;
  out.samples.reserve(times.size());
  detail::Jet<S> y{lq.V0(), lq.dV0(), lq.ddV0()};
  Mat3<S> x = x0.matrix();
  S t = lq.t0();
  detail::Jet<S> k1 = detail::cubic_rhs(y);
  out.stats.rhs_evals = 1;
  if (!detail::isfinite(k1)) detail::throw_non_finite_state(static_cast<double>(t));
  // Below this a step no longer moves t by many ulps (and t + h would misstate the step).
  const auto min_step = [&](S tout) {
    return S(16) * eps * std::max(detail::abs(t), detail::abs(tout));
  };
  S h = options.initial_step;
  bool first = true, rejected_last = false;
  bool estimated = false;  // an accepted step with its error estimate, ending at t_estimated
  S t_estimated = t;

  for (const S tout : times) {
    long attempts = 0;
    while (t < tout) {
      if (first) {
        if (h == S(0)) {
          h = detail::initial_step(y, k1, options.rtol, options.atol);
          out.stats.rhs_evals += 1;
        }
        h = std::max(h, S(2) * min_step(tout));
        first = false;
      }
      if (++attempts > options.max_attempts_between_outputs) {
        throw integration_error(
            IntegrationFailure::too_many_steps, static_cast<double>(t),
            detail::describe("GeometricAdaptiveOptions::max_attempts_between_outputs",
                             options.max_attempts_between_outputs) +
                " attempts before " + detail::describe("t", tout));
      }
      // Shorten the step to land on tout; split a remainder shorter than two steps in two
      // halves rather than leave a sliver. hs is the step the time grid really takes.
      const S remaining = tout - t;
      const bool lands = h >= remaining;
      const S t_new = lands ? tout : t + (S(2) * h > remaining ? remaining / S(2) : h);
      const S hs = t_new - t;

      if (lands && estimated && S(2) * hs <= h && t_new - t_estimated <= h) {
        // Cut short by tout to at most half the proposal, within one proposal of the last
        // accepted estimate: taken without the estimate (see GeometricAdaptiveOptions).
        const auto st = detail::rkmk4_step<false>(y, k1, hs);
        const detail::Jet<S> f_end = detail::cubic_rhs(st.y);
        out.stats.rhs_evals += 4;
        if (!detail::isfinite(st.y) || !isfinite(st.omega) || !detail::isfinite(f_end)) {
          detail::throw_non_finite_state(static_cast<double>(t));
        }
        y = st.y;
        k1 = f_end;
        detail::rotate_right(x, st.omega);
        t = t_new;
        ++out.stats.steps;
        continue;
      }
      const auto st = detail::rkmk4_step<true>(y, k1, hs);
      out.stats.rhs_evals += 4;
      const S err = detail::scaled_error(y, st, options.rtol, options.atol);
      if (!detail::isfinite(st.y) || !isfinite(st.omega) || !detail::isfinite(st.f_end) ||
          !detail::isfinite(err)) {
        detail::throw_non_finite_state(static_cast<double>(t));
      }
      if (err <= S(1)) {
        y = st.y;
        k1 = st.f_end;
        detail::rotate_right(x, st.omega);
        t = t_new;
        t_estimated = t;
        estimated = true;
        ++out.stats.steps;
        // A step shortened for an output time says nothing against the longer proposal.
        h = std::max(hs * factor(err, rejected_last ? S(1) : grow_limit), hs < h ? h : S(0));
        rejected_last = false;
      } else {
        ++out.stats.rejected_steps;
        h = hs * factor(err, S(1));
        rejected_last = true;
        if (!(h > min_step(tout))) {
          throw integration_error(IntegrationFailure::step_size_underflow, static_cast<double>(t),
                                  detail::describe("step", h) + " needed for " +
                                      detail::describe("rtol", options.rtol) + ", " +
                                      detail::describe("atol", options.atol));
        }
      }
    }
    out.samples.push_back(detail::make_geometric_sample(tout, y, x));
  }
  out.next_step = h;
  return out;
}

}  // namespace rcubic

// rcubic::precompiled: this area's instantiations for double, declared extern.
#if defined(RCUBIC_PRECOMPILED)
#define RCUBIC_PRECOMPILE_GEOMETRIC
#include "../precompiled/instantiations.hpp"
#endif
