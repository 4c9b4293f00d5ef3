#pragma once
/// @file spline/detail/segment_flow.hpp
/// The flow of one Riemannian cubic segment and its exact linearisation, by a Taylor series
/// method: what the multiple shooting of `rcubic/spline.hpp` needs.
///
/// State: V, V', V'' (eq. 3) and the attitude as a unit quaternion q, scalar first, with
/// x' = x hat(V)  <=>  q' = q (0, V) / 2. Both right-hand sides are polynomial in the state, so
/// the Taylor coefficients at a point follow from Cauchy products, exactly and without stage
/// evaluations (Jorba and Zou's method). With V(t0 + s) = sum v_k s^k, q = sum q_k s^k:
///
///   (m+1)(m+2)(m+3) v_{m+3} = sum_{j=0}^{m} (j+1)(j+2) v_{j+2} x v_{m-j}          (eq. 3)
///   2 k q_k = sum_{j=0}^{k-1} q_j (0, v_{k-1-j})
///
/// The variation Y = dV of eq. (3) obeys eq. (4) with n = 1, Y''' + ad(V) Y'' - ad(V'') Y = 0,
/// i.e. Y''' = Y'' x V + V'' x Y; the attitude variation eta, defined by x_eps = x exp(eps
/// hat(eta)), obeys eta' = Y - V x eta (differentiate x_eps^{-1} x_eps' at eps = 0). Their
/// coefficients, for each of the 9 columns of the Jacobian with respect to (V, V', V'') at the
/// segment start, are
///
///   (m+1)(m+2)(m+3) y_{m+3} = sum_j (j+1)(j+2) (y_{j+2} x v_{m-j} + v_{j+2} x y_{m-j})
///   k eta_k = y_{k-1} - sum_{j=0}^{k-1} v_j x eta_{k-1-j}.
///
/// Why a Taylor method (docs/architecture.md): high order at the cost of O(order^2) cross
/// products, a step size and order chosen from the coefficients themselves, and the dense
/// output needed by spline evaluation for free (the step's polynomials are the solution).
/// The attitude polynomial is normalised wherever it is evaluated, so every x returned is in
/// SO(3) to rounding; the truncation error it carries is that of the series (below
/// `kTaylorTolerance`).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "../../so3.hpp"
#include "../../vec3.hpp"

namespace rcubic::detail {

/// A quaternion, scalar first. Unit quaternions represent rotations; q and -q the same one.
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

inline Quat quat_of(const SO3<double>& r) noexcept {
  const auto q = r.quaternion();
  return Quat{q[0], q[1], q[2], q[3]};
}

/// The rotation of q / |q| (q nonzero). The matrix is orthonormal to rounding.
inline SO3<double> rotation_of(const Quat& q) noexcept {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const double w = q.w / n, x = q.x / n, y = q.y / n, z = q.z / n;
  return SO3<double>::from_orthonormal_unchecked(
      Mat3<double>{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
                    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}});
}

inline Quat normalised(const Quat& q) noexcept {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return Quat{q.w / n, q.x / n, q.y / n, q.z / n};
}

/// Highest order of the series. The cost of a step grows like order^2 and its length like
/// (tol order!)^(1/order), so the cost per unit time flattens out near 20.
inline constexpr int kTaylorMaxOrder = 20;
/// Lowest order at which a step may stop (v_0..v_2 are the initial data).
inline constexpr int kTaylorMinOrder = 4;
/// The flow keeps the last two retained terms of its series below this (in the error measure
/// of `term_error_sq`). Measured: about 1e-12 absolute on V, V', V'' and 1e-13 on x over a unit
/// segment with |V|, |V'|, |V''| ~ 1 (tests/test_segment_flow.cpp, against CVODE).
inline constexpr double kTaylorTolerance = 1e-14;
/// The variational equation is summed only to the order at which the same error measure is
/// below this: the Jacobian is then accurate to about 3e-6 relative on unit segments (tested
/// against central differences). Newton's method needs no more: with a Jacobian error e the
/// residual goes from r to about e r + C r^2, so from the warm start (r ~ 1e-2) it still
/// reaches 1e-10 in the same 2, 3, 4 iterations (0.1, 0.5, 1 rad random walks, n = 10, 100,
/// 1000; bench/bench_spline.cpp) as with 1e-8, at 24 % fewer instructions (callgrind, n = 100,
/// 0.5 rad: 69.0e6 against 90.7e6); 1e-5 saved 9 % more but left residuals near 5e-11, and
/// 1e-4 took an extra iteration.
inline constexpr double kJacobianTolerance = 1e-6;
/// A segment needing more steps than this (a diverging Newton trial) counts as failed.
inline constexpr int kMaxStepsPerSegment = 2000;

