#pragma once
/// @file approx.hpp
/// Closed-form approximants of nearly geodesic Riemannian cubics (Theorems 2, 3 and 4).
///
/// A Riemannian cubic x with Lie quadratic V near the constant D is written
/// V = D + Y1 + Y2/2 + ..., where (with delta absorbed into the data, NOTES.md)
///   Y1 solves the linearised eq. (5) with D fixed:  Y1''' + D x Y1'' = 0,
///      with the initial data Y1(t0) = V(t0) - D, Y1'(t0) = V'(t0), Y1''(t0) = V''(t0);
///   Y2 solves  Y2''' + D x Y2'' = 2 Y1'' x Y1  with zero initial data (eq. 4, n = 2).
/// V^1 = D + Y1 (Theorem 2), V^2 = V^1 + Y2/2 (Theorem 3), and x^ (Theorem 4) is Lemma 1 with
/// the frame of V^2'' and the first-order phase phi^.
///
/// Representation (docs/approximants.md). With F0 = D/d and F0-perp identified with C through
/// F1, F2, the perpendicular parts are complex, ad(F0) is i and e~ is E = e^{-iu}, u = d tau,
/// tau = t - t0. Every term is a polynomial times Phi_k(tau) = tau^k phi_k(-iu), k <= 5
/// (approx/detail/phi_functions.hpp): the paper's L0, L1, M0, M1, M_B (eqs. 11-15) are such
/// combinations with their 1/d^k prefactors cancelled, e.g. M0 = i Phi_3, M1 = i Phi_4, and the
/// term the paper leaves unevaluated is
///   2 d^2 i~ I^2(I(q) e~)(B) = -2 i y2 (Q Phi_2 - 2 Q' Phi_3 + 3 Q'' Phi_4 - 4 Q''' Phi_5),
/// with Q = I(q). Evaluated this way nothing divides by d, so the approximants stay accurate as
/// u -> 0 and for d from 1e-6 to 1e3.

#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <type_traits>

#include "approx/detail/phi_functions.hpp"
#include "error.hpp"
#include "frame.hpp"
#include "lie_quadratic.hpp"
#include "math/complex.hpp"
#include "so3.hpp"

namespace rcubic {

template <class S>
class NearlyGeodesic;

namespace detail {
template <class S>
struct NearlyGeodesicBatch;
/// Times evaluated together by the batch kernels (8 doubles: one AVX-512 register).
inline constexpr std::size_t kLanes = 8;
}  // namespace detail

/// A value with its first derivatives: d[k] is the k-th derivative, k = 0..N-1.
template <class S, int N = 4>
struct Vec3Jet {
  std::array<Vec3<S>, N> d{};
  constexpr const Vec3<S>& operator[](int k) const noexcept {
    return d[static_cast<std::size_t>(k)];
  }
};

/// Estimates returned by NearlyGeodesic::error_estimate.
template <class S>
struct ApproximationError {
  /// |V^2(t) - V^1(t)| = |Y2(t)| / 2: the leading term of |V(t) - V^1(t)| (O(delta^2)), and an
  /// upper estimate of |V(t) - V^2(t)| (which is O(delta^3)).
  S velocity{};
  /// Estimate of ||x(t) - x^(t)||_F, the attitude error of Theorem 4 (O(delta^2)): the
  /// linearised error sqrt(2) |int_{t0}^{t} x^(s) (V^2(s) - Omega^(s)) ds|, with Omega^ the
  /// angular velocity of x^, by composite Gauss-Legendre quadrature.
  S attitude{};
};

/// Thread safety: immutable after construction (every constant is computed by the constructor;
/// evaluation, the batch functions, error_estimate and trusted_horizon are const and write no
/// member, cache or global). One object may be evaluated from any number of threads at once:
/// tests/test_concurrency.cpp checks that under ThreadSanitizer.
template <class S>
class NearlyGeodesic {
 public:
  using Scalar = S;
  using C = detail::Complex<S>;

