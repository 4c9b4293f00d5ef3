#pragma once
/// @file knot_time_search.hpp
/// `minimise_over_knot_times`: a quasi-Newton minimiser of an energy J(t_0..t_n) over the
/// interior knot times with t_0 and t_n fixed, generic over the objective (the attitude
/// spline's J in knot_times.hpp; any sum of such energies, e.g. J_att + J_pos / rho^2 for a
/// pose, through the same interface).
///
/// Variables. The intervals are h_k = T e^{z_k} / sum_j e^{z_j}, T = t_n - t_0 (a softmax of
/// z in R^n): every z gives increasing times with the total kept, and J, which grows like
/// h_k^-3 as an interval shrinks, is near quadratic in log h_k, with comparable curvature in
/// every coordinate. J(z + c 1) = J(z), so the z-gradient sums to zero; from dJ/dt_i,
///   dJ/dh_k = sum_{i > k} dJ/dt_i,   dJ/dz_k = h_k (dJ/dh_k - sum_j (h_j / T) dJ/dh_j).
/// Curvature. The first model is the Hessian in t from forward differences of the exact
/// gradient, banded (kKnotTimeHessianHalfWidth: 2 b + 1 evaluations, each warm-started next to
/// the current point, whatever n), taken to z by the chain rule (detail::softmax_hessian) and
/// shifted to positive definite; BFGS updates it after every accepted step. It is rebuilt
/// after an accepted step that does not halve the relative gradient (far from the minimum,
/// where J changes by factors and so does its curvature), and when a line search fails or the
/// direction is not a descent. Near the minimum the steps are Newton steps on a
/// BFGS-corrected difference Hessian and converge superlinearly without further rebuilds.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../error.hpp"

