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

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <limits>

#include <Eigen/Core>

#include "../../quaternion.hpp"
#include "../../so3.hpp"
#include "../../vec3.hpp"

namespace rcubic::detail {

template <class S>
using Quat = Quaternion<S>;

template <class S>
Quat<S> quat_of(const SO3<S>& r) noexcept {
  return r.unit_quaternion();
}

/// The rotation of q / |q| (q nonzero). The matrix is orthonormal to rounding.
template <class S>
SO3<S> rotation_of(const Quat<S>& q) noexcept {
  return SO3<S>::from_quaternion_unchecked(q);
}

/// Highest order of the series. The cost of a step grows like order^2 and its length like
/// (tol order!)^(1/order), so the cost per unit time flattens out near 20.
inline constexpr int kTaylorMaxOrder = 20;
/// Lowest order at which a step may stop (v_0..v_2 are the initial data).
inline constexpr int kTaylorMinOrder = 4;
/// The flow keeps the last two retained terms of its series below this (in the error measure
/// of `term_error_sq`, in the residual's units in the exact pass). Measured: about 1e-12
/// absolute on V, V', V'' and 1e-13 on x over a unit segment with |V|, |V'|, |V''| ~ 1
/// (tests/test_segment_flow.cpp, against CVODE); the spline's exact residual within 2e-12 of
/// a long double re-integration (tests/test_spline.cpp).
template <class S>
inline constexpr S kTaylorTolerance = S(1e-14) * (std::numeric_limits<S>::epsilon() /
                                                  std::numeric_limits<double>::epsilon());
/// The variational equation is summed only to the order at which the same error measure (in
/// the residual's units in the exact pass, like the flow's) is below this: the Jacobian is then
/// accurate to about 3e-6 relative on unit segments (tested against central differences). It is the
/// default of integrate_segment; the spline's Newton iteration, which reuses Jacobians across
/// iterations, sums it more loosely (kNewtonJacobianTolerance, spline/detail/shooting.hpp).
template <class S>
inline constexpr S kJacobianTolerance = S(1e-6);

/// The truncation tolerances of one integration: the flow's (`kTaylorTolerance` for the final,
/// exact residual and the dense output; looser in early Newton iterations, where the residual
/// is far above it) and the variational equation's.
template <class S>
struct FlowAccuracy {
  S taylor = kTaylorTolerance<S>;
  S jacobian = kJacobianTolerance<S>;
  [[nodiscard]] bool exact() const noexcept { return taylor <= kTaylorTolerance<S>; }
};
/// A segment's first step asks for this times the previous segment's step length. 1.25 rather
/// than 1.5: a longer ask more often runs the series to kTaylorMaxOrder before the length is
/// cut back (2-3 % of a build at n = 100 and 1000, 0.5 and 1 rad walks; neutral at 0.1 rad).
template <class S>
inline constexpr S kStepHintGrowth = S(1.25);
/// A segment needing more steps than this (a diverging Newton trial) counts as failed.
inline constexpr int kMaxStepsPerSegment = 2000;

/// The workspace of one step: V(t0 + s) = sum_k v[k] s^k and q(t0 + s) = sum_k q[k] s^k,
/// k = 0..order, for 0 <= s <= length. q[0] is a unit quaternion. `jacobian_order` <= order is
/// where segment_jacobian truncates the variational series.
template <class S>
struct TaylorStep {
  S t0 = 0;
  S length = 0;
  int order = 0;
  int jacobian_order = 0;
  S scale = 0;  ///< the residual's time scale H of term_error_sq (0: the step's own length)
  std::array<Vec3<S>, kTaylorMaxOrder + 1> v;
  std::array<Quat<S>, kTaylorMaxOrder + 1> q;
};

/// A stored step: its coefficients are coefs[offset .. offset + order] of its StepStore.
template <class S>
struct StepRecord {
  S t0 = 0;
  S length = 0;
  std::uint32_t offset = 0, order = 0;
};

/// One order of a step's polynomials.
template <class S>
struct Coef {
  Vec3<S> v;
  Quat<S> q;
};

/// The steps of one integration of a whole spline, with only the coefficients each step
/// uses, contiguously (about 1 kB per step).
template <class S>
struct StepStore {
  std::vector<StepRecord<S>> steps;
  std::vector<Coef<S>> coefs;