  /// The approximants of the cubic with initial data `data` at t0 and x(t0) = x0, about the
  /// constant Lie quadratic D.
  /// @throws rcubic::invalid_argument if D is not finite, or if the square of |V(t0)|,
  ///         |V'(t0)|, |V''(t0)|, |D| or |V(t0) - D| overflows S.
  /// @throws rcubic::degenerate_input if d = |D| = 0, or d is so small that the parameters of
  ///         Theorem 2 (B = -Y''(t0)_perp / d^2) overflow.
  constexpr NearlyGeodesic(const LieQuadratic<S>& data, const SO3<S>& x0, const Vec3<S>& D)
      : t0_(data.t0()), x0_(x0), D_(D) {
    if (!isfinite(D)) throw invalid_argument("NearlyGeodesic: D is not finite");
    // Every constant below squares the data (|y2|^2, sqrt(c), the frame at t0); data whose
    // squares overflow S (|v| > 1.3e154 in double) is rejected, as CvodeSolver does.
    if (!(detail::isfinite(squared_norm(data.V0())) && detail::isfinite(squared_norm(data.dV0())) &&
          detail::isfinite(squared_norm(data.ddV0())) && detail::isfinite(squared_norm(D)) &&
          detail::isfinite(squared_norm(data.V0() - D)))) {
      throw invalid_argument(
          "NearlyGeodesic: |V(t0)|^2, |V'(t0)|^2, |V''(t0)|^2, |D|^2 or |V(t0) - D|^2 overflows: "
          "the data is too large for the scalar type");
    }
    d_ = norm(D);
    if (!(d_ > S(0))) {
      throw degenerate_input("NearlyGeodesic: d = |D| = 0; Theorem 2 needs a nonzero D");
    }
    F0_ = D / d_;
    // Complete F0 with the coordinate axis least aligned with it: F0 x F1 = F2, F2 x F0 = F1.
    std::size_t least = 0;
    if (detail::abs(F0_[1]) < detail::abs(F0_[least])) least = 1;
    if (detail::abs(F0_[2]) < detail::abs(F0_[least])) least = 2;
    Vec3<S> axis{};
    axis[least] = S(1);
    const Vec3<S> f1 = axis - dot(axis, F0_) * F0_;
    F1_ = f1 / norm(f1);
    F2_ = cross(F0_, F1_);

    const Vec3<S> Y0 = data.V0() - D;
    c0_ = dot(Y0, F0_);
    c1_ = dot(data.dV0(), F0_);
    c2_ = dot(data.ddV0(), F0_) / S(2);
    c1_half_ = c1_ / S(2);
    c2_third_ = c2_ / S(3);
    y0_ = perp(Y0);
    y1_ = perp(data.dV0());
    y2_ = perp(data.ddV0());
    y2_norm2_ = detail::norm2(y2_);
    // A perpendicular part whose square underflows (|y2| < 1.5e-154 in double) cannot enter
    // Theorem 4, which divides by |y2|^2: it is taken as 0, so that beta() = |B| is 0 exactly
    // when Theorem 4 reports beta = 0.
    if (!(y2_norm2_ > S(0))) y2_ = C{};
    sqrt_c_ = norm(data.ddV0());

    // Theorem 2's own parameters, for users; evaluation does not divide by d (see above).
    b_ = (S(-1) / (d_ * d_)) * y2_;
    a0_ = y0_ - b_;
    a1_ = y1_ + d_ * detail::times_i(b_);
    // |B|^2 too: beta(), rho() and Theorem 4 square B (a finite B = 1e160 gave beta() = inf).
    if (!(detail::isfinite(b_.re) && detail::isfinite(b_.im) && detail::isfinite(a1_.re) &&
          detail::isfinite(a1_.im) && detail::isfinite(detail::norm2(b_)))) {
      throw degenerate_input(
          "NearlyGeodesic: d = |D| = " + std::to_string(static_cast<double>(d_)) +
          " is too small: B = -Y''(t0)_perp / d^2 overflows");
    }

    geodesic_ = is_parallel(data.V0(), data.dV0()) && is_parallel(data.V0(), data.ddV0()) &&
                is_parallel(data.dV0(), data.ddV0());
    V0_ = data.V0();
    dV0_ = data.dV0();
    ddV0_ = data.ddV0();
    beta_zero_ = !(y2_norm2_ > S(0));
    beta_ = detail::sqrt(detail::norm2(b_));
    if (!beta_zero_) {
      S g = detail::atan2(b_.im, b_.re);
      if (g < S(0)) g += S(2) * detail::pi<S>;
      // A tiny negative atan2 plus 2 pi rounds to 2 pi, which is the same angle as 0.
      gamma_ = g < S(2) * detail::pi<S> ? g : S(0);
      rho_ = S(-2) * c2_ / (d_ * d_ * beta_);
    }
    if (!geodesic_ && !beta_zero_) {
      phi_scale_ = sqrt_c_ / (d_ * y2_norm2_);
      phi_k_ = detail::times_i(detail::conj(y1_) * y2_);
      const auto P0 = detail::phi_table(S(0), d_);
      const auto acc0 = accelerations<false>(S(0), P0);
      const auto f0 = try_frame(acc0.X1, acc0.X2);
      if (f0) {
        x_offset_ = x0_ * SO3<S>::from_orthonormal_unchecked(f0->matrix().transpose());
        frame_at_t0_ = true;
      }
    }
  }

  /// As above with the default D = V(t0): the geodesic tangent to the cubic at t0. Then
  /// Y1(t0) = 0, so the perturbation is made of V'(t0) and V''(t0) alone, which are exactly
  /// the quantities that are small for a nearly geodesic cubic (Definition 1).
  /// @throws rcubic::degenerate_input if V(t0) = 0.
  constexpr NearlyGeodesic(const LieQuadratic<S>& data, const SO3<S>& x0)
      : NearlyGeodesic(data, x0, data.V0()) {}