namespace rcubic {

/// What an objective returns at one set of knot times, in the scalar type S of the times.
template <class Point, class S = double>
struct KnotTimeValue {
  Point point;              ///< whatever the objective computed there (e.g. the spline)
  S energy = 0;             ///< J
  std::vector<S> gradient;  ///< dJ/dt_i for the interior knots i = 1..n-1 (entry i-1)
  /// > 0: the relative gradient is max_i |dJ/dt_i| / gradient_scale (for a spline, max_k |H_k|,
  /// the quantities whose jumps the gradient is; a sum of energies takes the largest of theirs,
  /// each weighted as in the sum).
  S gradient_scale = 1;
};

/// When `minimise_over_knot_times` stops.
struct KnotTimeStopping {
  double gradient_tolerance = 1e-9;  ///< converged when the relative gradient is <= this (> 0)
  int max_iterations = 100;          ///< quasi-Newton iterations allowed (>= 1)
};

template <class Point, class S = double>
struct KnotTimeMinimum {
  KnotTimeValue<Point, S> value;  ///< the objective at the last accepted times
  std::vector<S> times;           ///< those times t_0..t_n (t_0, t_n as given)
  S relative_gradient = 0;        ///< max_i |dJ/dt_i| / gradient_scale there
  int iterations = 0;             ///< quasi-Newton iterations taken
  int evaluations = 0;            ///< objective calls (line-search trials and Hessian columns)
  bool converged = false;         ///< relative_gradient <= gradient_tolerance
};

/// Half-width b of the band of the Hessian in t that minimise_over_knot_times measures: a knot
/// time's effect on the gradient decays geometrically along the spline (by 2 - sqrt 3 = 0.27 a
/// knot for Euclidean cubic splines on even knots), so entries b + 1 = 5 knots away are about
/// 0.27^5 = 1.4e-3 of the diagonal's, and 2 b + 1 = 9 evaluations give the whole band. With at most
/// 3 (2 b + 1) interior knots every column is measured on its own.
inline constexpr std::size_t kKnotTimeHessianHalfWidth = 4;

namespace detail {

template <class S>
S relative_gradient_of(const std::vector<S>& g, S scale) {
  S r = 0;
  for (S v : g)
    r = std::max(r, std::abs(v));
  return scale > 0 ? r / scale : S(0);
}

/// Knot times from the softmax variables z (see the file comment), t_0 and t_n exact.
template <class S>
std::vector<S> times_of(const std::vector<S>& z, S t0, S tn) {
  const S zmax = *std::max_element(z.begin(), z.end());
  std::vector<S> w(z.size());
  S sum = 0;
  for (std::size_t k = 0; k < z.size(); ++k)
    sum += w[k] = std::exp(z[k] - zmax);
  std::vector<S> t(z.size() + 1);
  t[0] = t0;
  S acc = 0;
  for (std::size_t k = 0; k + 1 < z.size(); ++k) {
    acc += w[k];
    t[k + 1] = t0 + (tn - t0) * (acc / sum);
  }
  t.back() = tn;
  return t;
}

/// dJ/dz from dJ/dt_i at times t (the file comment).
template <class S>
std::vector<S> softmax_gradient(const std::vector<S>& gt, const std::vector<S>& t) {
  const std::size_t n = t.size() - 1;
  const S T = t.back() - t.front();
  std::vector<S> gh(n, S(0));  // dJ/dh_k = sum_{i > k} dJ/dt_i
  for (std::size_t k = n - 1; k-- > 0;)
    gh[k] = gh[k + 1] + gt[k];
  S mean = 0;
  for (std::size_t k = 0; k < n; ++k)
    mean += (t[k + 1] - t[k]) / T * gh[k];
  std::vector<S> gz(n);
  for (std::size_t k = 0; k < n; ++k)
    gz[k] = (t[k + 1] - t[k]) * (gh[k] - mean);
  return gz;
}

/// The Hessian in z (the file comment) from the Hessian `Ht` in the interior times
/// ((n-1) x (n-1), row-major, symmetrised here) and the gradient `gt` there, by the chain rule
/// through h = T p(z), p the softmax, and t_i = t_0 + sum_{k<i} h_k:
///   d2J/dz2 = A H_h A + T [diag(q - s p) - q p^T - p q^T + 2 s p p^T],
/// A = T (diag(p) - p p^T), H_h[k][l] = sum_{i>k, j>l} Ht[i][j], q_k = p_k dJ/dh_k, s = sum q_k.
template <class S>
std::vector<S> softmax_hessian(const std::vector<S>& Ht, const std::vector<S>& gt,
                               const std::vector<S>& t) {
  const std::size_t n = t.size() - 1, m = n - 1;
  const S T = t.back() - t.front();
  std::vector<S> p(n);
  for (std::size_t k = 0; k < n; ++k)
    p[k] = (t[k + 1] - t[k]) / T;
  // H_h by suffix sums: interior knot i (entry i-1) lies after intervals 0..i-1.
  std::vector<S> Hh(n * n, S(0));
  for (std::size_t k = n - 1; k-- > 0;) {
    for (std::size_t l = n - 1; l-- > 0;) {
      const S sym = S(0.5) * (Ht[k * m + l] + Ht[l * m + k]);
      Hh[k * n + l] = sym + Hh[(k + 1) * n + l] + Hh[k * n + l + 1] - Hh[(k + 1) * n + l + 1];
    }
  }
  std::vector<S> gh(n, S(0));  // dJ/dh_k = sum_{i > k} dJ/dt_i
  for (std::size_t k = n - 1; k-- > 0;)
    gh[k] = gh[k + 1] + gt[k];
  // A H_h A = T^2 (D M D - D M p p^T - p p^T M D + (p^T M p) p p^T), D = diag(p), M = H_h.
  std::vector<S> Mp(n, S(0));
  S pMp = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t l = 0; l < n; ++l)
      Mp[k] += Hh[k * n + l] * p[l];
    pMp += p[k] * Mp[k];
  }
  std::vector<S> q(n);
  S s = 0;
  for (std::size_t k = 0; k < n; ++k)
    s += q[k] = p[k] * gh[k];
  std::vector<S> H(n * n);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t c = 0; c < n; ++c) {
      const S chain = T * T *
                      (p[a] * Hh[a * n + c] * p[c] - p[a] * Mp[a] * p[c] - p[a] * Mp[c] * p[c] +
                       pMp * p[a] * p[c]);
      const S curvature =
          T * ((a == c ? q[a] - s * p[a] : S(0)) - q[a] * p[c] - p[a] * q[c] + 2 * s * p[a] * p[c]);
      H[a * n + c] = chain + curvature;
    }
  }
  return H;
}

