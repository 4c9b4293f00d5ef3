#pragma once
/// @file linalg/detail/banded_cholesky.hpp
/// A symmetric positive definite banded matrix and its Cholesky solve (L L^T, O(N b^2) for
/// N unknowns and half-bandwidth b): the Gauss-Newton systems of the energy descent
/// (spline/detail/energy_descent.hpp), whose unknowns couple only to their neighbours along the
/// curve.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace rcubic::detail {

/// Entries (i, j) with j <= i and i - j <= b of a symmetric N x N matrix (the upper triangle
/// is implied), factorised in place.
template <class S>
class BandedSymmetric {
 public:
  BandedSymmetric(std::size_t size, std::size_t half_bandwidth)
      : n_(size), b_(half_bandwidth), a_(size * (half_bandwidth + 1), S(0)) {}

  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  /// Entry (i, j) of the lower triangle: j <= i, i - j <= half_bandwidth.
  S& at(std::size_t i, std::size_t j) noexcept { return a_[i * (b_ + 1) + (i - j)]; }
  S at(std::size_t i, std::size_t j) const noexcept { return a_[i * (b_ + 1) + (i - j)]; }

  /// Replaces the matrix by its Cholesky factor L; false if it is not positive definite.
  bool factorise() noexcept {
    using std::sqrt;
    for (std::size_t i = 0; i < n_; ++i) {
      const std::size_t lo = i > b_ ? i - b_ : 0;
      for (std::size_t j = lo; j <= i; ++j) {
        S s = at(i, j);
        for (std::size_t k = std::max(lo, j > b_ ? j - b_ : 0); k < j; ++k)
          s -= at(i, k) * at(j, k);
        if (j == i) {
          if (!(s > S(0))) return false;
          at(i, i) = sqrt(s);
        } else {
          at(i, j) = s / at(j, j);
        }
      }
    }
    return true;
  }

  /// Solves L L^T x = rhs in place, after factorise().
  void solve(std::vector<S>& x) const noexcept {
    for (std::size_t i = 0; i < n_; ++i) {
      S s = x[i];
      for (std::size_t k = i > b_ ? i - b_ : 0; k < i; ++k)
        s -= at(i, k) * x[k];
      x[i] = s / at(i, i);
    }
    for (std::size_t i = n_; i-- > 0;) {
      S s = x[i];
      for (std::size_t k = i + 1; k <= std::min(n_ - 1, i + b_); ++k)
        s -= at(k, i) * x[k];
      x[i] = s / at(i, i);
    }
  }

 private:
  std::size_t n_, b_;
  std::vector<S> a_;
};

}  // namespace rcubic::detail