  void clear() noexcept {
    steps.clear();
    coefs.clear();
  }
  void reserve(std::size_t n_steps, std::size_t n_coefs) {
    steps.reserve(n_steps);
    coefs.reserve(n_coefs);
  }
  void append(const TaylorStep<S>& st) {
    steps.push_back(StepRecord<S>{st.t0, st.length, static_cast<std::uint32_t>(coefs.size()),
                                  static_cast<std::uint32_t>(st.order)});
    for (std::size_t k = 0; k <= static_cast<std::size_t>(st.order); ++k)
      coefs.push_back(Coef<S>{st.v[k], st.q[k]});
  }
};

/// One range's share of a StepStore that several threads fill at once (shoot's threaded final
/// pass, shooting.hpp): the range writes its coefficients into the slots [next, end) of the
/// shared store's coefs, sized beforehand, and keeps its step records; past `end` it goes on
/// in `spill` (records from `first_spilled` on point there). Writing into the shared store,
/// instead of into a store of the thread's own that is copied after, matters: those
/// temporary megabytes were freed back to the system and faulted in again on every build
/// (30 times the page faults of a serial build at n = 400, and half the threads' gain).
template <class S>
struct StepRange {
  Coef<S>* slots = nullptr;  ///< the shared store's coefs.data()
  std::uint32_t next = 0, end = 0;
  std::vector<StepRecord<S>> steps;
  std::vector<Coef<S>> spill;
  std::size_t first_spilled = 0;  ///< steps.size() until the slots run out

  void append(const TaylorStep<S>& st) {
    const auto count = static_cast<std::uint32_t>(st.order) + 1;
    if (spill.empty() && end - next >= count) {
      steps.push_back(StepRecord<S>{st.t0, st.length, next, count - 1});
      for (std::size_t k = 0; k < count; ++k)
        slots[next + k] = Coef<S>{st.v[k], st.q[k]};
      next += count;
      return;
    }
    if (spill.empty()) first_spilled = steps.size();
    steps.push_back(
        StepRecord<S>{st.t0, st.length, static_cast<std::uint32_t>(spill.size()), count - 1});
    for (std::size_t k = 0; k < count; ++k)
      spill.push_back(Coef<S>{st.v[k], st.q[k]});
  }
};

/// Fills `store` for `ranges` ranges of segments, in order: store's coefs are resized to its
/// capacity (the caller's reservation) and shared out in proportion to `weights` (the ranges'
/// segment counts); range(r) is then written by one thread each; merge() puts the step
/// records in order and moves the spilled coefficients in. The slots a range leaves unused
/// stay as gaps (the records address their coefficients by offset).
template <class S>
class SharedStepStore {
 public:
  SharedStepStore(StepStore<S>& store, std::span<const std::size_t> weights)
      : store_(store), ranges_(weights.size()) {
    store_.steps.clear();
    store_.coefs.resize(store_.coefs.capacity());
    std::size_t total = 0;
    for (const std::size_t w : weights)
      total += w;
    std::size_t used = 0, begin = 0;
    for (std::size_t r = 0; r < ranges_.size(); ++r) {
      used += weights[r];
      const std::size_t end = total > 0 ? store_.coefs.size() * used / total : 0;
      ranges_[r].slots = store_.coefs.data();
      ranges_[r].next = static_cast<std::uint32_t>(begin);
      ranges_[r].end = static_cast<std::uint32_t>(end);
      begin = end;
    }
  }
  StepRange<S>& range(std::size_t r) noexcept { return ranges_[r]; }

  void merge() {
    store_.coefs.resize(ranges_.empty() ? 0 : ranges_.back().next);
    for (StepRange<S>& r : ranges_) {
      const auto base = static_cast<std::uint32_t>(store_.coefs.size());
      store_.coefs.insert(store_.coefs.end(), r.spill.begin(), r.spill.end());
      for (std::size_t i = 0; i < r.steps.size(); ++i) {
        StepRecord<S> rec = r.steps[i];
        if (!r.spill.empty() && i >= r.first_spilled) rec.offset += base;
        store_.steps.push_back(rec);
      }
    }
  }