/// The workspace of one step: V(t0 + s) = sum_k v[k] s^k and q(t0 + s) = sum_k q[k] s^k,
/// k = 0..order, for 0 <= s <= length. q[0] is a unit quaternion. `jacobian_order` <= order is
/// where segment_jacobian truncates the variational series.
struct TaylorStep {
  double t0 = 0;
  double length = 0;
  int order = 0;
  int jacobian_order = 0;
  std::array<Vec3<double>, kTaylorMaxOrder + 1> v;
  std::array<Quat, kTaylorMaxOrder + 1> q;
};

/// A stored step: its coefficients are coefs[offset .. offset + order] of its StepStore.
struct StepRecord {
  double t0 = 0;
  double length = 0;
  std::uint32_t offset = 0, order = 0;
};

/// One order of a step's polynomials.
struct Coef {
  Vec3<double> v;
  Quat q;
};

/// The steps of one integration of a whole spline, with only the coefficients each step
/// uses, contiguously (about 1 kB per step).
struct StepStore {
  std::vector<StepRecord> steps;
  std::vector<Coef> coefs;

  void clear() noexcept {
    steps.clear();
    coefs.clear();
  }
  void reserve(std::size_t n_steps, std::size_t n_coefs) {
    steps.reserve(n_steps);
    coefs.reserve(n_coefs);
  }
  void append(const TaylorStep& st) {
    steps.push_back(StepRecord{st.t0, st.length, static_cast<std::uint32_t>(coefs.size()),
                               static_cast<std::uint32_t>(st.order)});
    for (std::size_t k = 0; k <= static_cast<std::size_t>(st.order); ++k)
      coefs.push_back(Coef{st.v[k], st.q[k]});
  }
};

/// The solution at a point of a step.
struct FlowPoint {
  Vec3<double> V, dV, ddV;
  Quat q;  ///< not normalised
};

/// V, V', V'' and q at s in [0, length] of a step with coefficients c[0..order] (Horner with
/// derivatives).
inline FlowPoint evaluate_step(const Coef* c, std::size_t order, double s) noexcept {
  std::size_t k = order;
  Vec3<double> b0 = c[k].v, b1{}, b2{};
  Quat q = c[k].q;
  while (k-- > 0) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + c[k].v;
    q.w = q.w * s + c[k].q.w;
    q.x = q.x * s + c[k].q.x;
    q.y = q.y * s + c[k].q.y;
    q.z = q.z * s + c[k].q.z;
  }
  return FlowPoint{b0, b1, 2.0 * b2, q};
}

inline FlowPoint evaluate_step(const TaylorStep& st, double s) noexcept {
  const auto p = static_cast<std::size_t>(st.order);
  Vec3<double> b0 = st.v[p], b1{}, b2{};
  Quat q = st.q[p];
  for (std::size_t k = p; k-- > 0;) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + st.v[k];
    q.w = q.w * s + st.q[k].w;
    q.x = q.x * s + st.q[k].x;
    q.y = q.y * s + st.q[k].y;
    q.z = q.z * s + st.q[k].z;
  }
  return FlowPoint{b0, b1, 2.0 * b2, q};
}

/// int_0^length |V'(s)|^2 ds of a step's polynomial, exactly: with V' = sum a_m s^m,
/// a_m = (m+1) v_{m+1}, it is sum_{i,j} <a_i, a_j> length^{i+j+1} / (i+j+1).
inline double step_energy(const Coef* c, std::size_t p, double length) noexcept {
  std::array<double, static_cast<std::size_t>(2 * kTaylorMaxOrder)>
      powers{};  // length^{k+1} / (k+1), k = 0..2p-2
  double L = length;
  for (std::size_t k = 0; k + 1 < 2 * p; ++k) {
    powers[k] = L / static_cast<double>(k + 1);
    L *= length;
  }
  std::array<Vec3<double>, kTaylorMaxOrder> a{};
  for (std::size_t i = 0; i < p; ++i)
    a[i] = static_cast<double>(i + 1) * c[i + 1].v;
  double sum = 0;
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = 0; j < p; ++j)
      sum += dot(a[i], a[j]) * powers[i + j];
  }
  return sum;
}

