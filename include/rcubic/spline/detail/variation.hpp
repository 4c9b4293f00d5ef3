#pragma once
/// @file spline/detail/variation.hpp
/// The variational equation (eq. 4, n = 1) and the attitude variation, summed on the steps of
/// the flow (taylor_series.hpp): the Jacobian of a segment end with respect to its knot data.

#include <array>
#include <cstddef>

#include "taylor_series.hpp"

namespace rcubic::detail {

/// The 9 columns of a variation: derivatives with respect to (V, V', V'') at the segment start.
inline constexpr std::size_t kColumns = 9;
/// Columns stored: one zero column of padding, so that the loops over columns have an even
/// trip count, which GCC -O2 (its "very cheap" vectoriser) vectorises without an epilogue.
inline constexpr std::size_t kPaddedColumns = 10;

/// 3 x 9 block (plus the padding column, kept zero): component c of column j at [c][j];
/// columns are contiguous so that the loops over them vectorise.
template <class S>
using Cols = std::array<std::array<S, kPaddedColumns>, 3>;

/// acc += a x b with a a 3 x 9 block, b a vector (callers fold their scalar factors into b,
/// which is cheaper than scaling the 27 products). The blocks never alias (`__restrict`, which
/// GCC, Clang and MSVC accept, lets -O2 vectorise the loop without a runtime alias check).
template <class S>
void add_cross(Cols<S>& __restrict acc, const Cols<S>& __restrict a, const Vec3<S>& b) noexcept {
  const S b0 = b[0], b1 = b[1], b2 = b[2];
  for (std::size_t j = 0; j < kPaddedColumns; ++j) {
    acc[0][j] += a[1][j] * b2 - a[2][j] * b1;
    acc[1][j] += a[2][j] * b0 - a[0][j] * b2;
    acc[2][j] += a[0][j] * b1 - a[1][j] * b0;
  }
}

/// The variation along a segment: Y, Y', Y'' (eq. 4) and eta, for the 9 columns.
template <class S>
struct Variation {
  Cols<S> Y{}, dY{}, ddY{}, E{};

  /// At the segment start: Y = dV, Y' = dV', Y'' = dV'' (unit columns), eta = 0.
  static Variation<S> identity() noexcept {
    Variation<S> v;
    for (std::size_t c = 0; c < 3; ++c) {
      v.Y[c][c] = 1;
      v.dY[c][3 + c] = 1;
      v.ddY[c][6 + c] = 1;
    }
    return v;
  }

  /// Advances over one step, summing eq. (4) and eta' = Y - V x eta to st.jacobian_order
  /// with the step's own V coefficients.
  void advance(const TaylorStep<S>& st) noexcept {
    std::array<Cols<S>, kTaylorMaxOrder + 1> y;
    std::array<Cols<S>, kTaylorMaxOrder + 1> eta;
    const auto p = static_cast<std::size_t>(st.jacobian_order);
    const auto& v = st.v;
    y[0] = Y;
    y[1] = dY;
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t j = 0; j < kPaddedColumns; ++j)
        y[2][c][j] = 0.5 * ddY[c][j];
    }
    eta[0] = E;
    // eq. (4), m = k - 3: sum_j (j+1)(j+2) (y_{j+2} x v_{m-j} + v_{j+2} x y_{m-j}) has, for
    // each i, y_i against the one vector v_{m+2-i} (from the first sum with j = i - 2, from
    // the second with j = m - i), so it is sum_i y_i x (c_i v_{m+2-i}) with
    // c_i = i (i-1) - (m+2-i)(m+1-i): m + 3 block cross products instead of 2 (m + 1).
    for (std::size_t k = 3; k <= p; ++k) {
      const std::size_t m = k - 3;
      const S inv = S(1) / static_cast<S>((m + 1) * (m + 2) * (m + 3));
      Cols<S> acc{};
      for (std::size_t i = 0; i <= m + 2; ++i) {
        const auto a = static_cast<long>(i), b = static_cast<long>(m + 2 - i);
        const long c = a * (a - 1) - b * (b - 1);
        if (c != 0) add_cross(acc, y[i], (static_cast<S>(c) * inv) * v[m + 2 - i]);
      }
      y[k] = acc;
    }
    for (std::size_t k = 1; k <= p; ++k) {  // eta' = Y - V x eta = Y + eta x V
      const S inv = S(1) / static_cast<S>(k);
      Cols<S> acc;
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t j = 0; j < kPaddedColumns; ++j)
          acc[c][j] = inv * y[k - 1][c][j];
      }
      for (std::size_t j = 0; j < k; ++j)
        add_cross(acc, eta[k - 1 - j], inv * v[j]);
      eta[k] = acc;
    }
    // Horner at s = length for Y, Y', Y'' and eta.
    const S s = st.length;
    Cols<S> b0 = y[p], b1{}, b2{}, e = eta[p];
    for (std::size_t k = p; k-- > 0;) {
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t j = 0; j < kPaddedColumns; ++j) {
          b2[c][j] = b2[c][j] * s + b1[c][j];
          b1[c][j] = b1[c][j] * s + b0[c][j];
          b0[c][j] = b0[c][j] * s + y[k][c][j];
          e[c][j] = e[c][j] * s + eta[k][c][j];
        }
      }
    }
    Y = b0;
    dY = b1;
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t j = 0; j < kPaddedColumns; ++j)
        ddY[c][j] = S(2) * b2[c][j];
    }
    E = e;
  }
};

}  // namespace rcubic::detail