  // --- Theorem 2 parameters -----------------------------------------------------------------
  [[nodiscard]] constexpr S t0() const noexcept { return t0_; }
  [[nodiscard]] constexpr const Vec3<S>& D() const noexcept { return D_; }
  [[nodiscard]] constexpr S d() const noexcept { return d_; }
  [[nodiscard]] constexpr const Vec3<S>& F0() const noexcept { return F0_; }
  [[nodiscard]] constexpr const Vec3<S>& F1() const noexcept { return F1_; }
  [[nodiscard]] constexpr const Vec3<S>& F2() const noexcept { return F2_; }
  [[nodiscard]] constexpr S c0() const noexcept { return c0_; }
  [[nodiscard]] constexpr S c1() const noexcept { return c1_; }
  [[nodiscard]] constexpr S c2() const noexcept { return c2_; }
  [[nodiscard]] constexpr Vec3<S> A0() const noexcept { return lift(a0_); }
  [[nodiscard]] constexpr Vec3<S> A1() const noexcept { return lift(a1_); }
  [[nodiscard]] constexpr Vec3<S> B() const noexcept { return lift(b_); }
  /// beta = |B| (Theorem 4: B = beta (cos gamma, sin gamma) in the basis F1, F2).
  [[nodiscard]] constexpr S beta() const noexcept { return beta_; }
  /// gamma in [0, 2 pi). @throws rcubic::degenerate_input if beta = 0.
  [[nodiscard]] constexpr S gamma() const {
    require_beta("gamma");
    return gamma_;
  }
  /// rho = -2 c2 / (d^2 beta). @throws rcubic::degenerate_input if beta = 0, or so small
  /// against c2 that rho is not representable in S.
  [[nodiscard]] constexpr S rho() const {
    require_beta("rho");
    // rho_ is computed at construction and may be inf for a tiny beta (evaluation never uses
    // it); only this accessor reports that.
    if (!detail::isfinite(rho_)) {
      throw degenerate_input("NearlyGeodesic::rho: -2 c2 / (d^2 beta) overflows (beta too small)");
    }
    return rho_;
  }
  /// True when V, V', V'' at t0 are parallel (a cubically reparameterised geodesic, NOTES.md);
  /// x(t) is then exact.
  [[nodiscard]] constexpr bool is_reparameterised_geodesic() const noexcept { return geodesic_; }

  // --- Theorems 2 and 3 ----------------------------------------------------------------------
  /// V^1(t) (Theorem 2). @throws rcubic::invalid_argument for non-finite t or overflow.
  [[nodiscard]] constexpr Vec3<S> V1(S t) const {
    return finite_or_throw(jet<1, 1>(t, "V1"), t, 1)[0];
  }
  /// V^2(t) (Theorem 3). @throws rcubic::invalid_argument for non-finite t or overflow.
  [[nodiscard]] constexpr Vec3<S> V2(S t) const {
    return finite_or_throw(jet<2, 1>(t, "V2"), t, 1)[0];
  }

  /// V^1 and its derivatives of order 1..3 at t.
  [[nodiscard]] constexpr Vec3Jet<S> V1_jet(S t) const {
    return finite_or_throw(jet<1, 4>(t, "V1_jet"), t);
  }

  /// V^2 and its derivatives of order 1..3 at t (entirely closed form, eqs. 8-15).
  [[nodiscard]] constexpr Vec3Jet<S> V2_jet(S t) const {
    return finite_or_throw(jet<2, 4>(t, "V2_jet"), t);
  }

  /// The perturbation terms themselves: Y1 and Y2 with derivatives of order 0..4.
  /// @throws rcubic::invalid_argument for non-finite t or overflow.
  [[nodiscard]] constexpr Vec3Jet<S, 5> Y1_jet(S t) const {
    const S tau = checked_tau(t, "Y1_jet");
    const auto P = detail::phi_table(tau, d_);
    const Terms w = terms(tau, P);
    return finite_or_throw(Vec3Jet<S, 5>{{lift(y1<0>(w)), lift(y1<1>(w)), lift(y1<2>(w)),
                                          lift(y1<3>(w)), lift(y1<4>(w))}},
                           t);
  }
  [[nodiscard]] constexpr Vec3Jet<S, 5> Y2_jet(S t) const {
    const S tau = checked_tau(t, "Y2_jet");
    const auto P = detail::phi_table(tau, d_);
    const Terms w = terms(tau, P);
    const Accelerations a = y2_accelerations<true>(w, P);
    return finite_or_throw(Vec3Jet<S, 5>{{lift(y2_low<0>(w, P)), lift(y2_low<1>(w, P)), lift(a.a2),
                                          lift(a.a3), lift(a.a4)}},
                           t);
  }

  // --- Theorem 4 -----------------------------------------------------------------------------
  /// phi^(t) of Theorem 4, in the stable form
  ///   phi^ = sqrt(c) / (d |y2|^2) (-|y2|^2 Im Phi_2 + Re(i conj(y1) y2 Phi_1)),
  /// equal to the printed delta (rho^2 + 1)^{1/2} (tau beta + (a11 (cos(gamma - u) - cos gamma)
  /// + a12 (sin(gamma - u) - sin gamma)) / d^2) (docs/approximants.md).
  /// @throws rcubic::degenerate_input if beta = 0 (Theorem 4 divides by beta).
  /// @throws rcubic::invalid_argument for non-finite t or overflow.
  [[nodiscard]] constexpr S phi(S t) const {
    require_beta("phi");
    const S tau = checked_tau(t, "phi");
    const S p = phase(detail::phi_table(tau, d_), 2);
    if (!detail::isfinite(p)) throw_overflow(t);
    return p;
  }

  /// x^(t) of Theorem 4: x^(t) = x(t0) y^(t0)^T y^(t), y^ = R_{phi^} S(V^2'', V^2''').
  /// For a cubically reparameterised geodesic it returns the exact
  /// x(t0) exp(tau V(t0) + tau^2 V'(t0)/2 + tau^3 V''(t0)/6).
  /// @throws rcubic::invalid_argument for non-finite t or overflow.
  /// @throws rcubic::degenerate_input if beta = 0 and the data is not a reparameterised
  ///         geodesic (Theorem 4 divides by beta).
  /// @throws rcubic::undefined_frame if V^2'' and V^2''' are parallel at t or at t0.
  [[nodiscard]] constexpr SO3<S> x(S t) const {
    const S tau = checked_tau(t, "x");
    if (geodesic_) {
      const SO3<S> g = geodesic_x(tau);
      if (!isfinite(g.matrix())) throw_overflow(t);
      return g;
    }
    require_beta("x");
    require_frame_at_t0();
    const auto P = detail::phi_table(tau, d_);
    const Frame<S> f = frame_or_throw(accelerations<false>(tau, P), t);
    const SO3<S> r = rotate(f, P);
    if (!finite_rotation(r)) throw_overflow(t);
    return r;
  }

