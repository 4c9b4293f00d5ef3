#pragma once
/// @file spline/detail/hermite_system.hpp
/// The Newton system of the Hermite segment (one cubic with x and V given at both ends).

#include <span>
#include <vector>

#include "../../so3_jacobians.hpp"
#include "eigen_glue.hpp"
#include "problem.hpp"
#include "scaled_segment_block.hpp"
#include "segment_flow.hpp"
#include "shot.hpp"

namespace rcubic::detail {

/// HermiteSegment's 6 x 6 Newton system in (V'(t0), V''(t0)) with V(t0) fixed: the one
/// segment's block, in radians (ScaledSegmentBlock), against the rotation and end-velocity
/// conditions. The System of damped_newton.
template <class S>
struct HermiteNewtonSystem {
  S h;
  Vec3<S> V1;
  SegmentJacobian<S> G;

  bool linearise(const ShootingProblem<S>&, std::span<const KnotData<S>>, const Shot<S>&,
                 std::size_t, const SegmentJacobian<S>& J) {
    G = J;
    return true;
  }
  void begin_linearisation(const ShootingProblem<S>&) noexcept {}
  /// Rows (rho, h (V(t1) - V1)) and unknowns (h^2 dV', h^3 dV''): both in radians.
  bool direction(const ShootingProblem<S>&, std::span<const KnotData<S>>, const Shot<S>& s,
                 std::vector<KnotData<S>>& dz) const {
    Mat6e<S> Hw;
    Hw.template topRows<3>() =
        to_e(inverse_right_jacobian(s.rho[0])) * G.template block<3, 6>(0, 3);
    Hw.template bottomRows<3>() = G.template block<3, 6>(3, 3);
    ScaledSegmentBlock<S> block;
    if (!block.factorise(h, Hw)) return false;
    Vec6e<S> r;
    r << to_e(s.rho[0]), to_e(s.ends[0].V - V1);
    const Vec6e<S> dw = block.solve(-r);
    dz.assign(1,
              KnotData<S>{Vec3<S>{}, from_e(dw.template head<3>()), from_e(dw.template tail<3>())});
    return isfinite(dz[0].dV) && isfinite(dz[0].ddV);
  }
};

}  // namespace rcubic::detail