 private:
  StepStore<S>& store_;
  std::vector<StepRange<S>> ranges_;
};

/// The solution at a point of a step.
template <class S>
struct FlowPoint {
  Vec3<S> V, dV, ddV;
  Quat<S> q;  ///< not normalised
};

/// V, V', V'' and q at s in [0, length] of a step with coefficients c[0..order] (Horner with
/// derivatives).
template <class S>
FlowPoint<S> evaluate_step(const Coef<S>* c, std::size_t order, S s) noexcept {
  std::size_t k = order;
  Vec3<S> b0 = c[k].v, b1{}, b2{};
  Quat<S> q = c[k].q;
  while (k-- > 0) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + c[k].v;
    q.w = q.w * s + c[k].q.w;
    q.x = q.x * s + c[k].q.x;
    q.y = q.y * s + c[k].q.y;
    q.z = q.z * s + c[k].q.z;
  }
  return FlowPoint<S>{b0, b1, S(2) * b2, q};
}

template <class S>
FlowPoint<S> evaluate_step(const TaylorStep<S>& st, S s) noexcept {
  const auto p = static_cast<std::size_t>(st.order);
  Vec3<S> b0 = st.v[p], b1{}, b2{};
  Quat<S> q = st.q[p];
  for (std::size_t k = p; k-- > 0;) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + st.v[k];
    q.w = q.w * s + st.q[k].w;
    q.x = q.x * s + st.q[k].x;
    q.y = q.y * s + st.q[k].y;
    q.z = q.z * s + st.q[k].z;
  }
  return FlowPoint<S>{b0, b1, S(2) * b2, q};
}

/// int_0^length |V'(s)|^2 ds over a step with coefficients c[0..p], in O(p): along a solution
/// of eq. (2), V'' = V' x V + C with C constant, d|V'|^2/ds = 2 <V', V''> = 2 <C, V'>, so
/// |V'(s)|^2 = |V'(0)|^2 + 2 <C, V(s) - V(0)>. With V = sum v_k s^k and C = 2 v_2 - v_1 x v_0
/// (eq. 2 at s = 0) the integral is L |v_1|^2 + 2 <C, sum_{k>=1} v_k L^{k+1} / (k+1)>, L the
/// step's length (the O(p^2) double sum of the squared polynomial gives the same to the
/// series' truncation error). The sum is taken by Horner's rule, so that no power of L is
/// formed (L^(p+1) overflows for steps longer than about 1e14 when p = 20, although the terms
/// v_k L^k are of the size of V). A negative result, which rounding can give where V' nearly
/// vanishes, is 0; a NaN stays NaN.
template <class S>
S step_energy(const Coef<S>* c, std::size_t p, S length) noexcept {
  const Vec3<S> C = S(2) * c[2].v - cross(c[1].v, c[0].v);
  Vec3<S> rise = c[p].v / static_cast<S>(p + 1);  // int_0^L (V(s) - V(0)) ds / L^2, by Horner
  for (std::size_t k = p - 1; k >= 1; --k)
    rise = rise * length + c[k].v / static_cast<S>(k + 1);
  const S J = length * squared_norm(c[1].v) + S(2) * length * dot(C, rise * length);
  return J < 0 ? S(0) : J;
}

