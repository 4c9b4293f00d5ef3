#pragma once
/// @file spline/detail/shooting.hpp
/// Multiple shooting for Riemannian cubic splines: the residual of the 9n conditions, the
/// warm start, the block-structured Newton step and the damped Newton iteration.
///
/// Unknowns: z_k = (V_k, V'_k, V''_k) at knots k = 0..n-1, the data of the cubic on
/// [t_k, t_{k+1}] with x(t_k) = R_k. Conditions (docs/architecture.md, "Splines"):
///   rotation     rho_k = log(R_{k+1}^T x_k(t_{k+1})) = 0                      3n
///   continuity   V, V' of segment k at t_{k+1} = V_{k+1}, V'_{k+1}, k < n-1     6(n-1)
///   ends         natural V' = 0, or clamped V = w, at t_0 and at t_n            3 + 3
///   or periodic  V, V' of segment n-1 at t_n = V_0, V'_0 (the wrap)             6
/// Residuals are scaled to radians: velocity conditions by a knot's time scale h, V'
/// conditions by h^2, so that one tolerance fits every time unit.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "../../error.hpp"
#include "../../so3.hpp"
#include "../options.hpp"
#include "cyclic_blocks.hpp"
#include "segment_flow.hpp"
#include "segment_ranges.hpp"

namespace rcubic::detail {

/// V, V', V'' at a knot (the start of a segment).
template <class S>
struct KnotData {
  Vec3<S> V, dV, ddV;
};

template <class S>
struct ShootingProblem {
  std::vector<S> t;        ///< n + 1 strictly increasing knot times
  std::vector<SO3<S>> R;   ///< n + 1 keyframes
  std::vector<Quat<S>> q;  ///< quaternions of R (segment start attitudes)
  std::vector<S> h;        ///< n interval lengths
  std::vector<S> hbar;     ///< n + 1 knot time scales: mean of the adjacent intervals
  /// natural, clamped (body frame: a world-frame clamp is converted with its keyframe here) or
  /// periodic (both). Periodic: the wrap conditions compare the body V, V' of segment n-1 at
  /// t_n with V_0, V'_0, which is continuity of the curve continued past t_n as
  /// (R_n R_0^T) x(t - t_n + t_0): a left-translated cubic has the same body velocity. The
  /// spline's problem has R_n = R_0 (exact periodicity); the continuation's deformed stages keep
  /// their own R_n(s) (a loop closed up to that constant rotation).
  BasicEndCondition<S> start, end;

  ShootingProblem(std::vector<S> times, std::vector<SO3<S>> keys, const BasicEndCondition<S>& s,
                  const BasicEndCondition<S>& e)
      : t(std::move(times)),
        R(std::move(keys)),
        start(in_body_frame(s, R.front())),
        end(in_body_frame(e, R.back())) {
    const std::size_t n = t.size() - 1;
    h.resize(n);
    hbar.resize(n + 1);
    q.reserve(n + 1);
    for (const auto& r : R)
      q.push_back(quat_of(r));
    for (std::size_t k = 0; k < n; ++k)
      h[k] = t[k + 1] - t[k];
    hbar[0] = h[0];
    hbar[n] = h[n - 1];
    if (periodic()) hbar[0] = hbar[n] = S(0.5) * (h[0] + h[n - 1]);  // the wrap is a knot
    for (std::size_t j = 1; j < n; ++j)
      hbar[j] = 0.5 * (h[j - 1] + h[j]);
  }
  [[nodiscard]] std::size_t segments() const noexcept { return h.size(); }
  [[nodiscard]] bool periodic() const noexcept { return start.is_periodic(); }