/// (w, u) (0, v) = (-u.v, w v + u x v).
inline Quat times_pure(const Quat& q, const Vec3<double>& v) noexcept {
  const Vec3<double> u{q.x, q.y, q.z};
  const Vec3<double> r = q.w * v + cross(u, v);
  return Quat{-dot(u, v), r[0], r[1], r[2]};
}

inline double quat_norm(const Quat& c) noexcept {
  return std::sqrt(c.w * c.w + c.x * c.x + c.y * c.y + c.z * c.z);
}

/// The square of the error measure of term k over a step of length s, given s^k:
/// max(k |v_k| s^{k+1}, |q_k| s^k). The first is |v_k| s^k in radians (an error dV in V moves
/// x by about dV s), times k for V', which the spline's continuity conditions compare; the
/// second is the attitude term. (Squares, so that choosing a step takes no square roots.)
inline double term_error_sq(const TaylorStep& st, int k, double s, double s_to_k) noexcept {
  const auto uk = static_cast<std::size_t>(k);
  const Quat& q = st.q[uk];
  const double ks = static_cast<double>(k) * s;
  const double ev = ks * ks * squared_norm(st.v[uk]);
  const double eq = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return s_to_k * s_to_k * std::max(ev, eq);
}

/// The lowest order >= kTaylorMinOrder, and <= st.order, whose last two terms are below tol
/// over st.length (st.order if there is none).
inline int order_for(const TaylorStep& st, double tol) noexcept {
  const double s = st.length, tol2 = tol * tol;
  double sk = 1;  // s^(k-1)
  for (int k = 1; k < kTaylorMinOrder; ++k)
    sk *= s;
  double prev = term_error_sq(st, kTaylorMinOrder - 1, s, sk);
  for (int k = kTaylorMinOrder; k <= st.order; ++k) {
    sk *= s;
    const double err = term_error_sq(st, k, s, sk);
    if (prev <= tol2 && err <= tol2) return k;
    prev = err;
  }
  return st.order;
}

/// Coefficients at the data (V, V', V'', q0) up to the order the step needs, and the step's
/// length (<= max_length): the step stops at the first order whose last two terms are below
/// kTaylorTolerance over max_length; otherwise it takes kTaylorMaxOrder and the length at
/// which the last two terms reach the tolerance.
/// @return false if a coefficient is not finite.
inline bool taylor_coefficients(const Vec3<double>& V, const Vec3<double>& dV,
                                const Vec3<double>& ddV, const Quat& q0, double max_length,
                                TaylorStep& out) noexcept {
  auto& v = out.v;
  auto& q = out.q;
  v[0] = V;
  v[1] = dV;
  v[2] = 0.5 * ddV;
  q[0] = q0;
  const double tol = kTaylorTolerance;
  out.length = max_length;
  double prev_err = 0;
  double Lk = 1;  // max_length^k
  for (int k = 1; k <= kTaylorMaxOrder; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (k >= 3) {  // eq. (3), m = k - 3
      const int m = k - 3;
      Vec3<double> acc{};
      for (int j = 0; j <= m; ++j) {
        acc += static_cast<double>((j + 1) * (j + 2)) *
               cross(v[static_cast<std::size_t>(j) + 2], v[static_cast<std::size_t>(m - j)]);
      }
      v[uk] = acc / static_cast<double>((m + 1) * (m + 2) * (m + 3));
    }
    Quat acc{0, 0, 0, 0};
    for (int j = 0; j < k; ++j) {
      const Quat t =
          times_pure(q[static_cast<std::size_t>(j)], v[static_cast<std::size_t>(k - 1 - j)]);
      acc.w += t.w;
      acc.x += t.x;
      acc.y += t.y;
      acc.z += t.z;
    }
    const double f = 1.0 / (2.0 * k);
    q[uk] = Quat{acc.w * f, acc.x * f, acc.y * f, acc.z * f};
    if (!isfinite(v[uk]) || !std::isfinite(q[uk].w + q[uk].x + q[uk].y + q[uk].z)) return false;
    out.order = k;
    Lk *= max_length;
    const double err = term_error_sq(out, k, max_length, Lk);
    if (k >= kTaylorMinOrder && err <= tol * tol && prev_err <= tol * tol) return true;
    prev_err = err;
  }
  const int p = kTaylorMaxOrder;
  double s = max_length;
  for (int k = p - 1; k <= p; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const double nv = static_cast<double>(k) * norm(v[uk]);
    if (nv > 0) s = std::min(s, std::pow(tol / nv, 1.0 / (k + 1)));
    const double nq = quat_norm(q[uk]);
    if (nq > 0) s = std::min(s, std::pow(tol / nq, 1.0 / k));
  }
  out.length = s;
  return s > 0 && std::isfinite(s);
}