  /// x^(t), or std::nullopt where x(t) would throw.
  [[nodiscard]] constexpr std::optional<SO3<S>> try_x(S t) const noexcept {
    if (!detail::isfinite(t)) return std::nullopt;
    const S tau = t - t0_;
    if (geodesic_) {
      const SO3<S> g = geodesic_x(tau);
      if (!isfinite(g.matrix())) return std::nullopt;
      return g;
    }
    if (beta_zero_ || !frame_at_t0_) return std::nullopt;
    const auto P = detail::phi_table(tau, d_);
    const auto acc = accelerations<false>(tau, P);
    const auto f = try_frame(acc.X1, acc.X2);
    if (!f) return std::nullopt;
    const SO3<S> r = rotate(*f, P);
    if (!finite_rotation(r)) return std::nullopt;
    return r;
  }

  /// The body angular velocity x^^{-1} x^' of x^ (consistent with x(t), but only O(delta^2)
  /// accurate; V2(t) is the O(delta^3) approximant of the angular velocity).
  /// @throws as x(t).
  [[nodiscard]] constexpr Vec3<S> x_angular_velocity(S t) const {
    const S tau = checked_tau(t, "x_angular_velocity");
    if (geodesic_) {
      const Vec3<S> w = V0_ + tau * dV0_ + (tau * tau / S(2)) * ddV0_;
      if (!isfinite(w)) throw_overflow(t);
      return w;
    }
    require_beta("x_angular_velocity");
    require_frame_at_t0();
    const auto P = detail::phi_table(tau, d_);
    const auto acc = accelerations<true>(tau, P);
    const Frame<S> f = frame_or_throw(acc, t);
    const Vec3<S> w = frame_angular_velocity(f, acc.X3, phase(P, 1));
    if (!isfinite(w)) throw_overflow(t);
    return w;
  }

  /// Error indicators at t (see ApproximationError). The attitude estimate costs about
  /// 5 (1 + |t - t0| max(d, |V(t0)|)) evaluations of x^ and its angular velocity.
  /// @throws as x(t).
  [[nodiscard]] ApproximationError<S> error_estimate(S t) const {
    ApproximationError<S> e;
    e.velocity = norm(Y2_jet(t)[0]) / S(2);
    // Y2's components are checked, but its norm can still overflow (|Y2| ~ 1e154 in double,
    // fuzz finding).
    if (!detail::isfinite(e.velocity)) throw_overflow(t);
    if (geodesic_) return e;  // x(t) is exact
    const S tau = t - t0_;
    const S span = detail::abs(tau) * rotation_rate();
    const S max_panels = S(100000);
    const int panels = static_cast<int>(span < max_panels ? span : max_panels) + 1;
    const S h = tau / S(panels);
    Vec3<S> zeta{};
    for (int p = 0; p < panels; ++p)
      zeta += panel_integral(t0_ + S(p) * h, h, t);
    e.attitude = detail::sqrt(S(2)) * norm(zeta);
    // The quadrature weights vanish at t = t0 and multiply an infinite phi^' for data whose
    // phi^ scale sqrt(c) / (d |y2|^2) overflows: NaN there, as x(t) throws (fuzz finding).
    if (!detail::isfinite(e.attitude)) throw_overflow(t);
    return e;
  }

  /// The largest tau in [0, max_span] (up to one quadrature panel, about a quarter radian of
  /// rotation) such that both error indicators stay below `tol` on [t0, t0 + tau]: where x^
  /// and V^2 can be trusted to `tol`. One pass of the quadrature of error_estimate, so it costs
  /// about 20 evaluations of x^ per radian of rotation. Returns 0 when even the first panel
  /// fails, and max_span for an exact (reparameterised geodesic) x^ whose velocity indicator
  /// stays below tol.
  /// @throws rcubic::invalid_argument unless tol > 0 and max_span >= 0 are finite.
  /// @throws as x(t).
  [[nodiscard]] S trusted_horizon(S tol, S max_span) const {
    if (!(tol > S(0)) || !detail::isfinite(tol)) {
      throw invalid_argument("NearlyGeodesic::trusted_horizon: " + detail::describe("tol", tol));
    }
    if (!(max_span >= S(0)) || !detail::isfinite(max_span)) {
      throw invalid_argument("NearlyGeodesic::trusted_horizon: " +
                             detail::describe("max_span", max_span));
    }
    const S h = S(1) / (S(4) * rotation_rate());
    Vec3<S> zeta{};
    S tau = S(0);
    while (tau < max_span) {
      const S step = max_span - tau < h ? max_span - tau : h;
      const S t_end = t0_ + tau + step;
      if (norm(Y2_jet(t_end)[0]) / S(2) > tol) break;
      if (!geodesic_) {
        zeta += panel_integral(t0_ + tau, step, t_end);
        if (detail::sqrt(S(2)) * norm(zeta) > tol) break;
      }
      tau += step;
    }
    return tau;
  }