 private:
  static BasicEndCondition<S> in_body_frame(const BasicEndCondition<S>& c, const SO3<S>& key) {
    return c.is_clamped() ? BasicEndCondition<S>::clamped(c.body_velocity(key)) : c;
  }
};

/// One integration of every segment from given knot data, with the scaled residual.
template <class S>
struct Shot {
  std::vector<SegmentEnd<S>> ends;
  std::vector<Vec3<S>> rho;  ///< rotation residuals log(R_{k+1}^T x_k(t_{k+1}))
  bool linearised = false;   ///< the system received every segment's Jacobian here
  S max_residual = std::numeric_limits<S>::infinity();
  S merit = std::numeric_limits<S>::infinity();  ///< sum of squares
  bool ok = false;
  bool exact = false;             ///< integrated at kTaylorTolerance (the residual is the true one)
  std::size_t worst_segment = 0;  ///< the segment whose conditions have the largest residual
};

/// Integrates every segment from z and fills the residual. With `system`, each segment's
/// Jacobian is handed to system->linearise(pb, z, out, k, J) as soon as the segment is done
/// (so no Jacobian is stored; system->begin_linearisation(pb) is called first); with `dense`,
/// every step is appended to it (the final pass). ok = false if a segment could not be
/// integrated (a diverging trial point). `accuracy` sets the truncation tolerances
/// (FlowAccuracy; the default is the exact one).
///
/// `threads` > 1 splits the segments into contiguous ranges (segment_ranges.hpp), each
/// integrated on a thread of its own with its own step-length hint, so the steps, and the
/// result's rounding, depend on the number of ranges; the residual is summed afterwards in
/// segment order. With one range this is the serial pass.
template <class S, class System>
void shoot(const ShootingProblem<S>& pb, std::span<const KnotData<std::type_identity_t<S>>> z,
           Shot<S>& out, System* system, StepStore<std::type_identity_t<S>>* dense = nullptr,
           const FlowAccuracy<std::type_identity_t<S>>& accuracy = {}, unsigned threads = 1) {
  const std::size_t n = pb.segments();
  out.ends.resize(n);
  out.rho.resize(n);
  out.linearised = false;
  out.ok = false;
  out.max_residual = out.merit = std::numeric_limits<S>::infinity();
  out.exact = accuracy.exact();
  out.worst_segment = 0;
  if (system != nullptr) system->begin_linearisation(pb);
  // Range r integrates segments [begin, end): failed[r] is the first it could not integrate
  // (end if none), linearised[r] whether the system took each of its Jacobians.
  const std::size_t ranges = segment_range_count(n, threads);
  std::vector<std::size_t> failed(ranges);
  std::vector<char> linearised(ranges, 0);
  // With several ranges, the dense output is shared out between them (SharedStepStore).
  std::optional<SharedStepStore<S>> shared;
  if (dense != nullptr && ranges > 1) {
    std::vector<std::size_t> weights(ranges);
    for (std::size_t r = 0; r < ranges; ++r)
      weights[r] = segment_range_begin(n, ranges, r + 1) - segment_range_begin(n, ranges, r);
    shared.emplace(*dense, weights);
  }
  for_each_segment_range(n, ranges, [&](std::size_t r, std::size_t begin, std::size_t end) {
    bool took_all = system != nullptr;
    SegmentJacobian<S> J;
    S step_hint = 0;  // the last segment's step length (integrate_segment)
    failed[r] = end;
    for (std::size_t k = begin; k < end; ++k) {
      SegmentEnd<S>& e = out.ends[k];
      // The same call into either store: the range's share of the shared one, or `dense`.
      // The exact pass measures truncation in the units of the conditions at t_{k+1}, whose
      // V and V' mismatches are scaled by hbar[k + 1] (term_error_sq).
      auto integrate_into = [&]<class Store>(Store* store) {
        return integrate_segment<S, Store>(pb.t[k], pb.h[k], z[k].V, z[k].dV, z[k].ddV, pb.q[k], e,
                                           store, system != nullptr ? &J : nullptr, accuracy,
                                           &step_hint, std::max(pb.h[k], pb.hbar[k + 1]));
      };
      if (!(shared ? integrate_into(&shared->range(r)) : integrate_into(dense))) {
        failed[r] = k;
        return;
      }
      out.rho[k] = (pb.R[k + 1].inverse() * rotation_of(e.q)).log();
      if (took_all) took_all = system->linearise(pb, z, out, k, J);
    }
    linearised[r] = took_all ? 1 : 0;
  });
  for (std::size_t r = 0; r < ranges; ++r) {
    if (failed[r] != segment_range_begin(n, ranges, r + 1)) {
      out.worst_segment = failed[r];
      return;
    }
  }
  if (shared) shared->merge();
  S worst = 0, sum = 0;
  std::size_t segment = 0;  // the segment whose conditions are being added
  auto add = [&](const Vec3<S>& r) {
    const S m = max_abs(r);
    if (m > worst) {
      worst = m;
      out.worst_segment = segment;
    }
    sum += squared_norm(r);
  };
  if (!pb.periodic()) {
    add(pb.start.is_clamped() ? (z[0].V - pb.start.V) * pb.h[0] : z[0].dV * (pb.h[0] * pb.h[0]));
  }
  for (std::size_t k = 0; k < n; ++k) {
    segment = k;
    const SegmentEnd<S>& e = out.ends[k];
    add(out.rho[k]);
    if (k + 1 < n || pb.periodic()) {  // continuity at t_{k+1}, or across the wrap to t_0
      const std::size_t next = k + 1 < n ? k + 1 : 0;
      const S s = pb.hbar[next];
      add((e.V - z[next].V) * s);
      add((e.dV - z[next].dV) * (s * s));
    }
  }
  if (!pb.periodic()) {
    const S hn = pb.h[n - 1];
    const SegmentEnd<S>& last = out.ends[n - 1];
    add(pb.end.is_clamped() ? (last.V - pb.end.V) * hn : last.dV * (hn * hn));
  }
  out.max_residual = worst;
  out.merit = sum;
  out.ok = std::isfinite(sum);
  out.linearised = system != nullptr && out.ok &&
                   std::all_of(linearised.begin(), linearised.end(), [](char c) { return c != 0; });
}

template <class S>
using Mat3e = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vec3e = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec6e = Eigen::Matrix<S, 6, 1>;
template <class S>
using Mat6e = Eigen::Matrix<S, 6, 6>;
template <class S>
using Mat63e = Eigen::Matrix<S, 6, 3>;

template <class S>
Vec3e<S> to_e(const Vec3<S>& v) {
  return Vec3e<S>(v[0], v[1], v[2]);
}
template <class Derived>
Vec3<typename Derived::Scalar> from_e(const Eigen::MatrixBase<Derived>& v) {
  return Vec3<typename Derived::Scalar>{v(0), v(1), v(2)};
}

template <class S>
Mat3e<S> to_e(const Mat3<S>& a) {
  Mat3e<S> r;
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j)
      r(i, j) = a(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  }
  return r;
}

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
    return lu.rcond() > 1e-14;
  }
  /// The solution of block * x = rhs (unscaled), one column or several.
  template <class Rhs>
  auto solve(const Rhs& rhs) const {
    return (col_scale.asDiagonal() * lu.solve(row_scale.asDiagonal() * rhs)).eval();
  }
};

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
      if (!(r.lu.rcond() > 1e-14)) return false;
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

  std::vector<Seg> seg_;
  std::vector<Row> rows_;
  std::vector<Vec3e<S>> dV_;
  CyclicBlockTridiagonal<S> cyclic_;  ///< periodic ends
  std::vector<Vec3e<S>> periodic_rhs_;
  bool factorised_ = false;
};