/// The state at the end of a segment.
struct SegmentEnd {
  Vec3<double> V, dV, ddV;
  Quat q;                 ///< normalised
  std::size_t steps = 0;  ///< steps taken
  std::size_t coefs = 0;  ///< sum of (order + 1) over them: the dense output's size
};

/// 3 x 9 block: component c of column j at [c][j]. The 9 columns are the derivatives with
/// respect to (V, V', V'') at the segment start; columns are contiguous so that the loops
/// over them vectorise.
using Cols = std::array<std::array<double, 9>, 3>;

/// acc += f (a x b) with a a 3 x 9 block, b a vector.
inline void add_cross(Cols& acc, double f, const Cols& a, const Vec3<double>& b) noexcept {
  for (std::size_t j = 0; j < 9; ++j) {
    acc[0][j] += f * (a[1][j] * b[2] - a[2][j] * b[1]);
    acc[1][j] += f * (a[2][j] * b[0] - a[0][j] * b[2]);
    acc[2][j] += f * (a[0][j] * b[1] - a[1][j] * b[0]);
  }
}
/// acc += f (a x b) with a a vector, b a 3 x 9 block.
inline void add_cross(Cols& acc, double f, const Vec3<double>& a, const Cols& b) noexcept {
  for (std::size_t j = 0; j < 9; ++j) {
    acc[0][j] += f * (a[1] * b[2][j] - a[2] * b[1][j]);
    acc[1][j] += f * (a[2] * b[0][j] - a[0] * b[2][j]);
    acc[2][j] += f * (a[0] * b[1][j] - a[1] * b[0][j]);
  }
}

/// The variation along a segment: Y, Y', Y'' (eq. 4) and eta, for the 9 columns.
struct Variation {
  Cols Y{}, dY{}, ddY{}, E{};

  /// At the segment start: Y = dV, Y' = dV', Y'' = dV'' (unit columns), eta = 0.
  static Variation identity() noexcept {
    Variation v;
    for (std::size_t c = 0; c < 3; ++c) {
      v.Y[c][c] = 1;
      v.dY[c][3 + c] = 1;
      v.ddY[c][6 + c] = 1;
    }
    return v;
  }

  /// Advances over one step, summing eq. (4) and eta' = Y - V x eta to st.jacobian_order
  /// with the step's own V coefficients.
  void advance(const TaylorStep& st) noexcept {
    std::array<Cols, kTaylorMaxOrder + 1> y;
    std::array<Cols, kTaylorMaxOrder + 1> eta;
    const auto p = static_cast<std::size_t>(st.jacobian_order);
    const auto& v = st.v;
    y[0] = Y;
    y[1] = dY;
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t j = 0; j < 9; ++j)
        y[2][c][j] = 0.5 * ddY[c][j];
    }
    eta[0] = E;
    for (std::size_t k = 3; k <= p; ++k) {  // eq. (4), m = k - 3
      const std::size_t m = k - 3;
      Cols acc{};
      for (std::size_t j = 0; j <= m; ++j) {
        const auto f = static_cast<double>((j + 1) * (j + 2));
        add_cross(acc, f, y[j + 2], v[m - j]);
        add_cross(acc, f, v[j + 2], y[m - j]);
      }
      const double inv = 1.0 / static_cast<double>((m + 1) * (m + 2) * (m + 3));
      for (auto& row : acc) {
        for (double& x : row)
          x *= inv;
      }
      y[k] = acc;
    }
    for (std::size_t k = 1; k <= p; ++k) {  // eta' = Y - V x eta
      Cols acc = y[k - 1];
      for (std::size_t j = 0; j < k; ++j)
        add_cross(acc, -1.0, v[j], eta[k - 1 - j]);
      const double inv = 1.0 / static_cast<double>(k);
      for (auto& row : acc) {
        for (double& x : row)
          x *= inv;
      }
      eta[k] = acc;
    }
    // Horner at s = length for Y, Y', Y'' and eta.
    const double s = st.length;
    Cols b0 = y[p], b1{}, b2{}, e = eta[p];
    for (std::size_t k = p; k-- > 0;) {
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t j = 0; j < 9; ++j) {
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
      for (std::size_t j = 0; j < 9; ++j)
        ddY[c][j] = 2.0 * b2[c][j];
    }
    E = e;
  }
};

