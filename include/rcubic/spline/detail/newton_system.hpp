#pragma once
/// @file spline/detail/newton_system.hpp
/// The spline's Newton system: segment blocks condensed onto the knot velocities, a block
/// tridiagonal (open ends) or cyclic (periodic ends) solve.

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "../../linalg/detail/cyclic_blocks.hpp"
#include "../../so3_jacobians.hpp"
#include "eigen_glue.hpp"
#include "huge_page_allocator.hpp"
#include "problem.hpp"
#include "scaled_segment_block.hpp"
#include "shot.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// The Newton step of the spline system, by static condensation (docs/architecture.md).
///
/// Segment k's linearised rotation and velocity conditions, 6 equations in
/// dz_k = (dV_k, dw_k), dw_k = (dV'_k, dV''_k), and dV_{k+1}:
///   H^V dV_k + H^w dw_k = (-rho_k, dV_{k+1} - (V_k(t_{k+1}) - V_{k+1}))
/// with H = [J_r^{-1}(rho_k) d(eta)/dz; dV(t_{k+1})/dz]. H^w (6 x 6, the Hermite problem's own
/// Jacobian) is factorised once per segment, in variables scaled to radians
/// (dV' h^2, dV'' h^3), so
///   dw_k = a_k + F_k dV_k + G_k dV_{k+1}                                       (condense)
/// and the end acceleration varies as alpha_k + S_k dV_k + T_k dV_{k+1}. The V'-continuity
/// at interior knots and the end conditions are then a block tridiagonal system in the knot
/// velocities dV_0..dV_n (3 x 3 blocks), solved by block LU without pivoting across blocks:
/// in the flat limit it is the classical cubic spline system, diagonally dominant by a factor
/// of 2, and the rotations between knots perturb that by O(angle). Each diagonal block is
/// factorised with partial pivoting and its condition checked. Work and memory are O(n).
/// Periodic ends: dV_n is dV_0 (velocity continuity across the wrap), the V'-continuity at the
/// wrap is row 0, and the system is cyclic in dV_0..dV_{n-1} (CyclicBlockTridiagonal).
template <class S>
class NewtonSystem {
 public:
  /// Condenses segment k with its Jacobian G (rows eta, V, V' at t_{k+1}; columns V, V',
  /// V'' at t_k), called by shoot() right after the segment is integrated. Only the parts
  /// that do not depend on the residual are kept (F_k, G_k, S_k, T_k and the factorised
  /// block), so that one linearisation serves several steps (chord Newton, damped_newton).
  /// @return false if the segment's 6 x 6 block is singular (reciprocal condition < 1e-14).
  bool linearise(const ShootingProblem<S>& pb, std::span<const KnotData<S>>, const Shot<S>& shot,
                 std::size_t k, const SegmentJacobian<S>& G) {
    return condense(pb, shot, k, G, seg_[k]);
  }
  /// Called by shoot() before the pass's linearise() calls, which may then come from several
  /// threads at once (each writes only its segment's entry).
  void begin_linearisation(const ShootingProblem<S>& pb) {
    if (seg_.size() != pb.segments()) seg_.resize(pb.segments());
    factorised_ = false;
  }

