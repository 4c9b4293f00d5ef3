#pragma once
/// @file linalg/detail/tridiagonal.hpp
/// The linear solves of the Euclidean cubic spline (pose/euclidean_spline.hpp): a tridiagonal
/// system by elimination without pivoting (the Thomas algorithm), and a cyclic tridiagonal one
/// (periodic ends) reduced to two tridiagonal solves by the Sherman–Morrison formula.
///
/// Row i of the system reads lower[i] x_{i-1} + diag[i] x_i + upper[i] x_{i+1} = rhs[i]. In the
/// tridiagonal solve lower[0] and upper[m-1] are not used; in the cyclic one they are the corner
/// entries: lower[0] multiplies x_{m-1} and upper[m-1] multiplies x_0. The spline's systems are
/// strictly diagonally dominant by rows (|diag| > |lower| + |upper|), for which elimination
/// without pivoting is stable and every pivot is nonzero. The unknowns may be scalars or
/// vectors (T = S or Vec3<S>: one factorisation, three right-hand sides).

#include <cstddef>
#include <span>
#include <vector>

namespace rcubic::detail {

/// Solves the tridiagonal system in place: `x` holds the right-hand side on entry and the
/// solution on return. All four spans have the same length m >= 1.
template <class S, class T>
void solve_tridiagonal(std::span<const S> lower, std::span<const S> diag, std::span<const S> upper,
                       std::span<T> x) {
  const std::size_t m = diag.size();
  std::vector<S> c(m);  // the eliminated upper diagonal
  S pivot = diag[0];
  c[0] = m > 1 ? upper[0] / pivot : S(0);
  x[0] = x[0] / pivot;
  for (std::size_t i = 1; i < m; ++i) {
    pivot = diag[i] - lower[i] * c[i - 1];
    c[i] = i + 1 < m ? upper[i] / pivot : S(0);
    x[i] = (x[i] - lower[i] * x[i - 1]) / pivot;
  }
  for (std::size_t i = m - 1; i-- > 0;)
    x[i] = x[i] - c[i] * x[i + 1];
}

/// Solves the cyclic tridiagonal system in place (corner entries lower[0] and upper[m-1], see
/// the file comment). With gamma = -diag[0], A = T + u v^T where T is A without its corners and
/// with diag[0] - gamma and diag[m-1] - lower[0] upper[m-1] / gamma on its diagonal,
/// u = (gamma, 0, ..., 0, upper[m-1]) and v = (1, 0, ..., 0, lower[0] / gamma); then
/// x = y - z (v.y) / (1 + v.z) with T y = rhs and T z = u (Sherman–Morrison). For m = 2 the
/// corners fall on the off-diagonal entries and the formula still holds; m = 1 is one equation
/// (diag + lower + upper) x = rhs.
template <class S, class T>
void solve_cyclic_tridiagonal(std::span<const S> lower, std::span<const S> diag,
                              std::span<const S> upper, std::span<T> x) {
  const std::size_t m = diag.size();
  if (m == 1) {
    x[0] = x[0] / (diag[0] + lower[0] + upper[0]);
    return;
  }
  const S gamma = -diag[0];
  const S corner_low = lower[0], corner_up = upper[m - 1];
  std::vector<S> d(diag.begin(), diag.end());
  d[0] -= gamma;
  d[m - 1] -= corner_low * corner_up / gamma;
  std::vector<S> z(m, S(0));
  z[0] = gamma;
  z[m - 1] = corner_up;
  solve_tridiagonal(lower, std::span<const S>(d), upper, std::span<T>(x));
  solve_tridiagonal(lower, std::span<const S>(d), upper, std::span<S>(z));
  const S vz = z[0] + corner_low / gamma * z[m - 1];
  const T vy = x[0] + corner_low / gamma * x[m - 1];
  const T k = vy / (S(1) + vz);
  for (std::size_t i = 0; i < m; ++i)
    x[i] = x[i] - z[i] * k;
}

}  // namespace rcubic::detail
