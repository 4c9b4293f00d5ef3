#pragma once
/// @file spline/detail/scaled_segment_block.hpp
/// A segment's 6 x 6 Newton block factorised in radians (shared by the spline's Newton system
/// and the Hermite segment).

#include <Eigen/Core>
#include <Eigen/LU>

#include "eigen_glue.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// A segment's 6 x 6 block: the rotation and velocity conditions at its end against (V', V'')
/// at its start, factorised in radians (rows (rho, h dV(t_{k+1})), columns (h^2 dV', h^3 dV''))
/// so that its condition number means the same in any time unit. The one scaled solve of both
/// the spline's Newton system and the Hermite segment.
template <class S>
struct ScaledSegmentBlock {
  Eigen::PartialPivLU<Mat6e<S>> lu;
  Vec6e<S> row_scale, col_scale;

  /// Factorises `block` (unscaled) of the segment of length h; false if it is singular
  /// (reciprocal condition number <= 1e-14).
  template <class Block>
  bool factorise(S h, const Block& block) {
    row_scale << 1, 1, 1, h, h, h;
    col_scale << 1 / (h * h), 1 / (h * h), 1 / (h * h), 1 / (h * h * h), 1 / (h * h * h),
        1 / (h * h * h);
    lu.compute(row_scale.asDiagonal() * block * col_scale.asDiagonal());
    return lu.rcond() > kMinReciprocalCondition<S>;
  }
  /// The solution of block * x = rhs (unscaled), one column or several.
  template <class Rhs>
  auto solve(const Rhs& rhs) const {
    return (col_scale.asDiagonal() * lu.solve(row_scale.asDiagonal() * rhs)).eval();
  }
};

}  // namespace rcubic::detail