  // --- batch evaluation ------------------------------------------------------------------------
  /// V^2 at every t of `t` into `out` (same length), vectorised across t for double
  /// (approx/detail/approx_batch.hpp); the results equal V2(t) to rounding.
  /// @throws as V2(t) for the first bad t; rcubic::invalid_argument if the lengths differ.
  void V2_batch(std::span<const S> t, std::span<Vec3<S>> out) const {
    require_same_length(t.size(), out.size(), "V2_batch");
    if constexpr (std::is_same_v<S, double>) {
      for (std::size_t b = 0; b < t.size(); b += detail::kLanes) {
        const std::size_t n = std::min(detail::kLanes, t.size() - b);
        std::array<S, detail::kLanes> tau{};
        for (std::size_t l = 0; l < detail::kLanes; ++l)
          tau[l] = t[b + (l < n ? l : n - 1)] - t0_;
        std::array<std::array<S, detail::kLanes>, 3> v{};
        for (std::size_t l = 0; l < detail::kLanes; ++l) {
          const Vec3<S> r = detail::NearlyGeodesicBatch<S>::v2_lane(*this, tau[l]);
          v[0][l] = r[0];
          v[1][l] = r[1];
          v[2][l] = r[2];
        }
        for (std::size_t l = 0; l < n; ++l) {
          const Vec3<S> r{v[0][l], v[1][l], v[2][l]};
          const bool in_range = detail::abs(S(0.5) * d_ * tau[l]) < detail::kFastSincosLimit;
          out[b + l] = isfinite(r) && in_range ? r : V2(t[b + l]);
        }
      }
    } else {
      for (std::size_t i = 0; i < t.size(); ++i)
        out[i] = V2(t[i]);
    }
  }

  /// x^ at every t of `t` into `out` (same length), vectorised across t for double; the
  /// results equal x(t) to rounding. @throws as x(t) for the first bad t;
  /// rcubic::invalid_argument if the lengths differ.
  void x_batch(std::span<const S> t, std::span<SO3<S>> out) const {
    require_same_length(t.size(), out.size(), "x_batch");
    if constexpr (std::is_same_v<S, double>) {
      if (geodesic_ || beta_zero_ || !frame_at_t0_) {
        for (std::size_t i = 0; i < t.size(); ++i)
          out[i] = x(t[i]);
        return;
      }
      for (std::size_t b = 0; b < t.size(); b += detail::kLanes) {
        const std::size_t n = std::min(detail::kLanes, t.size() - b);
        std::array<S, detail::kLanes> tau{};
        for (std::size_t l = 0; l < detail::kLanes; ++l)
          tau[l] = t[b + (l < n ? l : n - 1)] - t0_;
        // Stage 1 and stage 2 are separate lane loops (each vectorises; one fused loop does not).
        std::array<std::array<S, detail::kLanes>, 3> x1{}, x2{};
        std::array<S, detail::kLanes> ph{};
        for (std::size_t l = 0; l < detail::kLanes; ++l) {
          Vec3<S> X1, X2;
          detail::NearlyGeodesicBatch<S>::x_stage1(*this, tau[l], X1, X2, ph[l]);
          x1[0][l] = X1[0];
          x1[1][l] = X1[1];
          x1[2][l] = X1[2];
          x2[0][l] = X2[0];
          x2[1][l] = X2[1];
          x2[2][l] = X2[2];
        }
        std::array<std::array<S, detail::kLanes>, 9> m{};
        std::array<S, detail::kLanes> ok{};  // 1 or 0: a double keeps the loop in one type
        for (std::size_t l = 0; l < detail::kLanes; ++l) {
          std::array<S, 9> r{};
          bool lane_ok = false;
          detail::NearlyGeodesicBatch<S>::x_stage2(*this, Vec3<S>{x1[0][l], x1[1][l], x1[2][l]},
                                                   Vec3<S>{x2[0][l], x2[1][l], x2[2][l]}, ph[l], r,
                                                   lane_ok);
          m[0][l] = r[0];  // written out so that the lane loop stays a single loop
          m[1][l] = r[1];
          m[2][l] = r[2];
          m[3][l] = r[3];
          m[4][l] = r[4];
          m[5][l] = r[5];
          m[6][l] = r[6];
          m[7][l] = r[7];
          m[8][l] = r[8];
          ok[l] = lane_ok ? S(1) : S(0);
        }
        for (std::size_t l = 0; l < n; ++l) {
          Mat3<S> r;
          for (std::size_t j = 0; j < 9; ++j)
            r.m[j] = m[j][l];
          const bool in_range = detail::abs(S(0.5) * d_ * tau[l]) < detail::kFastSincosLimit;
          out[b + l] = ok[l] != S(0) && in_range && isfinite(r)
                           ? SO3<S>::from_orthonormal_unchecked(r)
                           : x(t[b + l]);
        }
      }
    } else {
      for (std::size_t i = 0; i < t.size(); ++i)
        out[i] = x(t[i]);
    }
  }

 private:
  friend struct detail::NearlyGeodesicBatch<S>;

  static void require_same_length(std::size_t a, std::size_t b, const char* what) {
    if (a != b) {
      throw invalid_argument(std::string("NearlyGeodesic::") + what + ": " + std::to_string(a) +
                             " times but room for " + std::to_string(b) + " results");
    }
  }

  /// Parallel to within rounding (a zero vector is parallel to everything).
  static constexpr bool is_parallel(const Vec3<S>& a, const Vec3<S>& b) noexcept {
    const S tol = S(16) * std::numeric_limits<S>::epsilon();
    return norm(cross(a, b)) <= tol * norm(a) * norm(b);
  }