/// The flat model of the shooting problem: each segment's flow replaced by that of the
/// Euclidean limit (V a quadratic in time, the attitude change its integral; no rotation
/// coupling), so that its Jacobian is M(h) (x) I_3 with M constant. One Newton step of that
/// model on the residual of knot data z (rho_k, e_k = V_k(t_{k+1}) - V_{k+1}, the V' jump f_j
/// = V'_{j-1}(t_j) - V'_j, the end conditions) is, with a_j the change of V_j (at t_n: of the
/// last segment's end velocity, e_{n-1} = 0 for open ends), the classical tridiagonal system
///   (2/h_{j-1}) a_{j-1} + 4 (1/h_{j-1} + 1/h_j) a_j + (2/h_j) a_{j+1}
///     = -f_j + 4 e_{j-1}/h_{j-1} - 6 rho_{j-1}/h_{j-1}^2 + 2 e_j/h_j - 6 rho_j/h_j^2,
/// natural ends (4 a_0 + 2 a_1)/h_0 = V'_0 + 2 e_0/h_0 - 6 rho_0/h_0^2 and
/// (2 a_{n-1} + 4 a_n)/h = -V'_{n-1}(t_n) - 6 rho_{n-1}/h^2, clamped ends a_0 = w0 - V_0 and
/// a_n = w1 - V_{n-1}(t_n); periodic ends the interior rows at every knot j = 0..n-1 across
/// the wrap (a_n = a_0, a cyclic system). Each segment's V', V'' then change by
///   b_k = -(4 a_k + 2 a_{k+1})/h + 2 e_k/h - 6 rho_k/h^2,
///   c_k = 12 rho_k/h^3 + 6 (a_k + a_{k+1} - e_k)/h^2,
/// the solution of h a + h^2 b/2 + h^3 c/6 = -rho_k (attitude) and a + h b + h^2 c/2 =
/// a_{k+1} - e_k (velocity). The system is diagonally dominant by a factor of 2 (no pivoting).
///
/// Two uses. The flat warm start is this step from z = 0, whose residual is rho_k = -theta_k,
/// theta_k = log(R_k^T R_{k+1}) the principal chord (the right-hand sides become the classical
/// 6 theta/h^2 terms): the C^2 cubic spline of the flat limit in each knot's body coordinates,
/// exact for keyframes on one geodesic traversed at constant speed and first-order accurate
/// in the angle otherwise. And the refinement of the rotation-vector start (warm_start.hpp):
/// one model step on its integrated residual contracts it by about 4 (0.5 rad walks).
/// `rho`, `V_end`, `dV_end`: per segment, the rotation residual and V, V' at its end.
template <class S>
void flat_model_step(const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                     std::span<const Vec3<S>> rho, std::span<const Vec3<S>> V_end,
                     std::span<const Vec3<S>> dV_end) {
  const std::size_t n = pb.segments();
  const bool periodic = pb.periodic();
  auto next = [&](std::size_t k) { return k + 1 < n ? k + 1 : 0; };
  std::vector<Vec3<S>> e(n);  // V jumps at the segment ends (0 at an open t_n)
  for (std::size_t k = 0; k < n; ++k)
    e[k] = k + 1 < n || periodic ? V_end[k] - z[next(k)].V : Vec3<S>{};
  // Rows l a_{j-1} + d a_j + u a_{j+1} = r_j: the interior row of knot j between segments
  // `left` and `right`.
  auto interior = [&](std::size_t left, std::size_t right, std::size_t j, S& l, S& d, S& u) {
    const S hl = pb.h[left], hr = pb.h[right];
    l = 2 / hl;
    d = 4 * (1 / hl + 1 / hr);
    u = 2 / hr;
    return Vec3<S>(z[j].dV - dV_end[left]) + (4 / hl) * e[left] - (6 / (hl * hl)) * rho[left] +
           (2 / hr) * e[right] - (6 / (hr * hr)) * rho[right];
  };
  std::vector<Vec3<S>> a(n + 1);
  if (periodic) {
    using Block = typename CyclicBlockTridiagonal<S>::Block;
    std::vector<Block> L(n), D(n), U(n);
    std::vector<typename CyclicBlockTridiagonal<S>::Vector> r(n);
    for (std::size_t j = 0; j < n; ++j) {
      S l, d, u;
      r[j] = to_e(interior(j == 0 ? n - 1 : j - 1, j, j, l, d, u));
      L[j] = Block::Identity() * l;
      D[j] = Block::Identity() * d;
      U[j] = Block::Identity() * u;
    }
    CyclicBlockTridiagonal<S> cyclic;
    cyclic.factorise(L, D, U);  // diagonally dominant: never singular
    cyclic.solve(r);
    for (std::size_t j = 0; j < n; ++j)
      a[j] = from_e(r[j]);
    a[n] = a[0];
  } else {
    // Thomas algorithm on l_j a_{j-1} + d_j a_j + u_j a_{j+1} = r_j.
    std::vector<S> l(n + 1, 0), d(n + 1, 0), u(n + 1, 0);
    std::vector<Vec3<S>> r(n + 1);
    if (pb.start.is_clamped()) {
      d[0] = 1;
      r[0] = pb.start.V - z[0].V;
    } else {
      const S h = pb.h[0];
      d[0] = 4 / h;
      u[0] = 2 / h;
      r[0] = z[0].dV + (2 / h) * e[0] - (6 / (h * h)) * rho[0];
    }
    for (std::size_t j = 1; j < n; ++j)
      r[j] = interior(j - 1, j, j, l[j], d[j], u[j]);
    if (pb.end.is_clamped()) {
      d[n] = 1;
      r[n] = pb.end.V - V_end[n - 1];
    } else {
      const S h = pb.h[n - 1];
      l[n] = 2 / h;
      d[n] = 4 / h;
      r[n] = -dV_end[n - 1] - (6 / (h * h)) * rho[n - 1];
    }
    for (std::size_t j = 1; j <= n; ++j) {
      const S m = l[j] / d[j - 1];
      d[j] -= m * u[j - 1];
      r[j] -= m * r[j - 1];
    }
    a[n] = r[n] / d[n];
    for (std::size_t j = n; j-- > 0;)
      a[j] = (r[j] - u[j] * a[j + 1]) / d[j];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const S h = pb.h[k];
    z[k].V += a[k];
    z[k].dV += (S(2) * e[k] - S(4) * a[k] - S(2) * a[k + 1]) / h - (6 / (h * h)) * rho[k];
    z[k].ddV += (12 / (h * h * h)) * rho[k] + (6 / (h * h)) * (a[k] + a[k + 1] - e[k]);
  }
}