/// The inverse of the symmetric part of `H` (n x n, row-major) after adding mu 1 1^T / n (the
/// flat direction of z, along which steps do nothing) and the smallest shift tau I, tau from
/// 1e-8 times the mean diagonal up, that makes it positive definite (Cholesky).
template <class S>
std::vector<S> positive_definite_inverse(std::vector<S> H, std::size_t n) {
  S diag = 0;
  for (std::size_t i = 0; i < n; ++i)
    diag += std::abs(H[i * n + i]);
  diag = std::max(diag / static_cast<S>(n), S(1e-300));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j)
      H[i * n + j] = H[j * n + i] = S(0.5) * (H[i * n + j] + H[j * n + i]);
  }
  for (std::size_t i = 0; i < n * n; ++i)
    H[i] += diag / static_cast<S>(n);
  std::vector<S> L(n * n);
  for (S tau = 0;; tau = tau == 0 ? S(1e-8) * diag : 10 * tau) {
    bool ok = true;
    for (std::size_t j = 0; j < n && ok; ++j) {
      for (std::size_t i = j; i < n; ++i) {
        S s = H[i * n + j] + (i == j ? tau : S(0));
        for (std::size_t k = 0; k < j; ++k)
          s -= L[i * n + k] * L[j * n + k];
        if (i == j) {
          if (!(s > 0)) {
            ok = false;
            break;
          }
          L[j * n + j] = std::sqrt(s);
        } else {
          L[i * n + j] = s / L[j * n + j];
        }
      }
    }
    if (ok) break;
  }
  std::vector<S> inv(n * n, S(0));
  std::vector<S> col(n);
  for (std::size_t c = 0; c < n; ++c) {
    for (std::size_t i = 0; i < n; ++i) {  // L y = e_c
      S s = i == c ? S(1) : S(0);
      for (std::size_t k = 0; k < i; ++k)
        s -= L[i * n + k] * col[k];
      col[i] = s / L[i * n + i];
    }
    for (std::size_t i = n; i-- > 0;) {  // L^T x = y
      S s = col[i];
      for (std::size_t k = i + 1; k < n; ++k)
        s -= L[k * n + i] * col[k];
      col[i] = s / L[i * n + i];
    }
    for (std::size_t i = 0; i < n; ++i)
      inv[i * n + c] = col[i];
  }
  return inv;
}

}  // namespace detail