  constexpr C perp(const Vec3<S>& v) const noexcept { return C{dot(v, F1_), dot(v, F2_)}; }
  constexpr Vec3<S> lift(C z) const noexcept { return z.re * F1_ + z.im * F2_; }

  constexpr S checked_tau(S t, const char* what) const {
    if (!detail::isfinite(t)) throw_non_finite_t(what, t);
    return t - t0_;
  }
  [[noreturn]] static void throw_non_finite_t(const char* what, S t) {
    throw invalid_argument(std::string("NearlyGeodesic::") + what + ": " +
                           detail::describe("t", t) + " is not finite");
  }
  [[noreturn]] void throw_overflow(S t) const {
    throw invalid_argument("NearlyGeodesic: the approximant overflows at " +
                           detail::describe("t", t) +
                           " (t0 = " + std::to_string(static_cast<double>(t0_)) +
                           "): |t - t0| or the data is too large for the scalar type");
  }
  /// j, after checking its first `used` entries (the others are not computed).
  template <int N>
  constexpr const Vec3Jet<S, N>& finite_or_throw(const Vec3Jet<S, N>& j, S t, int used = N) const {
    for (int k = 0; k < used; ++k) {
      if (!isfinite(j[k])) throw_overflow(t);
    }
    return j;
  }
  constexpr void require_beta(const char* what) const {
    if (beta_zero_) throw_beta_zero(what);
  }
  [[noreturn]] static void throw_beta_zero(const char* what) {
    throw degenerate_input(std::string("NearlyGeodesic::") + what +
                           ": beta = |B| = 0 (V''(t0) is parallel to D), Theorem 4 divides by "
                           "beta; the data is not a reparameterised geodesic either");
  }
  constexpr void require_frame_at_t0() const {
    if (!frame_at_t0_) {
      throw undefined_frame(
          "NearlyGeodesic: the frame S(V^2''(t0), V^2'''(t0)) of Theorem 4 is undefined");
    }
  }

  /// What every evaluation at tau shares, computed once per t.
  struct Terms {
    S tau{}, q{}, dq{};
    std::array<S, 4> Q{};  ///< Q = I(q) and its derivatives Q' = q, Q'', Q'''
    C Ey2{};               ///< E y2, the perpendicular part of Y1''
    C z{}, dz{};           ///< the perpendicular parts of Y1 and Y1'
  };

  constexpr Terms terms(S tau, const detail::PhiTable<S>& P) const noexcept {
    Terms w;
    w.tau = tau;
    w.q = c0_ + tau * (c1_ + tau * c2_);
    w.dq = c1_ + S(2) * c2_ * tau;
    w.Q = {tau * (c0_ + tau * (c1_half_ + tau * c2_third_)), w.q, w.dq, S(2) * c2_};
    w.Ey2 = P.P[0] * y2_;
    w.z = y0_ + tau * y1_ + P.P[2] * y2_;
    w.dz = y1_ + P.P[1] * y2_;
    return w;
  }

  /// A vector as f F0 + v, v in F0-perp (complex): sums are formed in this split form and
  /// lifted to E^3 once.
  struct Split {
    S f{};
    C v{};
    friend constexpr Split operator+(Split a, Split b) noexcept { return {a.f + b.f, a.v + b.v}; }
    friend constexpr Split operator*(S s, Split a) noexcept { return {s * a.f, s * a.v}; }
  };
  constexpr Vec3<S> lift(const Split& a) const noexcept { return a.f * F0_ + lift(a.v); }

  /// Y1^{(K)} (Theorem 2): F0 part q^{(K)}, perpendicular part z^{(K)} with
  /// z = y0 + tau y1 + Phi_2 y2, z' = y1 + Phi_1 y2, z'' = E y2, z''' = -i d E y2, ...
  template <int K>
  constexpr Split y1(const Terms& w) const noexcept {
    static_assert(K >= 0 && K <= 4);
    if constexpr (K == 0) return {w.q, w.z};
    if constexpr (K == 1) return {w.dq, w.dz};
    if constexpr (K == 2) return {S(2) * c2_, w.Ey2};
    if constexpr (K == 3) return {S(0), (-d_) * detail::times_i(w.Ey2)};
    if constexpr (K == 4) return {S(0), (-d_ * d_) * w.Ey2};
  }

  /// f2^{(3-m)}, m = 0..3 (Theorem 3, eq. 8 in Phi form; docs/approximants.md):
  ///   2 Im(conj(y2) [(y0 + tau y1) conj(Phi_m) - m y1 conj(Phi_{m+1})])
  ///   - 2 |y2|^2 (tau Im Phi_{m+1} - (m+1) Im Phi_{m+2}).
  constexpr S f2(int m, const Terms& w, const detail::PhiTable<S>& P) const noexcept {
    const auto um = static_cast<std::size_t>(m);
    const C a =
        (y0_ + w.tau * y1_) * detail::conj(P.P[um]) - S(m) * (y1_ * detail::conj(P.P[um + 1]));
    return S(2) * (detail::conj(y2_) * a).im -
           S(2) * y2_norm2_ * (w.tau * P.P[um + 1].im - S(m + 1) * P.P[um + 2].im);
  }