/// The square of the error measure of term k over a step of length s, given s^k:
/// max(k |v_k| s^{k-1} H^2, |q_k| s^k), H = st.scale (the step's own length s if 0). The
/// first is term k's error in V', k v_k s^{k-1}, in the units of the spline's residual, which
/// scales V' mismatches by the square of the knot's time scale (the V term, |v_k| s^k H, is
/// never larger, as s <= H); the second is the attitude term, in radians. In the exact pass
/// (FlowAccuracy::exact) shoot passes H = max(h, hbar) for a segment of length h ending at a
/// knot of time scale hbar; the looser passes take H = s. (Squares, so that choosing a step
/// takes no square roots.) It bounds each step's error, not their sum over a segment's steps:
/// how close the exact residual is to the true one is measured (tests/test_spline.cpp and
/// BM_spline_exact_residual, against long double), not proved.
///
/// Why H: with H = s, max(k |v_k| s^{k+1}, |q_k| s^k) as before, a segment of length h cut
/// into steps of s carried (h/s)^2 times the tolerance into the residual, and over its steps.
/// On the hard irregular walks (speed ratio 10, segments of up to hundreds of steps) the
/// double exact pass at 1e-14 was then off by up to 3.7e-10 from a long double one
/// (walk(1.0, 10, 8) reported 2.4e-11 for a true residual of 2.7e-10, above the default
/// tolerance); with H, by at most 1.3e-12 on the same sets. A 0.5 rad walk's exact pass then
/// takes 8 % more coefficients (1 % more steps), and its build about 6 % more time
/// (docs/benchmarks.md, part 7). The looser passes keep H = s: they only steer Newton, whose
/// stopping test is the exact pass, and with H in them too the build took 19 % more than
/// before H, 13 % more than with H in the exact pass only.
template <class S>
S term_error_sq(const TaylorStep<S>& st, int k, S s, S s_to_k) noexcept {
  const auto uk = static_cast<std::size_t>(k);
  const Quat<S>& q = st.q[uk];
  // k H^2 / s, with H = s (exactly k s) without a scale.
  const S ks = static_cast<S>(k) * (st.scale > 0 ? st.scale * (st.scale / s) : s);
  const S ev = ks * ks * squared_norm(st.v[uk]);
  const S eq = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return s_to_k * s_to_k * std::max(ev, eq);
}