/// The flat spline's knot data: flat_model_step from z = 0 (above).
template <class S>
std::vector<KnotData<S>> flat_warm_start(const ShootingProblem<S>& pb) {
  const std::size_t n = pb.segments();
  std::vector<Vec3<S>> minus_theta(n), zero(n);
  for (std::size_t k = 0; k < n; ++k)
    minus_theta[k] = -(pb.R[k].inverse() * pb.R[k + 1]).log();
  std::vector<KnotData<S>> z(n);
  flat_model_step<S>(pb, z, minus_theta, zero, zero);
  return z;
}

/// The loosest flow tolerance damped_newton uses, far from the solution.
template <class S>
inline constexpr S kLooseTaylorTolerance = S(1e-6);
/// The variational equation's tolerance in damped_newton's linearisations (see
/// kJacobianTolerance): 1e-3 leaves a Jacobian error of about 3e-3 relative, below the error
/// of a Jacobian reused from an earlier iterate, at 30 % less cost per linearised pass than
/// 1e-6 (n = 100, 0.5 rad walks; docs/benchmarks.md).
template <class S>
inline constexpr S kNewtonJacobianTolerance = S(1e-3);
/// A trial is integrated with the flow tolerance kFlowToleranceFactor times its predicted
/// residual. The next Newton step inherits the residual's truncation error: with a factor of
/// 1e-3 it was a quarter of the next residual, which made chord steps look like they
/// contracted by 0.04-0.2 when with accurate residuals they contract by 2e-3-7e-3
/// (docs/benchmarks.md). The first trial's prediction uses kFirstContraction.
template <class S>
inline constexpr S kFlowToleranceFactor = S(1e-4);
/// The contraction damped_newton assumes for its first step, to set that trial's flow
/// tolerance. Newton's first step from the refined start contracts by about 1e-3 (0.5 rad
/// walks: 0.013 to 1.3e-5); a guess of 1e-2 integrated it 10 times too loosely, and its
/// truncation error then left the next step at 8e-8 instead of 2e-8, and so a step more.
template <class S>
inline constexpr S kFirstContraction = S(1e-3);
/// The flow tolerance of damped_newton's first, linearised pass (its residual is not known
/// yet): its truncation error, up to about twice it, is about 2 % of the next residual from a
/// start as good as the refined rotation-vector one (residual about 1e-2, the next about
/// 1e-5; warm_start.hpp).
template <class S>
inline constexpr S kStartFlowTolerance = S(1e-7);