  /// v2^{(2-m)}, m = 0..2 (Theorem 3, eq. 9 in Phi form):
  ///   4 c2 i (y0 Phi_{m+1} + y1 Phi_{m+2} + y2 (tau Phi_{m+2} - (m+2) Phi_{m+3}))
  ///   - 2 i y2 sum_k (-1)^k binom(m+k-1, k) Q^{(k)} Phi_{m+k}.
  constexpr C v2(int m, const Terms& w, const detail::PhiTable<S>& P) const noexcept {
    const auto um = static_cast<std::size_t>(m);
    const auto& Ph = P.P;
    const C poly =
        y0_ * Ph[um + 1] + y1_ * Ph[um + 2] + y2_ * (w.tau * Ph[um + 2] - S(m + 2) * Ph[um + 3]);
    C sum = w.Q[0] * Ph[um];
    if (m > 0) {  // binom(m+k-1, k): 1 for m = 1, k + 1 for m = 2 (0 for m = 0 and k > 0)
      const S b1 = m == 1 ? S(1) : S(2), b2 = m == 1 ? S(1) : S(3), b3 = m == 1 ? S(1) : S(4);
      sum = sum - (b1 * w.Q[1]) * Ph[um + 1] + (b2 * w.Q[2]) * Ph[um + 2] -
            (b3 * w.Q[3]) * Ph[um + 3];
    }
    return S(4) * c2_ * detail::times_i(poly) - S(2) * detail::times_i(y2_ * sum);
  }

  /// Y2 and Y2' (K = 0, 1).
  template <int K>
  constexpr Split y2_low(const Terms& w, const detail::PhiTable<S>& P) const noexcept {
    static_assert(K == 0 || K == 1);
    return {f2(3 - K, w, P), v2(2 - K, w, P)};
  }

  /// Orders 2, 3 and (if Fourth) 4 of a perturbation term, or of V^2.
  struct Accelerations {
    Split a2, a3, a4;
  };

  /// Y2'' (closed form), Y2''' and Y2'''' (from the ODE Y2''' = -D x Y2'' + R with
  /// R = 2 Y1'' x Y1: R_F0 = 2 Im(conj(E y2) z), R_perp = 4 c2 i z - 2 q i E y2), sharing v2''.
  template <bool Fourth>
  constexpr Accelerations y2_accelerations(const Terms& w,
                                           const detail::PhiTable<S>& P) const noexcept {
    Accelerations a;
    const C v2pp = v2(0, w, P);
    const C conj_Ey2 = detail::conj(w.Ey2);
    const C R_perp = S(4) * c2_ * detail::times_i(w.z) - S(2) * w.q * detail::times_i(w.Ey2);
    const C v2ppp = R_perp - d_ * detail::times_i(v2pp);
    a.a2 = {f2(1, w, P), v2pp};
    a.a3 = {S(2) * (conj_Ey2 * w.z).im, v2ppp};
    if constexpr (Fourth) {
      // f2'''' = 2 Im(conj((E y2)') z + conj(E y2) z'), (E y2)' = -i d E y2
      const S f4 = S(2) * (detail::conj((-d_) * detail::times_i(w.Ey2)) * w.z + conj_Ey2 * w.dz).im;
      const C dR_perp = S(4) * c2_ * detail::times_i(w.dz) - S(2) * w.dq * detail::times_i(w.Ey2) -
                        S(2) * w.q * d_ * w.Ey2;
      a.a4 = {f4, dR_perp - d_ * detail::times_i(v2ppp)};
    }
    return a;
  }

  /// V^2'', V^2''' (and V^2'''' if Fourth) at tau: the X1, X2 (X3) of Theorem 4.
  struct FrameInputs {
    Vec3<S> X1, X2, X3;
  };
  template <bool Fourth>
  constexpr FrameInputs accelerations(S tau, const detail::PhiTable<S>& P) const noexcept {
    const Terms w = terms(tau, P);
    const Accelerations a = y2_accelerations<Fourth>(w, P);
    FrameInputs x;
    x.X1 = lift(y1<2>(w) + S(0.5) * a.a2);
    x.X2 = lift(y1<3>(w) + S(0.5) * a.a3);
    if constexpr (Fourth) x.X3 = lift(y1<4>(w) + S(0.5) * a.a4);
    return x;
  }

  /// V^Order (Order 1 or 2) with its first N - 1 derivatives, N <= 4.
  template <int Order, int N>
  constexpr Vec3Jet<S> jet(S t, const char* what) const {
    static_assert((Order == 1 || Order == 2) && N >= 1 && N <= 4);
    const S tau = checked_tau(t, what);
    const auto P = detail::phi_table(tau, d_);
    const Terms w = terms(tau, P);
    Vec3Jet<S> j;
    if constexpr (Order == 1) {
      j.d[0] = D_ + lift(y1<0>(w));
      if constexpr (N > 1) j.d[1] = lift(y1<1>(w));
      if constexpr (N > 2) j.d[2] = lift(y1<2>(w));
      if constexpr (N > 3) j.d[3] = lift(y1<3>(w));
    } else {
      j.d[0] = D_ + lift(y1<0>(w) + S(0.5) * y2_low<0>(w, P));
      if constexpr (N > 1) j.d[1] = lift(y1<1>(w) + S(0.5) * y2_low<1>(w, P));
      if constexpr (N > 2) {
        const Accelerations a = y2_accelerations<false>(w, P);
        j.d[2] = lift(y1<2>(w) + S(0.5) * a.a2);
        if constexpr (N > 3) j.d[3] = lift(y1<3>(w) + S(0.5) * a.a3);
      }
    }
    return j;
  }

