#pragma once
/// @file knot_times.hpp
/// The exact gradient of J = int |V'|^2 dt with respect to the interior knot times, and
/// `optimise_times`, which keeps t_0 and t_n and minimises J over t_1..t_{n-1}.
///
/// Gradient (derived in docs/architecture.md, "Planning"): on segment k the quantity
///   H_k = 2 <V, C_k> - |V'|^2,   C_k = V'' - V' x V (eq. 2),
/// is constant (twice `LieQuadratic::energy_invariant`), and for a critical spline
///   dJ/dt_i = H_{i-1} - H_i = 2 <C_{i-1} - C_i, V(t_i)> = 2 <V''(t_i^-) - V''(t_i^+), V(t_i)>,
/// the jump of this Hamiltonian-like quantity at knot i, as for Euclidean cubic splines
/// (where V = x', C = x''' and H = 2 x'.x''' - |x''|^2).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "detail/rebuild.hpp"

namespace rcubic {

/// dJ/dt_i for the interior knots i = 1..n-1 (entry i-1), from the knot data: the jump
/// 2 <C_{i-1} - C_i, V(t_i)> (file comment). Empty for one segment.
template <class Spline>
std::vector<double> energy_gradient(const Spline& spline) {
  const std::size_t n = spline.segments();
  std::vector<double> g;
  if (n < 2) return g;
  g.reserve(n - 1);
  auto prev = spline.segment_data(0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto next = spline.segment_data(i);
    g.push_back(2 * dot(prev.C() - next.C(), next.V0()));
    prev = next;
  }
  return g;
}

/// max_i |dJ/dt_i| / max_k |H_k|: the gradient relative to the quantities whose jumps it
/// is (scale-free; 0 for one segment or a spline at rest).
template <class Spline>
double relative_energy_gradient(const Spline& spline) {
  double H = 0;
  for (std::size_t k = 0; k < spline.segments(); ++k)
    H = std::max(H, std::abs(2 * spline.segment_data(k).energy_invariant()));
  double g = 0;
  for (double v : energy_gradient(spline))
    g = std::max(g, std::abs(v));
  return H > 0 ? g / H : 0.0;
}

struct TimeOptimisationOptions {
  /// Stop when relative_energy_gradient <= this.
  double gradient_tolerance = 1e-9;
  /// Quasi-Newton iterations allowed, >= 1.
  int max_iterations = 200;
  /// Options of every spline solve (tight: the gradient is only as accurate as the solve).
  SplineOptions spline{1e-12, 50};
};

template <class Spline>
struct TimeOptimisation {
  Spline spline;                 ///< the spline at the optimised times
  double energy_before = 0;      ///< J of the given spline
  double energy_after = 0;       ///< J of the result
  std::vector<double> gradient;  ///< dJ/dt_i of the result, i = 1..n-1
  double relative_gradient = 0;  ///< relative_energy_gradient of the result
  int iterations = 0;            ///< quasi-Newton iterations taken
  bool converged = false;        ///< relative_gradient <= gradient_tolerance
};

/// Keeps t_0, t_n, the keyframes and the end conditions (the spline's own; `given_ends`, if
/// given, must be those), and moves t_1..t_{n-1} to minimise J.
///
/// BFGS on the interior times with the exact gradient (energy_gradient). The first step
/// moves knots by at most a tenth of the shortest interval; every step is cut so that no
/// interval shrinks below half its length; the line search halves the step until J
/// decreases (Armijo, c = 1e-4), or, once J's decrease is below what the solves resolve
/// (1e-12 relative), until the gradient's max-norm decreases. Stops when the relative
/// gradient is <= `gradient_tolerance` (converged), when 30 halvings find no acceptable step
/// twice in a row (the second time after restarting from a multiple of I), or after
/// `max_iterations`; `converged` says which. Each trial is a solve warm-started from the current
/// iterate rescaled to the trial's intervals. J has an interior minimum: it grows without bound as
/// an interval shrinks to 0.
/// @throws rcubic::invalid_argument for bad options or `given_ends` that do not match the spline;
///         what the spline's constructor throws for the given spline's own times.
template <class Spline>
TimeOptimisation<Spline> optimise_times(const Spline& spline,
                                        const std::optional<SplineEnds>& given_ends = std::nullopt,
                                        const TimeOptimisationOptions& options = {}) {
  constexpr const char* who = "optimise_times";
  if (!(options.gradient_tolerance > 0) || options.max_iterations < 1) {
    throw invalid_argument(std::string(who) +
                           ": TimeOptimisationOptions needs gradient_tolerance > 0 and "
                           "max_iterations >= 1");
  }
  const SplineEnds ends = detail::resolve_ends(who, spline, given_ends);
  const std::size_t n = spline.segments();
  std::vector<double> t = detail::knot_times(spline);
  Spline cur = detail::rebuild(spline, t, ends, options.spline);
  const double J0 = spline.energy();
  auto finish = [&](Spline&& s, int it) {
    const double rel = relative_energy_gradient(s);
    std::vector<double> g = energy_gradient(s);
    const double J = s.energy();
    return TimeOptimisation<Spline>{
        std::move(s), J0, J, std::move(g), rel, it, rel <= options.gradient_tolerance};
  };
  if (n < 2) return finish(std::move(cur), 0);

  const std::size_t m = n - 1;  // unknowns t_1..t_{n-1}
  auto max_abs = [](const std::vector<double>& v) {
    double r = 0;
    for (double x : v)
      r = std::max(r, std::abs(x));
    return r;
  };
  std::vector<double> g = energy_gradient(cur);
  double J = cur.energy();
  // Inverse Hessian approximation, dense m x m (row-major); starts as a multiple of I chosen
  // at the first step.
  std::vector<double> Hinv(m * m, 0.0);
  bool have_H = false;
  int it = 0;
  int failures = 0;
  for (; it < options.max_iterations; ++it) {
    if (relative_energy_gradient(cur) <= options.gradient_tolerance) break;
    double hmin = t[1] - t[0];
    for (std::size_t k = 0; k < n; ++k)
      hmin = std::max(0.0, std::min(hmin, t[k + 1] - t[k]));
    if (!have_H) {
      const double scale = 0.1 * hmin / std::max(max_abs(g), 1e-300);
      std::fill(Hinv.begin(), Hinv.end(), 0.0);
      for (std::size_t i = 0; i < m; ++i)
        Hinv[i * m + i] = scale;
      have_H = true;
    }
    std::vector<double> d(m, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t j = 0; j < m; ++j)
        d[i] -= Hinv[i * m + j] * g[j];
    }
    double slope = 0;
    for (std::size_t i = 0; i < m; ++i)
      slope += g[i] * d[i];
    if (!(slope < 0)) {  // lost positive definiteness: restart from a multiple of I
      have_H = false;
      continue;
    }
    // Largest step keeping every interval >= half its length (d of t_0 and t_n is 0).
    double alpha = 1;
    for (std::size_t k = 0; k < n; ++k) {
      const double dk = k == 0 ? 0 : d[k - 1], dk1 = k + 1 == n ? 0 : d[k];
      const double shrink = dk - dk1;  // interval k changes by -alpha * shrink
      if (shrink > 0) alpha = std::min(alpha, 0.5 * (t[k + 1] - t[k]) / shrink);
    }
    bool accepted = false;
    for (int ls = 0; ls < 30 && !accepted; ++ls, alpha /= 2) {
      std::vector<double> tn = t;
      for (std::size_t i = 0; i < m; ++i)
        tn[i + 1] = t[i + 1] + alpha * d[i];
      std::optional<Spline> trial;
      try {
        trial.emplace(detail::rebuild(spline, tn, ends, options.spline, &cur));
      } catch (const rcubic::error&) {
        continue;
      }
      const double Jn = trial->energy();
      std::vector<double> gn = energy_gradient(*trial);
      const bool armijo = Jn <= J + 1e-4 * alpha * slope;
      const bool noise = Jn <= J + 1e-12 * std::abs(J) && max_abs(gn) < max_abs(g);
      if (!(armijo || noise)) continue;
      // BFGS update with s = tn - t, y = gn - g.
      std::vector<double> s(m), y(m);
      double sy = 0, yy = 0;
      for (std::size_t i = 0; i < m; ++i) {
        s[i] = tn[i + 1] - t[i + 1];
        y[i] = gn[i] - g[i];
        sy += s[i] * y[i];
        yy += y[i] * y[i];
      }
      if (sy > 1e-300) {
        if (it == 0 || !have_H) {
          std::fill(Hinv.begin(), Hinv.end(), 0.0);
          for (std::size_t i = 0; i < m; ++i)
            Hinv[i * m + i] = sy / yy;
        }
        std::vector<double> Hy(m, 0.0);
        for (std::size_t i = 0; i < m; ++i) {
          for (std::size_t j = 0; j < m; ++j)
            Hy[i] += Hinv[i * m + j] * y[j];
        }
        double yHy = 0;
        for (std::size_t i = 0; i < m; ++i)
          yHy += y[i] * Hy[i];
        const double rho = 1 / sy;
        // H <- H - rho (Hy s' + s y'H) + (rho^2 y'Hy + rho) s s'
        for (std::size_t i = 0; i < m; ++i) {
          for (std::size_t j = 0; j < m; ++j) {
            Hinv[i * m + j] +=
                -rho * (Hy[i] * s[j] + s[i] * Hy[j]) + (rho * rho * yHy + rho) * s[i] * s[j];
          }
        }
      }
      t = std::move(tn);
      cur = std::move(*trial);
      J = Jn;
      g = std::move(gn);
      accepted = true;
    }
    if (!accepted) {
      if (++failures >= 2) break;  // even a restart from a multiple of I did not help
      have_H = false;
    } else {
      failures = 0;
    }
  }
  return finish(std::move(cur), it);
}

}  // namespace rcubic
