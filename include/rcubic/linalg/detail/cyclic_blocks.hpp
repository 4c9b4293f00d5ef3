#pragma once
/// @file linalg/detail/cyclic_blocks.hpp
/// A cyclic block tridiagonal system with 3 x 3 blocks, the linear algebra of periodic ends:
///   L_j x_{j-1} + D_j x_j + U_j x_{j+1} = b_j,   j = 0..m-1, indices mod m,
/// solved in O(m) by bordered block elimination: x_0 is the border. The rows j = 1..m-1 in
/// x_1..x_{m-1} are block tridiagonal (block LU without pivoting across blocks, as the open
/// system of NewtonSystem), with x_0 moved to the right-hand side (L_1 x_0 in row 1,
/// U_{m-1} x_0 in row m-1), so x_j = y_j - Y_j x_0; row 0 then gives the 3 x 3 Schur
/// complement (D_0 - U_0 Y_1 - L_0 Y_{m-1}) x_0 = b_0 - U_0 y_1 - L_0 y_{m-1}. The
/// factorisation does not depend on b, so one factorisation serves several right-hand sides
/// (chord steps). m = 1 is the single block L_0 + D_0 + U_0; m = 2 has x_1 on both sides of
/// row 0 and x_0 on both sides of row 1, which the same formulas sum.

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

namespace rcubic::detail {

template <class S>
class CyclicBlockTridiagonal {
 public:
  using Block = Eigen::Matrix<S, 3, 3>;
  using Vector = Eigen::Matrix<S, 3, 1>;

  /// Factorises the system with rows (L[j], D[j], U[j]), j = 0..m-1 (m >= 1).
  /// @return false if a pivot block or the Schur complement is singular (reciprocal
  ///         condition below 1e-14).
  bool factorise(const std::vector<Block>& L, const std::vector<Block>& D,
                 const std::vector<Block>& U) {
    const std::size_t m = D.size();
    rows_.resize(m);
    L0_ = L[0];
    U0_ = U[0];
    if (m == 1) return check(schur_, L[0] + D[0] + U[0]);
    for (std::size_t j = 1; j < m; ++j) {
      Row& r = rows_[j];
      r.L = j >= 2 ? L[j] : Block::Zero();
      Block Dp = D[j];
      Block E = Block::Zero();  // the column of x_0 in row j
      if (j == 1) E += L[1];
      if (j == m - 1) E += U[m - 1];
      if (j >= 2) {
        Dp -= r.L * rows_[j - 1].X;
        E -= r.L * rows_[j - 1].W;
      }
      if (!check(r.lu, Dp)) return false;
      r.X = j + 1 < m ? Block(r.lu.solve(U[j])) : Block::Zero();
      r.W = r.lu.solve(E);
    }
    rows_[m - 1].Y = rows_[m - 1].W;
    for (std::size_t j = m - 1; j-- > 1;)
      rows_[j].Y = rows_[j].W - rows_[j].X * rows_[j + 1].Y;
    return check(schur_, D[0] - U0_ * rows_[1].Y - L0_ * rows_[m - 1].Y);
  }

  /// Overwrites b (m right-hand sides) with the solution x.
  void solve(std::vector<Vector>& b) const {
    const std::size_t m = b.size();
    if (m == 1) {
      b[0] = schur_.solve(b[0]);
      return;
    }
    for (std::size_t j = 1; j < m; ++j) {
      Vector r = b[j];
      if (j >= 2) r -= rows_[j].L * b[j - 1];
      b[j] = rows_[j].lu.solve(r);
    }
    for (std::size_t j = m - 1; j-- > 1;)
      b[j] -= rows_[j].X * b[j + 1];
    b[0] = schur_.solve(Vector(b[0] - U0_ * b[1] - L0_ * b[m - 1]));
    for (std::size_t j = 1; j < m; ++j)
      b[j] -= rows_[j].Y * b[0];
  }

 private:
  struct Row {
    Block L, X, W, Y;
    Eigen::PartialPivLU<Block> lu;
  };
  static bool check(Eigen::PartialPivLU<Block>& lu, const Block& a) {
    lu.compute(a);
    return lu.rcond() > 1e-14;
  }

  std::vector<Row> rows_;
  Block L0_, U0_;
  Eigen::PartialPivLU<Block> schur_;
};

}  // namespace rcubic::detail