  /// phi^ (order = 2) or phi^' (order = 1) from the table (see phi()).
  constexpr S phase(const detail::PhiTable<S>& phi, int order) const noexcept {
    const C& Pk = phi.P[static_cast<std::size_t>(order)];
    const C& Pk1 = phi.P[static_cast<std::size_t>(order - 1)];
    return phi_scale_ * (-y2_norm2_ * Pk.im + (phi_k_ * Pk1).re);
  }

  constexpr Frame<S> frame_or_throw(const FrameInputs& acc, S t) const {
    const auto f = try_frame(acc.X1, acc.X2);
    if (!f) {
      throw undefined_frame(
          "NearlyGeodesic::x: the frame S(V^2'', V^2''') of Theorem 4 is "
          "undefined at " +
          detail::describe("t", t) + " (V^2'' and V^2''' are parallel)");
    }
    return *f;
  }

  /// Rate that sets the quadrature panels of the error indicators: one panel per radian of
  /// rotation of either the Phi functions (d) or the attitude (|V(t0)|).
  constexpr S rotation_rate() const noexcept {
    const S v = norm(V0_);
    const S r = d_ > v ? d_ : v;
    return r > S(1e-300) ? r : S(1);
  }

  /// int over [a, a + h] of x^(s) (V^2(s) - Omega^(s)) ds by 5-point Gauss-Legendre, with
  /// x^, its angular velocity Omega^ and V^2 sharing one Phi table per node (the integrand of
  /// the attitude indicator, see ApproximationError). `t_report` names the time in errors.
  constexpr Vec3<S> panel_integral(S a, S h, S t_report) const {
    constexpr std::array<long double, 5> nodes{
        -0.906179845938663992797626878299392965L, -0.538469310105683091036314420700208805L, 0.0L,
        0.538469310105683091036314420700208805L, 0.906179845938663992797626878299392965L};
    constexpr std::array<long double, 5> weights{
        0.236926885056189087514264040719917363L, 0.478628670499366468041291514835638192L,
        0.568888888888888888888888888888888889L, 0.478628670499366468041291514835638192L,
        0.236926885056189087514264040719917363L};
    require_beta("error_estimate");
    require_frame_at_t0();
    Vec3<S> sum{};
    for (std::size_t q = 0; q < 5; ++q) {
      const S tau = a - t0_ + S(0.5) * h * (S(1) + static_cast<S>(nodes[q]));
      const auto P = detail::phi_table(tau, d_);
      const Terms w = terms(tau, P);
      const Accelerations acc = y2_accelerations<true>(w, P);
      FrameInputs in;
      in.X1 = lift(y1<2>(w) + S(0.5) * acc.a2);
      in.X2 = lift(y1<3>(w) + S(0.5) * acc.a3);
      in.X3 = lift(y1<4>(w) + S(0.5) * acc.a4);
      const Frame<S> f = frame_or_throw(in, t_report);
      const Vec3<S> omega = frame_angular_velocity(f, in.X3, phase(P, 1));
      const Vec3<S> v2 = D_ + lift(y1<0>(w) + S(0.5) * y2_low<0>(w, P));
      sum += (S(0.5) * h * static_cast<S>(weights[q])) * (rotate(f, P) * (v2 - omega));
    }
    return sum;
  }

  /// All nine entries finite. They are bounded by 1 when finite, so their sum is finite exactly
  /// when every entry is (one test instead of nine).
  static constexpr bool finite_rotation(const SO3<S>& r) noexcept {
    S sum = 0;
    for (S v : r.matrix().m)
      sum += v;
    return detail::isfinite(sum);
  }

  constexpr SO3<S> rotate(const Frame<S>& f, const detail::PhiTable<S>& phi) const noexcept {
    const S ph = phase(phi, 2);
    S s{}, c{};
    detail::sincos(ph, s, c);
    return x_offset_ * SO3<S>::from_orthonormal_unchecked(rotated_frame(c, s, f));
  }

  constexpr SO3<S> geodesic_x(S tau) const noexcept {
    return x0_ *
           SO3<S>::exp(tau * V0_ + (tau * tau / S(2)) * dV0_ + (tau * tau * tau / S(6)) * ddV0_);
  }

  S t0_{};
  SO3<S> x0_;
  Vec3<S> D_, F0_, F1_, F2_;
  S d_{}, c0_{}, c1_{}, c2_{};
  S c1_half_{}, c2_third_{};  // c1 / 2, c2 / 3: Q = I(q) without a division per t
  C y0_{}, y1_{}, y2_{};      // perpendicular parts of Y(t0), Y'(t0), Y''(t0)
  C a0_{}, a1_{}, b_{};       // Theorem 2's A0, A1, B in the basis F1, F2
  S y2_norm2_{}, sqrt_c_{};
  S beta_{}, gamma_{}, rho_{};  // Theorem 4's B = beta (cos gamma, sin gamma), rho
  Vec3<S> V0_, dV0_, ddV0_;
  bool geodesic_ = false;
  bool beta_zero_ = false;
  bool frame_at_t0_ = false;
  S phi_scale_{};    // sqrt(c) / (d |y2|^2)
  C phi_k_{};        // i conj(y1) y2
  SO3<S> x_offset_;  // x(t0) y^(t0)^T
};

}  // namespace rcubic

#include "approx/detail/approx_batch.hpp"  // the batch kernels (need the complete class)