/// Rows (eta, V, V') at the end of a segment, columns (V, V', V'') at its start.
using SegmentJacobian = Eigen::Matrix<double, 9, 9>;

/// Integrates the segment [t0, t0 + h] from (V, V', V'', q0).
/// Steps are of equal length within the segment (the length the coefficients allow,
/// shortened so that a whole number of them fits, then the order lowered to what that length
/// needs) and the last one ends exactly at t0 + h.
/// If `dense` is given, the steps are appended to it. If `jacobian` is given, it receives the
/// Jacobian of the segment end (attitude variation eta, V, V') with respect to the knot data
/// (V, V', V''): eq. (4) and eta' = Y - V x eta summed on the same steps, each to its
/// jacobian_order (see kJacobianTolerance). Nothing is allocated unless `dense` grows.
/// @return false if a coefficient is not finite or more than kMaxStepsPerSegment are needed.
inline bool integrate_segment(double t0, double h, Vec3<double> V, Vec3<double> dV,
                              Vec3<double> ddV, Quat q0, SegmentEnd& end,
                              StepStore* dense = nullptr, SegmentJacobian* jacobian = nullptr) {
  TaylorStep st;
  Variation var;
  if (jacobian != nullptr) var = Variation::identity();
  std::size_t coefs = 0;
  double done = 0;
  double pieces = 1;
  for (int n = 0; n < kMaxStepsPerSegment; ++n) {
    const double remaining = h - done;
    if (!taylor_coefficients(V, dV, ddV, q0, remaining, st)) return false;
    bool last = !(st.length < remaining);
    if (!last) {
      // Equal pieces: the first short step fixes how many the rest of the segment takes.
      if (n == 0) {
        pieces = std::ceil(remaining / st.length);
        if (!(pieces < kMaxStepsPerSegment)) return false;
      }
      st.length = std::min(st.length, h / pieces);
      if (st.length >= remaining * (1 - 1e-12)) {  // the last piece, up to rounding
        st.length = remaining;
        last = true;
      }
      st.order = order_for(st, kTaylorTolerance);
    }
    st.t0 = t0 + done;
    coefs += static_cast<std::size_t>(st.order) + 1;
    if (dense != nullptr) dense->append(st);
    if (jacobian != nullptr) {
      st.jacobian_order = order_for(st, kJacobianTolerance);
      var.advance(st);
    }
    const FlowPoint e = evaluate_step(st, st.length);
    V = e.V;
    dV = e.dV;
    ddV = e.ddV;
    q0 = normalised(e.q);
    if (last) {
      end = SegmentEnd{V, dV, ddV, q0, static_cast<std::size_t>(n) + 1, coefs};
      if (jacobian != nullptr) {
        for (std::size_t c = 0; c < 3; ++c) {
          for (std::size_t j = 0; j < 9; ++j) {
            const auto r = static_cast<Eigen::Index>(c), col = static_cast<Eigen::Index>(j);
            (*jacobian)(r, col) = var.E[c][j];
            (*jacobian)(3 + r, col) = var.Y[c][j];
            (*jacobian)(6 + r, col) = var.dY[c][j];
          }
        }
      }
      return isfinite(V) && isfinite(dV) && isfinite(ddV);
    }
    done += st.length;
  }
  return false;
}

}  // namespace rcubic::detail