/// The lowest order >= kTaylorMinOrder, and <= st.order, whose last two terms are below tol
/// over st.length (st.order if there is none).
template <class S>
int order_for(const TaylorStep<S>& st, S tol) noexcept {
  const S s = st.length, tol2 = tol * tol;
  S sk = 1;  // s^(k-1)
  for (int k = 1; k < kTaylorMinOrder; ++k)
    sk *= s;
  S prev = term_error_sq(st, kTaylorMinOrder - 1, s, sk);
  for (int k = kTaylorMinOrder; k <= st.order; ++k) {
    sk *= s;
    const S err = term_error_sq(st, k, s, sk);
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
template <class S>
bool taylor_coefficients(const Vec3<S>& V, const Vec3<S>& dV, const Vec3<S>& ddV, const Quat<S>& q0,
                         S max_length, TaylorStep<S>& out,
                         std::type_identity_t<S> tol = kTaylorTolerance<S>) noexcept {
  auto& v = out.v;
  auto& q = out.q;
  v[0] = V;
  v[1] = dV;
  v[2] = S(0.5) * ddV;
  q[0] = q0;
  // The attitude's Cauchy product in structure-of-arrays form, two terms at a time (see
  // below): qc[c][j] is component c (w, x, y, z) of q_j, and vr[c][kTaylorMaxOrder - 1 - i]
  // component c of v_i (reversed, so that v_{k-1-j} runs forward with j). The slots past the last
  // computed term are zero, so a pair may read one term past the sum's end.
  constexpr std::size_t kP = kTaylorMaxOrder;
  std::array<std::array<S, kP + 2>, 4> qc{};
  std::array<std::array<S, kP + 2>, 3> vr{};
  qc[0][0] = q0.w;
  qc[1][0] = q0.x;
  qc[2][0] = q0.y;
  qc[3][0] = q0.z;
  auto reverse_v = [&](std::size_t i) {
    for (std::size_t c = 0; c < 3; ++c)
      vr[c][kP - 1 - i] = v[i][c];
  };
  reverse_v(0);
  reverse_v(1);
  reverse_v(2);
  out.length = max_length;
  S prev_err = 0;
  S Lk = 1;  // max_length^k
  for (int k = 1; k <= kTaylorMaxOrder; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (k >= 3) {
      // eq. (3), m = k - 3: sum_{a+b=m+2, a>=2} a (a-1) v_a x v_b. The terms (a, b) and
      // (b, a) pair up (v_b x v_a = -v_a x v_b), so it is the sum over a > b of
      // (a (a-1) - b (b-1)) v_a x v_b: half the cross products.
      const int m = k - 3;
      Vec3<S> acc{};
      for (int a = m + 2; 2 * a > m + 2; --a) {
        const int b = m + 2 - a;
        acc += static_cast<S>(a * (a - 1) - b * (b - 1)) *
               cross(v[static_cast<std::size_t>(a)], v[static_cast<std::size_t>(b)]);
      }
      v[uk] = acc / static_cast<S>((m + 1) * (m + 2) * (m + 3));
      if (uk < kP) reverse_v(uk);
    }
    // 2 k q_k = sum_{j<k} q_j (0, v_{k-1-j}), with q_j = (w, x, y, z) and v = (a, b, c):
    // q (0, v) = (-(x a + y b + z c), w a + y c - z b, w b + z a - x c, w c + x b - y a).
    // Two partial sums (even and odd j) in the lanes of an Eigen 2-array, so that the
    // products are SIMD on SSE2 already (the attitude is the larger part of the recursion: k
    // products at order k against about k/2 cross products for eq. 3).
    using Pair = Eigen::Array<S, 2, 1>;
    using PairAt = Eigen::Map<const Pair>;
    const S* u0 = vr[0].data() + (kP - uk);  // u0[j] = component 0 of v_{k-1-j}
    const S* u1 = vr[1].data() + (kP - uk);
    const S* u2 = vr[2].data() + (kP - uk);
    Pair aw = Pair::Zero(), ax = Pair::Zero(), ay = Pair::Zero(), az = Pair::Zero();
    for (std::size_t j = 0; j < uk; j += 2) {
      const Pair w = PairAt(&qc[0][j]), x = PairAt(&qc[1][j]), y = PairAt(&qc[2][j]),
                 z = PairAt(&qc[3][j]);
      const Pair a = PairAt(u0 + j), b = PairAt(u1 + j), c = PairAt(u2 + j);
      aw -= x * a + y * b + z * c;
      ax += w * a + (y * c - z * b);
      ay += w * b + (z * a - x * c);
      az += w * c + (x * b - y * a);
    }
    const S f = S(1) / (S(2) * k);
    q[uk] =
        Quat<S>{(aw[0] + aw[1]) * f, (ax[0] + ax[1]) * f, (ay[0] + ay[1]) * f, (az[0] + az[1]) * f};
    qc[0][uk] = q[uk].w;
    qc[1][uk] = q[uk].x;
    qc[2][uk] = q[uk].y;
    qc[3][uk] = q[uk].z;
    if (!isfinite(v[uk]) || !std::isfinite(q[uk].w + q[uk].x + q[uk].y + q[uk].z)) return false;
    out.order = k;
    Lk *= max_length;
    const S err = term_error_sq(out, k, max_length, Lk);
    if (k >= kTaylorMinOrder && err <= tol * tol && prev_err <= tol * tol) return true;
    prev_err = err;
  }
  const int p = kTaylorMaxOrder;
  S s = max_length;
  for (int k = p - 1; k <= p; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    // term_error_sq's V' term k |v_k| H^2 s^(k-1) (H = s without a scale) = tol, solved for s.
    const bool scaled = out.scale > 0;
    const S nv = static_cast<S>(k) * norm(v[uk]) * (scaled ? out.scale * out.scale : S(1));
    if (nv > 0) s = std::min(s, std::pow(tol / nv, S(1) / (scaled ? k - 1 : k + 1)));
    const S nq = q[uk].norm();
    if (nq > 0) s = std::min(s, std::pow(tol / nq, S(1) / k));
  }
  out.length = s;
  return s > 0 && std::isfinite(s);
}

/// The state at the end of a segment.
template <class S>
struct SegmentEnd {
  Vec3<S> V, dV, ddV;
  Quat<S> q;              ///< normalised
  std::size_t steps = 0;  ///< steps taken
  std::size_t coefs = 0;  ///< sum of (order + 1) over them: the dense output's size
};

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

/// Rows (eta, V, V') at the end of a segment, columns (V, V', V'') at its start.
template <class S>
using SegmentJacobian = Eigen::Matrix<S, 9, 9>;

/// Integrates the segment [t0, t0 + h] from (V, V', V'', q0).
/// Steps are of equal length within the segment (the length the coefficients allow,
/// shortened so that a whole number of them fits, then the order lowered to what that length
/// needs) and the last one ends exactly at t0 + h.
/// If `dense` is given (a StepStore, or with Store = StepRange one range of shoot's threaded
/// final pass), the steps are appended to it. If `jacobian` is given, it receives the
/// Jacobian of the segment end (attitude variation eta, V, V') with respect to the knot data
/// (V, V', V''): eq. (4) and eta' = Y - V x eta summed on the same steps, each to its
/// jacobian_order (see kJacobianTolerance). In the exact pass, `residual_scale` is the time
/// scale H of term_error_sq (0: h). Nothing is allocated unless `dense` grows.
/// @return false if a coefficient is not finite or more than kMaxStepsPerSegment are needed.
template <class S, class Store = StepStore<S>>
bool integrate_segment(S t0, S h, Vec3<S> V, Vec3<S> dV, Vec3<S> ddV, Quat<S> q0,
                       SegmentEnd<S>& end, std::type_identity_t<Store>* dense = nullptr,
                       SegmentJacobian<std::type_identity_t<S>>* jacobian = nullptr,
                       const FlowAccuracy<std::type_identity_t<S>>& accuracy = {},
                       std::type_identity_t<S>* step_hint = nullptr,
                       std::type_identity_t<S> residual_scale = 0) {
  TaylorStep<S> st;
  // term_error_sq: the residual's units in the exact pass (the time scale given, else h).
  if (accuracy.exact()) st.scale = residual_scale > 0 ? residual_scale : h;
  Variation<S> var;
  if (jacobian != nullptr) var = Variation<S>::identity();
  std::size_t coefs = 0;
  S done = 0;
  S pieces = 1;
  for (int n = 0; n < kMaxStepsPerSegment; ++n) {
    const S remaining = h - done;
    // After the first step the piece length is known: asking for no more than that stops the
    // series at the order the piece needs (asking for the whole remainder took every step but
    // the last to kTaylorMaxOrder, and then lowered the order: a third of a pass's work).
    // The first step asks for kStepHintGrowth times the step length of the previous segment
    // (`step_hint`), in equal pieces, so that the series need not reach kTaylorMaxOrder to find
    // its length.
    S ask = std::min(remaining, h / pieces);
    if (n == 0 && step_hint != nullptr && *step_hint > 0 && kStepHintGrowth<S> * *step_hint < h)
      ask = h / std::ceil(h / (kStepHintGrowth<S> * *step_hint));
    if (!taylor_coefficients(V, dV, ddV, q0, ask, st, accuracy.taylor)) return false;
    bool last = !(st.length < remaining);
    if (!last) {
      // Equal pieces: the first short step fixes how many the rest of the segment takes.
      if (n == 0) {
        pieces = std::ceil(remaining / st.length * (1 - S(1e-12)));
        if (!(pieces < kMaxStepsPerSegment)) return false;
      }
      st.length = std::min(st.length, h / pieces);
      if (st.length >= remaining * (1 - 1e-12)) {  // the last piece, up to rounding
        st.length = remaining;
        last = true;
      }
      st.order = order_for(st, accuracy.taylor);
    }
    st.t0 = t0 + done;
    coefs += static_cast<std::size_t>(st.order) + 1;
    if (dense != nullptr) dense->append(st);
    if (jacobian != nullptr) {
      st.jacobian_order = order_for(st, accuracy.jacobian);
      var.advance(st);
    }
    const FlowPoint<S> e = evaluate_step(st, st.length);
    V = e.V;
    dV = e.dV;
    ddV = e.ddV;
    q0 = e.q.normalised();
    if (last) {
      if (step_hint != nullptr) *step_hint = h / static_cast<S>(n + 1);
      end = SegmentEnd<S>{V, dV, ddV, q0, static_cast<std::size_t>(n) + 1, coefs};
      if (jacobian != nullptr) {
        for (std::size_t c = 0; c < 3; ++c) {
          for (std::size_t j = 0; j < kColumns; ++j) {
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