  /// The Newton step dz for the residual of `shot`, with the Jacobian of the last
  /// linearisation (which may be at an earlier iterate: then it is a chord step).
  /// @return false if a block is singular (reciprocal condition below 1e-14).
  bool direction(const ShootingProblem<S>& pb, std::span<const KnotData<S>> z, const Shot<S>& shot,
                 std::vector<KnotData<S>>& dz) {
    const std::size_t n = pb.segments();
    if (!factorised_ && !factorise(pb)) return false;
    // The residual-dependent parts: a_k, alpha_k, and the right-hand sides b_j.
    for (std::size_t k = 0; k < n; ++k) {
      Seg& g = seg_[k];
      Vec6e<S> rhs;
      const Vec3<S> d = k + 1 < n       ? shot.ends[k].V - z[k + 1].V
                        : pb.periodic() ? shot.ends[k].V - z[0].V
                                        : Vec3<S>{};
      rhs << -to_e(shot.rho[k]), -to_e(d);
      g.a = g.block.solve(rhs);
      g.alpha = g.GAw * g.a;
    }
    if (pb.periodic()) {
      periodic_rhs_.resize(n);
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t l = j == 0 ? n - 1 : j - 1;  // the segment that ends at t_j
        periodic_rhs_[j] =
            (to_e(z[j].dV - shot.ends[l].dV) + seg_[j].a.template head<3>() - seg_[l].alpha) *
            pb.hbar[j];
      }
      cyclic_.solve(periodic_rhs_);
      dV_.assign(periodic_rhs_.begin(), periodic_rhs_.end());
      dV_.push_back(dV_[0]);
      return knot_steps(n, dz);
    }
    for (std::size_t j = 0; j <= n; ++j) {
      Row& r = rows_[j];
      if (j == 0) {
        r.b = pb.start.is_clamped() ? to_e(pb.start.V - z[0].V)
                                    : Vec3e<S>(-to_e(z[0].dV) - seg_[0].a.template head<3>());
      } else if (j == n) {
        r.b = pb.end.is_clamped() ? to_e(pb.end.V - shot.ends[n - 1].V)
                                  : Vec3e<S>(-to_e(shot.ends[n - 1].dV) - seg_[n - 1].alpha);
      } else {
        r.b =
            to_e(z[j].dV - shot.ends[j - 1].dV) + seg_[j].a.template head<3>() - seg_[j - 1].alpha;
      }
      if (!clamped_row(pb, j)) r.b *= pb.hbar[j];
      if (j > 0) r.b -= r.L * rows_[j - 1].y;
      r.y = r.lu.solve(r.b);
    }
    dV_.resize(n + 1);
    dV_[n] = rows_[n].y;
    for (std::size_t j = n; j-- > 0;)
      dV_[j] = rows_[j].y - rows_[j].X * dV_[j + 1];
    return knot_steps(n, dz);
  }

 private:
  /// dz_k from the knot velocity steps dV_ (condense).
  bool knot_steps(std::size_t n, std::vector<KnotData<S>>& dz) const {
    dz.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Vec6e<S> dw = seg_[k].a + seg_[k].F * dV_[k] + seg_[k].G * dV_[k + 1];
      dz[k] =
          KnotData<S>{from_e(dV_[k]), from_e(dw.template head<3>()), from_e(dw.template tail<3>())};
      if (!(isfinite(dz[k].V) && isfinite(dz[k].dV) && isfinite(dz[k].ddV))) return false;
    }
    return true;
  }

  struct Seg {
    ScaledSegmentBlock<S> block;  ///< H^w, the columns of (V', V'')
    Mat63e<S> F, G;
    Eigen::Matrix<S, 3, 6> GAw;  ///< d V'(t_{k+1}) / d (V', V'')
    Mat3e<S> Sk, Tk;             ///< S_k, T_k of the comment above
    Vec6e<S> a;                  ///< residual-dependent, set by direction()
    Vec3e<S> alpha;
  };
  struct Row {
    Mat3e<S> L, D, U, X;
    Vec3e<S> b, y;
    Eigen::PartialPivLU<Mat3e<S>> lu;
  };

  static bool clamped_row(const ShootingProblem<S>& pb, std::size_t j) {
    return (j == 0 && pb.start.is_clamped()) || (j == pb.segments() && pb.end.is_clamped());
  }

  /// Block rows j = 0..n: L_j dV_{j-1} + D_j dV_j + U_j dV_{j+1} = b_j (rows scaled by the
  /// knot's time scale so that blocks are O(1) whatever the time unit), and their block LU:
  /// D'_j = D_j - L_j D'_{j-1}^{-1} U_{j-1}, X_j = D'_j^{-1} U_j.
  bool factorise(const ShootingProblem<S>& pb) {
    const std::size_t n = pb.segments();
    if (pb.periodic()) return factorise_periodic(pb);
    rows_.resize(n + 1);
    for (std::size_t j = 0; j <= n; ++j) {
      Row& r = rows_[j];
      r.L.setZero();
      r.U.setZero();
      if (j == 0) {
        if (pb.start.is_clamped()) {
          r.D.setIdentity();
        } else {  // V'_0 + dV'_0 = 0
          r.D = seg_[0].F.template topRows<3>();
          r.U = seg_[0].G.template topRows<3>();
        }
      } else if (j == n) {
        const Seg& g = seg_[n - 1];
        if (pb.end.is_clamped()) {
          r.D.setIdentity();
        } else {  // V'(t_n) + dV'(t_n) = 0
          r.L = g.Sk;
          r.D = g.Tk;
        }
      } else {  // V'(t_j^-) + its variation = V'_j + dV'_j
        const Seg& l = seg_[j - 1];
        const Seg& c = seg_[j];
        r.L = l.Sk;
        r.D = l.Tk - c.F.template topRows<3>();
        r.U = -c.G.template topRows<3>();
      }
      if (!clamped_row(pb, j)) {
        const S hs = pb.hbar[j];
        r.L *= hs;
        r.D *= hs;
        r.U *= hs;
      }
      if (j > 0) r.D -= r.L * rows_[j - 1].X;
      r.lu.compute(r.D);
      if (!(r.lu.rcond() > kMinReciprocalCondition<S>)) return false;
      r.X = r.lu.solve(r.U);
    }
    factorised_ = true;
    return true;
  }

  /// Periodic: rows j = 0..n-1, V'(t_j^-) + its variation = V'_j + dV'_j, where the segment
  /// ending at t_0 is segment n-1 (across the wrap), scaled by hbar_j; cyclic in dV_0..dV_{n-1}.
  bool factorise_periodic(const ShootingProblem<S>& pb) {
    const std::size_t n = pb.segments();
    std::vector<Mat3e<S>> L(n), D(n), U(n);
    for (std::size_t j = 0; j < n; ++j) {
      const Seg& l = seg_[j == 0 ? n - 1 : j - 1];
      const Seg& c = seg_[j];
      const S hs = pb.hbar[j];
      L[j] = hs * l.Sk;
      D[j] = hs * (l.Tk - c.F.template topRows<3>());
      U[j] = -hs * c.G.template topRows<3>();
    }
    factorised_ = cyclic_.factorise(L, D, U);
    return factorised_;
  }

  static bool condense(const ShootingProblem<S>& pb, const Shot<S>& shot, std::size_t k,
                       const SegmentJacobian<S>& G, Seg& out) {
    const S h = pb.h[k];
    Eigen::Matrix<S, 6, 9> H;
    H.template topRows<3>() = to_e(inverse_right_jacobian(shot.rho[k])) * G.template topRows<3>();
    H.template bottomRows<3>() = G.template middleRows<3>(3);
    if (!out.block.factorise(h, H.template rightCols<6>())) return false;
    Mat63e<S> E = Mat63e<S>::Zero();
    E.template bottomRows<3>().setIdentity();
    out.F = -out.block.solve(H.template leftCols<3>());
    out.G = out.block.solve(E);
    const auto GAV = G.template block<3, 3>(6, 0);
    out.GAw = G.template block<3, 6>(6, 3);
    out.Sk = GAV + out.GAw * out.F;
    out.Tk = out.GAw * out.G;
    return true;
  }

  // About 1.5 kB per segment, written once per linearisation: huge pages once large.
  std::vector<Seg, HugePageAllocator<Seg>> seg_;
  std::vector<Row, HugePageAllocator<Row>> rows_;
  std::vector<Vec3e<S>> dV_;
  CyclicBlockTridiagonal<S> cyclic_;  ///< periodic ends
  std::vector<Vec3e<S>> periodic_rhs_;
  bool factorised_ = false;
};

}  // namespace rcubic::detail