/// Minimises J over t_1..t_{n-1} of `times` (t_0, t_n kept), from `start`, the objective's
/// value at `times`. `objective(std::span<const double> t, const Point& near)` returns the
/// KnotTimeValue<Point> at times t (increasing, t_0 and t_n as given); `near` is the latest
/// accepted point, for a warm start. It throws an rcubic::error where it has no value (the
/// step is then shortened).
///
/// Iteration (variables and curvature model in the file comment): the direction -H^-1 g in z,
/// the step cut to at most 1 in every z_k (no interval changes by more than a factor e^2), and
/// a backtracking line search (halving, at most 30 trials) for the Armijo condition (c = 1e-4),
/// or, once J's decrease is below what the evaluations resolve (1e-12 relative for double, the
/// same multiple of S's epsilon), for a smaller
/// gradient max-norm. Stops when the relative gradient is <= `stopping.gradient_tolerance`
/// (converged), when a line search fails right after a rebuilt Hessian, or after
/// `stopping.max_iterations`.
/// @throws rcubic::invalid_argument for bad stopping options or times.
template <class Point, class S, class Objective>
KnotTimeMinimum<Point, S> minimise_over_knot_times(Objective&& objective, std::vector<S> times,
                                                   KnotTimeValue<Point, S> start,
                                                   const KnotTimeStopping& stopping = {}) {
  constexpr const char* who = "minimise_over_knot_times";
  constexpr S kResolved =
      S(1e-12) * (std::numeric_limits<S>::epsilon() / std::numeric_limits<double>::epsilon());
  if (!(stopping.gradient_tolerance > 0) || stopping.max_iterations < 1) {
    throw invalid_argument(std::string(who) +
                           ": KnotTimeStopping needs gradient_tolerance > 0 and "
                           "max_iterations >= 1");
  }
  const std::size_t n = times.size() < 2 ? 0 : times.size() - 1;  // intervals
  if (n == 0 || start.gradient.size() + 1 != n) {
    throw invalid_argument(std::string(who) +
                           ": needs at least two knot times and one gradient entry per interior "
                           "knot");
  }
  KnotTimeMinimum<Point, S> result{std::move(start), std::move(times), 0, 0, 0, false};
  auto& cur = result.value;
  auto& t = result.times;
  auto relative = [](const KnotTimeValue<Point, S>& v) {
    return detail::relative_gradient_of(v.gradient, v.gradient_scale);
  };
  auto max_abs = [](const std::vector<S>& v) {
    S r = 0;
    for (S x : v)
      r = std::max(r, std::abs(x));
    return r;
  };
  auto finish = [&]() {
    result.relative_gradient = relative(cur);
    result.converged = result.relative_gradient <= stopping.gradient_tolerance;
    return std::move(result);
  };
  if (n < 2) return finish();

  const S t0 = t.front(), tn = t.back();
  std::vector<S> z(n);
  for (std::size_t k = 0; k < n; ++k)
    z[k] = std::log(t[k + 1] - t[k]);
  std::vector<S> g = detail::softmax_gradient(cur.gradient, t);
  std::vector<S> Hinv;  // inverse Hessian model in z, n x n row-major; empty: rebuild

  // The objective at times tt, or nothing where it has no value.
  auto evaluate = [&](const std::vector<S>& tt) -> std::optional<KnotTimeValue<Point, S>> {
    ++result.evaluations;
    try {
      return objective(std::span<const S>(tt), cur.point);
    } catch (const rcubic::error&) {
      return std::nullopt;
    }
  };
  // The Hessian in t from forward differences of the exact gradient, banded: knots 2b + 1
  // apart move together (each by 1e-4 of its shorter interval), and the change of dJ/dt_j
  // within b of a moved knot is read as that knot's column. Then the chain rule to z.
  auto rebuild_model = [&] {
    const std::size_t m = n - 1;  // interior knots
    // Up to 3 bands of knots, every column on its own (then the Hessian is exact).
    const std::size_t b =
        m > 3 * (2 * kKnotTimeHessianHalfWidth + 1) ? kKnotTimeHessianHalfWidth : m;
    const std::size_t w = b == m ? m : 2 * b + 1;
    std::vector<S> Ht(m * m, S(0));
    for (std::size_t c = 0; c < std::min(w, m); ++c) {
      std::vector<S> tt = t, dt(m, S(0));
      for (std::size_t i = c; i < m; i += w) {
        dt[i] = S(1e-4) * std::min(t[i + 1] - t[i], t[i + 2] - t[i + 1]);
        tt[i + 1] += dt[i];
      }
      const auto v = evaluate(tt);
      for (std::size_t i = c; i < m; i += w) {
        if (!v) {
          Ht[i * m + i] = 1;  // no column: unit curvature (the line search scales the step)
          continue;
        }
        for (std::size_t j = i > b ? i - b : 0; j < std::min(m, i + b + 1); ++j)
          Ht[j * m + i] = (v->gradient[j] - cur.gradient[j]) / dt[i];
      }
    }
    Hinv = detail::positive_definite_inverse(detail::softmax_hessian(Ht, cur.gradient, t), n);
  };

  bool fresh = false;  // Hinv was rebuilt since the last accepted step
  for (; result.iterations < stopping.max_iterations; ++result.iterations) {
    if (relative(cur) <= stopping.gradient_tolerance) break;
    if (Hinv.empty()) {
      rebuild_model();
      fresh = true;
    }
    std::vector<S> d(n, S(0));
    S slope = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j)
        d[i] -= Hinv[i * n + j] * g[j];
      slope += g[i] * d[i];
    }
    if (!(slope < 0)) {
      if (fresh) break;  // even the rebuilt model gives no descent (g is at its noise)
      Hinv.clear();
      continue;
    }
    S alpha = std::min(S(1), S(1) / std::max(max_abs(d), S(1e-300)));
    bool accepted = false;
    for (int ls = 0; ls < 30 && !accepted; ++ls, alpha /= 2) {
      std::vector<S> zn(n);
      for (std::size_t i = 0; i < n; ++i)
        zn[i] = z[i] + alpha * d[i];
      std::vector<S> tt = detail::times_of(zn, t0, tn);
      auto trial = evaluate(tt);
      if (!trial) continue;
      const bool armijo = trial->energy <= cur.energy + S(1e-4) * alpha * slope;
      const bool noise = trial->energy <= cur.energy + kResolved * std::abs(cur.energy) &&
                         max_abs(trial->gradient) < max_abs(cur.gradient);
      if (!(armijo || noise)) continue;
      const std::vector<S> gn = detail::softmax_gradient(trial->gradient, tt);
      // BFGS update of the inverse Hessian with s = zn - z, y = gn - g (skipped unless s'y > 0).
      std::vector<S> s(n), y(n), Hy(n, S(0));
      S sy = 0, yHy = 0;
      for (std::size_t i = 0; i < n; ++i) {
        s[i] = zn[i] - z[i];
        y[i] = gn[i] - g[i];
        sy += s[i] * y[i];
      }
      if (sy > 0) {
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t j = 0; j < n; ++j)
            Hy[i] += Hinv[i * n + j] * y[j];
          yHy += y[i] * Hy[i];
        }
        const S rho = 1 / sy;
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t j = 0; j < n; ++j) {
            Hinv[i * n + j] +=
                -rho * (Hy[i] * s[j] + s[i] * Hy[j]) + (rho * rho * yHy + rho) * s[i] * s[j];
          }
        }
      }
      const S before = relative(cur);
      z = std::move(zn);
      t = std::move(tt);
      g = gn;
      cur = std::move(*trial);
      accepted = true;
      // A step that does not halve the relative gradient: the model does not describe J here.
      if (relative(cur) > 0.5 * before) Hinv.clear();
    }
    if (!accepted) {
      if (fresh) break;  // no acceptable step even along the rebuilt model's direction
      Hinv.clear();
    } else {
      fresh = false;
    }
  }
  return finish();
}

}  // namespace rcubic