/// The stagnation guard of damped_newton: past SplineOptions::max_iterations a solve goes on
/// while its residual fell by kGuardContraction over the last kGuardWindow steps. A converging
/// chord iteration contracts by 1e-2 or better a step, a linear one near a nearly singular
/// Jacobian by 0.1-0.5 (issue 20's 40-keyframe set: 4.7e-8 to 5.6e-9 in its 51st step); a
/// stagnating one, whose line search halves its steps, by 1 - 1e-4 lambda (Armijo). 10 over 3
/// steps (0.46 a step) keeps the first two going and stops the third; the residual then bounds
/// the steps taken: 3 log10(r_start / tolerance) past the budget.
inline constexpr int kGuardWindow = 3;
template <class S>
inline constexpr S kGuardContraction = S(0.1);

/// How damped_newton's step count SplineOptions::max_iterations ends a solve: as a guard
/// against stagnation (past it the iteration goes on while its residual still contracts by
/// kGuardContraction over kGuardWindow steps), or as a cap (a trial from a start that may be
/// abandoned for another: a continuation stage, a re-solve from a previous spline, a polish
/// of the energy descent).
enum class NewtonBudget { guard, cap };

/// Newton's method on the shooting residual, with the Jacobian reused while it serves
/// (chord steps) and the flow integrated only as accurately as the iteration needs.
///
/// - Jacobian: `system` is linearised during a shot (linearise(), see shoot) and gives steps
///   for the residual of any later shot (direction()). A step with an older linearisation is
///   a chord step, which converges linearly at a rate of order |z - z_lin| (the Jacobian's
///   change since). Integrating with the variational equation costs 3-7 plain passes (more
///   at loose flow tolerances), so the trial is integrated with it only when the last step
///   contracted the residual by less than a factor kRefresh = 0.01 and one more chord step at
///   that rate would not reach the tolerance (a chord step at 2e-2 finished the n = 1000,
///   0.1 rad walk, where a refresh cost a linearised pass at full accuracy), or when a chord
///   step failed (then the current point is linearised and the step repeated with a line
///   search).
/// - Line search: full steps when they reduce the sum of squares of the scaled residual
///   enough (Armijo, c = 1e-4), halving otherwise, with a Jacobian taken at the current point.
/// - Accuracy: the start is integrated with kStartFlowTolerance, a trial with the flow
///   tolerance kFlowToleranceFactor (1e-4) times its predicted residual (the current one
///   times the last contraction, at most 1e-2; kFirstContraction for the first), between
///   kTaylorTolerance and kLooseTaylorTolerance, so the truncation error never decides the
///   comparison of merits nor spoils the next step. The trial predicted to be the last
///   (below a tenth of the tolerance) is integrated at
///   kTaylorTolerance, storing its steps (the dense output). The iteration stops only on a
///   residual computed at kTaylorTolerance: the final residual is the exact one.
/// @return the number of steps taken; `residual` receives the final max-norm of the scaled
///         residual; on failure `worst_segment` (if given) the segment named in the message.
/// - Budget: past opt.max_iterations steps, a `guard` budget goes on while the residual fell by
///   kGuardContraction over the last kGuardWindow steps (a converging iteration is not cut off;
///   a stagnating one stops), a `cap` stops there.
/// @throws rcubic::convergence_error if the tolerance is not reached within the budget,
///         the line search fails (the residual stagnates, e.g. below what the precision can
///         resolve), the Newton system is singular, or the start cannot be integrated. The
///         message names the segment with the largest residual.
template <class S, class System>
int damped_newton(const char* who, const ShootingProblem<S>& pb, std::vector<KnotData<S>>& z,
                  const SplineOptions& opt, StepStore<S>& dense, System& system, S& residual,
                  std::size_t* worst_segment = nullptr, NewtonBudget budget = NewtonBudget::guard) {
  constexpr S kRefresh = S(0.01);
  const S tol = static_cast<S>(opt.tolerance);
  const auto threads = static_cast<unsigned>(opt.threads);
  System* none = nullptr;
  Shot<S> cur, trial;
  auto accuracy_for = [&](S predicted) {
    FlowAccuracy<S> a;
    a.taylor = std::clamp(kFlowToleranceFactor<S> * predicted, kTaylorTolerance<S>,
                          kLooseTaylorTolerance<S>);
    a.jacobian = kNewtonJacobianTolerance<S>;
    return a;
  };
  // The dense output's room, from the counts of the pass before: the exact pass takes about
  // a third more steps and coefficients than one at 1e-12 (0.5 rad walks, n = 100 and 1000:
  // 299 -> 399 and 2999 -> 3998 steps), so half again is reserved (with an eighth, as before,
  // the store was reallocated and copied in the exact pass).
  auto reserve_dense = [&](const Shot<S>& like) {
    std::size_t steps = 0, coefs = 0;
    for (const SegmentEnd<S>& e : like.ends) {
      steps += e.steps;
      coefs += e.coefs;
    }
    dense.clear();
    dense.reserve(steps + steps / 2 + 4, coefs + coefs / 2 + 64);
  };
  int it = 0;
  auto fail = [&](const std::string& why) {
    std::ostringstream os;
    os.precision(3);
    os << who << ": Newton's method stopped after " << it << " iterations with residual "
       << cur.max_residual << " > tolerance " << opt.tolerance << ": " << why;
    if (pb.segments() > 1) {
      os << "; the largest residual is at segment " << cur.worst_segment
         << " [t = " << pb.t[cur.worst_segment] << ", " << pb.t[cur.worst_segment + 1]
         << "]: insert a keyframe inside it or respace the times around it";
    }
    if (worst_segment != nullptr) *worst_segment = cur.worst_segment;
    throw convergence_error(os.str(), it, static_cast<double>(cur.max_residual));
  };
  // The start, linearised, at kStartFlowTolerance (its residual is not known yet).
  FlowAccuracy<S> start_accuracy;
  start_accuracy.taylor = kStartFlowTolerance<S>;
  start_accuracy.jacobian = kNewtonJacobianTolerance<S>;
  shoot(pb, z, cur, &system, nullptr, start_accuracy, threads);
  if (!cur.ok) {
    throw convergence_error(std::string(who) + ": the warm start cannot be integrated", 0,
                            static_cast<double>(cur.max_residual));
  }
  // A start near the solution has a residual at the start pass's noise floor: measure it
  // again at the accuracy that residual calls for, so that an exact start (keyframes on one
  // geodesic at constant speed, or a spline rescaled in time) takes no Newton step.
  for (int k = 0; k < 3 && cur.ok && cur.max_residual > tol &&
                  cur.max_residual <= S(100) * kStartFlowTolerance<S>;
       ++k) {
    const S before = cur.max_residual;
    shoot(pb, z, cur, &system, nullptr, accuracy_for(before), threads);
    if (!(cur.max_residual < S(0.1) * before)) break;  // a real residual, not noise
  }
  if (!cur.ok) {
    throw convergence_error(std::string(who) + ": the warm start cannot be integrated", 0,
                            static_cast<double>(cur.max_residual));
  }
  // history[k]: the residual after k steps (the guard's window).
  std::vector<S> history{cur.max_residual};
  auto contracting = [&] {
    return budget == NewtonBudget::guard && it >= kGuardWindow &&
           cur.max_residual <=
               kGuardContraction<S> * history[static_cast<std::size_t>(it - kGuardWindow)];
  };
  bool linearised_here = cur.linearised;  // the system's Jacobian is at z
  bool have_dense = false;                // `dense` holds the integration at z
  S rate = kFirstContraction<S>;          // the last contraction r_new / r_old
  std::vector<KnotData<S>> dz, zt(z.size());
  auto try_step = [&](S lambda, bool linearise, const FlowAccuracy<S>& acc) {
    for (std::size_t k = 0; k < z.size(); ++k) {
      zt[k] = KnotData<S>{z[k].V + lambda * dz[k].V, z[k].dV + lambda * dz[k].dV,
                          z[k].ddV + lambda * dz[k].ddV};
    }
    const bool store = acc.exact();
    if (store) reserve_dense(cur);
    shoot(pb, zt, trial, linearise ? &system : none, store ? &dense : nullptr, acc, threads);
    return trial.ok && trial.merit <= (1 - S(1e-4) * lambda) * cur.merit;
  };
  while (!(cur.exact && cur.max_residual <= tol)) {
    if (it >= opt.max_iterations && !contracting()) {
      fail(budget == NewtonBudget::cap
               ? "iteration limit reached"
               : "iteration limit reached, and the residual no longer contracts (by less than a "
                 "factor " +
                     std::to_string(static_cast<int>(1 / kGuardContraction<double>)) +
                     " over the last " + std::to_string(kGuardWindow) + " steps)");
    }
    const S r = cur.max_residual;
    if (r <= tol) {  // met at a loose accuracy: confirm at the exact one
      reserve_dense(cur);
      shoot(pb, z, cur, none, &dense, FlowAccuracy<S>{}, threads);
      have_dense = true;
      if (!cur.ok) fail("the solution cannot be integrated at full accuracy");
      // This pass did not touch the system: its Jacobian is still the one it held at z. (If
      // the exact residual is just above tol, the iteration goes on from there; reading the
      // pass's own `linearised` flag here reported that case as a singular Newton system.)
      cur.linearised = linearised_here;
      continue;
    }
    const S predicted = r * std::min(rate, S(1e-2));
    const FlowAccuracy<S> acc =
        predicted <= S(0.1) * tol ? FlowAccuracy<S>{} : accuracy_for(predicted);
    const bool refresh = !linearised_here && rate > kRefresh && r * rate > tol;
    if (!cur.linearised && linearised_here) fail("the Newton system is singular");
    if (!system.direction(pb, z, cur, dz)) {
      if (linearised_here) fail("the Newton system is singular");
      shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);  // retry with a fresh Jacobian
      linearised_here = true;
      if (!cur.linearised || !system.direction(pb, z, cur, dz))
        fail("the Newton system is singular");
    }
    bool accepted = try_step(1, refresh, acc);
    bool linearised_trial = refresh && trial.linearised;
    if (!accepted && !linearised_here) {
      // The chord step failed: linearise at z, and take Newton steps with a line search.
      shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);
      linearised_here = true;
      if (!cur.linearised || !system.direction(pb, z, cur, dz))
        fail("the Newton system is singular");
      accepted = try_step(1, false, acc);
      linearised_trial = false;
    }
    S lambda = 1;
    for (int tries = 1; tries < 40 && !accepted; ++tries) {
      if (linearised_trial) {  // the system now holds the rejected trial's Jacobian
        shoot(pb, z, cur, &system, nullptr, accuracy_for(r), threads);
        if (!cur.linearised || !system.direction(pb, z, cur, dz))
          fail("the Newton system is singular");
        linearised_trial = false;
      }
      lambda /= 2;
      accepted = try_step(lambda, false, acc);
    }
    if (!accepted) fail("the line search found no decrease (the residual has stagnated)");
    have_dense = acc.exact();
    rate = trial.max_residual / r;
    linearised_here = linearised_trial;
    z.swap(zt);
    std::swap(cur, trial);
    ++it;
    history.push_back(cur.max_residual);
  }
  if (!have_dense) {
    reserve_dense(cur);
    shoot(pb, z, trial, none, &dense, FlowAccuracy<S>{},
          threads);  // the same integration as cur's, repeated
  }
  residual = cur.max_residual;
  return it;
}

}  // namespace rcubic::detail
