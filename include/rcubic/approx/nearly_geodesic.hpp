#pragma once
/// @file approx/nearly_geodesic.hpp
/// NearlyGeodesic<S>: the parameters of Theorem 2 and the single evaluation of V^1, V^2, x^ and
/// phi^ (Theorems 2, 3, 4), with the kernels (terms, f2, v2, the accelerations, phase,
/// rotation) that the batch lanes share. The error indicators and the batch functions are
/// declared here and defined in detail/error_indicators_impl.hpp and detail/batch_impl.hpp;
/// users include <rcubic/approx.hpp>, which includes all three. The mathematics and its
/// notation: <rcubic/approx.hpp> and docs/approximants.md.

#include <algorithm>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <type_traits>

#include "../error.hpp"
#include "../frame.hpp"
#include "../lie_quadratic.hpp"
#include "../math/complex.hpp"
#include "../so3.hpp"
#include "detail/phi_functions.hpp"

namespace rcubic {

namespace detail {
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
  /// |Y3(t)| / 6: the leading term of |V(t) - V^2(t)| (O(delta^3)). Y3 solves
  /// Y3''' + D x Y3'' = 3 (Y1'' x Y2 + Y2'' x Y1) with zero data at t0 (eq. 4, n = 3); it is
  /// integrated by the same composite Gauss-Legendre quadrature as `attitude`.
  S velocity2{};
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
      throw degenerate_input("NearlyGeodesic: " + detail::describe("d = |D|", d_) +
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
  /// True when V, V', V'' at t0 are parallel (a cubically reparameterised geodesic,
  /// docs/approximants.md); x(t) is then exact.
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

  // --- error indicators (approx/detail/error_indicators_impl.hpp) ------------------------------
  /// Error indicators at t (see ApproximationError). The velocity2 and attitude estimates cost
  /// about 5 (1 + |t - t0| max(d, |V(t0)|)) evaluations of x^ and its angular velocity.
  /// @throws as x(t).
  [[nodiscard]] ApproximationError<S> error_estimate(S t) const;

  /// The largest tau in [0, max_span] such that the velocity and attitude indicators of
  /// error_estimate (|Y2|/2, conservative for V^2, and the x^ estimate) stay below `tol` at the
  /// ends of quadrature panels of 1/16 radian of rotation on [t0, t0 + tau]: where V^2 and x^
  /// can be trusted to `tol`. In the first panel whose end exceeds tol the crossing is found by
  /// bisection on the indicators (kHorizonBisections halvings, so the horizon is continuous in
  /// tol to 2^-6 of a panel, 1/1024 radian). It costs about 80 evaluations of x^ per radian of
  /// rotation, plus about 30 for the bisection. Returns max_span for an exact (reparameterised
  /// geodesic) x^ whose velocity indicator stays below tol.
  /// @throws rcubic::invalid_argument unless tol > 0 and max_span >= 0 are finite.
  /// @throws as x(t).
  [[nodiscard]] S trusted_horizon(S tol, S max_span) const;

  /// The velocity indicator of error_estimate and trusted_horizon alone, |Y2(t)| / 2: one
  /// evaluation of Y2 and no quadrature. Above `tol` at t0 + tau, trusted_horizon(tol, tau)
  /// ends short of tau (its last panel ends at tau). inf where the norm overflows although Y2's
  /// components do not.
  /// @throws as Y2_jet(t).
  [[nodiscard]] S velocity_indicator(S t) const;

  /// The length of trusted_horizon's quadrature panels, 1/16 radian of rotation: over a span
  /// it integrates ceil(span / horizon_panel()) of them if it trusts the whole span (fewer, plus
  /// kHorizonBisections shorter ones, if it stops sooner). solve_hybrid weighs that cost
  /// against the integrator's.
  [[nodiscard]] constexpr S horizon_panel() const noexcept { return horizon_panel(d_, norm(V0_)); }
  /// The same for the approximants about D of data with |D| = d and |V(t0)| = v, before they
  /// are built.
  [[nodiscard]] static constexpr S horizon_panel(S d, S v) noexcept {
    return S(1) / (S(16) * rotation_rate(d, v));
  }
  /// Most quadrature panels trusted_horizon integrates beyond those of its span when the
  /// horizon ends inside it (the bisection of the last panel).
  static constexpr int kHorizonBisections = 6;

  // --- batch evaluation (approx/detail/batch_impl.hpp) ----------------------------------------
  /// V^2 at every t of `t` into `out` (same length), vectorised across t for double
  /// (approx/detail/approx_batch.hpp); the results equal V2(t) to rounding.
  /// @throws as V2(t) for the first bad t; rcubic::invalid_argument if the lengths differ.
  void V2_batch(std::span<const S> t, std::span<Vec3<S>> out) const;

  /// x^ at every t of `t` into `out` (same length), vectorised across t for double; the
  /// results equal x(t) to rounding. @throws as x(t) for the first bad t;
  /// rcubic::invalid_argument if the lengths differ.
  void x_batch(std::span<const S> t, std::span<SO3<S>> out) const;

 private:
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

  [[gnu::always_inline]] constexpr C perp(const Vec3<S>& v) const noexcept {
    return C{dot(v, F1_), dot(v, F2_)};
  }
  [[gnu::always_inline]] constexpr Vec3<S> lift(C z) const noexcept {
    return z.re * F1_ + z.im * F2_;
  }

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
                           detail::describe("t", t) + " (" + detail::describe("t0", t0_) +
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

  [[gnu::always_inline]] constexpr Terms terms(S tau, const detail::PhiTable<S>& P) const noexcept {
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
  [[gnu::always_inline]] constexpr Vec3<S> lift(const Split& a) const noexcept {
    return a.f * F0_ + lift(a.v);
  }

  /// Y1^{(K)} (Theorem 2): F0 part q^{(K)}, perpendicular part z^{(K)} with
  /// z = y0 + tau y1 + Phi_2 y2, z' = y1 + Phi_1 y2, z'' = E y2, z''' = -i d E y2, ...
  template <int K>
  [[gnu::always_inline]] constexpr Split y1(const Terms& w) const noexcept {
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
  template <int M>
  [[gnu::always_inline]] constexpr S f2(const Terms& w,
                                        const detail::PhiTable<S>& P) const noexcept {
    constexpr int m = M;
    constexpr auto um = static_cast<std::size_t>(m);
    const C a =
        (y0_ + w.tau * y1_) * detail::conj(P.P[um]) - S(m) * (y1_ * detail::conj(P.P[um + 1]));
    return S(2) * (detail::conj(y2_) * a).im -
           S(2) * y2_norm2_ * (w.tau * P.P[um + 1].im - S(m + 1) * P.P[um + 2].im);
  }

  /// v2^{(2-m)}, m = 0..2 (Theorem 3, eq. 9 in Phi form):
  ///   4 c2 i (y0 Phi_{m+1} + y1 Phi_{m+2} + y2 (tau Phi_{m+2} - (m+2) Phi_{m+3}))
  ///   - 2 i y2 sum_k (-1)^k binom(m+k-1, k) Q^{(k)} Phi_{m+k}.
  template <int M>
  [[gnu::always_inline]] constexpr C v2(const Terms& w,
                                        const detail::PhiTable<S>& P) const noexcept {
    constexpr int m = M;
    constexpr auto um = static_cast<std::size_t>(m);
    const auto& Ph = P.P;
    const C poly =
        y0_ * Ph[um + 1] + y1_ * Ph[um + 2] + y2_ * (w.tau * Ph[um + 2] - S(m + 2) * Ph[um + 3]);
    C sum = w.Q[0] * Ph[um];
    if constexpr (m > 0) {  // binom(m+k-1, k): 1 for m = 1, k + 1 for m = 2 (0 for m = 0, k > 0)
      constexpr S b1 = m == 1 ? S(1) : S(2), b2 = m == 1 ? S(1) : S(3), b3 = m == 1 ? S(1) : S(4);
      sum = sum - (b1 * w.Q[1]) * Ph[um + 1] + (b2 * w.Q[2]) * Ph[um + 2] -
            (b3 * w.Q[3]) * Ph[um + 3];
    }
    return S(4) * c2_ * detail::times_i(poly) - S(2) * detail::times_i(y2_ * sum);
  }

  /// Y2 and Y2' (K = 0, 1).
  template <int K>
  [[gnu::always_inline]] constexpr Split y2_low(const Terms& w,
                                                const detail::PhiTable<S>& P) const noexcept {
    static_assert(K == 0 || K == 1);
    return {f2<3 - K>(w, P), v2<2 - K>(w, P)};
  }

  /// Orders 2, 3 and (if Fourth) 4 of a perturbation term, or of V^2.
  struct Accelerations {
    Split a2, a3, a4;
  };

  /// Y2'' (closed form), Y2''' and Y2'''' (from the ODE Y2''' = -D x Y2'' + R with
  /// R = 2 Y1'' x Y1: R_F0 = 2 Im(conj(E y2) z), R_perp = 4 c2 i z - 2 q i E y2), sharing v2''.
  template <bool Fourth>
  [[gnu::always_inline]] constexpr Accelerations y2_accelerations(
      const Terms& w, const detail::PhiTable<S>& P) const noexcept {
    Accelerations a;
    const C v2pp = v2<0>(w, P);
    const C conj_Ey2 = detail::conj(w.Ey2);
    const C R_perp = S(4) * c2_ * detail::times_i(w.z) - S(2) * w.q * detail::times_i(w.Ey2);
    const C v2ppp = R_perp - d_ * detail::times_i(v2pp);
    a.a2 = {f2<1>(w, P), v2pp};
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
  [[gnu::always_inline]] constexpr FrameInputs accelerations(
      S tau, const detail::PhiTable<S>& P) const noexcept {
    const Terms w = terms(tau, P);
    return frame_inputs<Fourth>(w, y2_accelerations<Fourth>(w, P));
  }
  template <bool Fourth>
  [[gnu::always_inline]] constexpr FrameInputs frame_inputs(const Terms& w,
                                                            const Accelerations& a) const noexcept {
    FrameInputs x;
    x.X1 = v2_derivative<2>(w, a.a2);
    x.X2 = v2_derivative<3>(w, a.a3);
    if constexpr (Fourth) x.X3 = v2_derivative<4>(w, a.a4);
    return x;
  }

  /// The K-th derivative of V^2 = D + Y1 + Y2 / 2 (Theorem 3) at w.tau, from Y2^(K) = y2k.
  template <int K>
  [[gnu::always_inline]] constexpr Vec3<S> v2_derivative(const Terms& w,
                                                         const Split& y2k) const noexcept {
    const Vec3<S> v = lift(y1<K>(w) + S(0.5) * y2k);
    if constexpr (K == 0) {
      return D_ + v;
    } else {
      return v;
    }
  }
  [[gnu::always_inline]] constexpr Vec3<S> v2_value(const Terms& w,
                                                    const detail::PhiTable<S>& P) const noexcept {
    return v2_derivative<0>(w, y2_low<0>(w, P));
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
      j.d[0] = v2_value(w, P);
      if constexpr (N > 1) j.d[1] = v2_derivative<1>(w, y2_low<1>(w, P));
      if constexpr (N > 2) {
        const Accelerations a = y2_accelerations<false>(w, P);
        j.d[2] = v2_derivative<2>(w, a.a2);
        if constexpr (N > 3) j.d[3] = v2_derivative<3>(w, a.a3);
      }
    }
    return j;
  }

  /// phi^ (order = 2) or phi^' (order = 1) from the table (see phi()).
  [[gnu::always_inline]] constexpr S phase(const detail::PhiTable<S>& phi,
                                           int order) const noexcept {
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
  constexpr S rotation_rate() const noexcept { return rotation_rate(d_, norm(V0_)); }
  static constexpr S rotation_rate(S d, S v) noexcept {
    const S r = d > v ? d : v;
    return r > S(1e-300) ? r : S(1);
  }

  /// What the indicators integrate from t0: the state (Y3, Y3', Y3'') of the third-order term
  /// and zeta = int x^(s) (V^2(s) - Omega^(s)) ds (see ApproximationError).
  struct Indicators {
    Split y3{}, dy3{}, ddy3{};
    Vec3<S> zeta{};
  };
  constexpr S velocity2(const Indicators& ind) const noexcept { return norm(lift(ind.y3)) / S(6); }
  static constexpr S attitude(const Indicators& ind) noexcept {
    return detail::sqrt(S(2)) * norm(ind.zeta);
  }

  /// a x b in split form: (Im(conj(a_perp) b_perp), i (a_F0 b_perp - b_F0 a_perp)), since
  /// F0 x w = i w on F0-perp.
  static constexpr Split cross_split(const Split& a, const Split& b) noexcept {
    return {(detail::conj(a.v) * b.v).im, detail::times_i(a.f * b.v - b.f * a.v)};
  }

  /// Phi_K(sigma) applied to a split vector: sigma^K / K! on F0 (where e~ is the identity),
  /// Phi_K on F0-perp; `P` is the table at sigma.
  template <int K>
  static constexpr Split phi_apply(const detail::PhiTable<S>& P, S sigma, const Split& a) noexcept {
    S p = S(1);
    for (int k = 1; k <= K; ++k)
      p = p * sigma / S(k);
    return {p * a.f, P.P[K] * a.v};
  }

  /// The indicators `from` at t0 + tau_a advanced over [tau_a, tau_a + h] (t_report names the
  /// time in errors). Y3 by variation of constants: the homogeneous flow of
  /// Y''' + D x Y'' = 0 over h is Y'' -> e~(h) Y'', Y' -> Y' + Phi_1(h) Y'',
  /// Y -> Y + h Y' + Phi_2(h) Y'', and the forcing R3 = 3 (Y1'' x Y2 + Y2'' x Y1) enters as
  /// int Phi_k(tau_a + h - s) R3(s) ds, k = 0, 1, 2, by 5-point Gauss-Legendre, whose nodes the
  /// attitude integrand (if `with_attitude`) shares.
  constexpr Indicators advance(const Indicators& from, S tau_a, S h, bool with_attitude,
                               S t_report) const;

  // --- the batch lanes (approx/detail/batch_impl.hpp): the kernels above in PhiMode::lanes --
  /// V^2 at tau for one lane.
  [[gnu::always_inline]] Vec3<S> v2_lane(S tau) const noexcept;
  /// X1, X2 (the second and third derivatives of V^2) and phi^ at tau for one lane (the first
  /// loop of x_batch).
  [[gnu::always_inline]] void x_lane_accelerations(S tau, Vec3<S>& X1, Vec3<S>& X2,
                                                   S& ph) const noexcept;
  /// x^ (9 entries, row-major) from X1, X2 and phi^ for one lane (the second loop); ok = false
  /// where the lane must be redone by the single evaluation.
  [[gnu::always_inline]] void x_lane_rotation(const Vec3<S>& X1, const Vec3<S>& X2, S ph,
                                              std::array<S, 9>& out, bool& ok) const noexcept;

  /// All nine entries finite. They are bounded by 1 when finite, so their sum is finite exactly
  /// when every entry is (one test instead of nine).
  static constexpr bool finite_rotation(const SO3<S>& r) noexcept {
    S sum = 0;
    for (S v : r.matrix().m)
      sum += v;
    return detail::isfinite(sum);
  }

  /// x(t0) y^(t0)^T R_phi S, the x^ of Theorem 4 from the frame S at t and phi = phi^(t);
  /// Mode picks the sincos (lanes: the branch-free kernel, |phi| < kFastSincosLimit).
  template <detail::PhiMode Mode>
  [[gnu::always_inline]] constexpr Mat3<S> rotation(const Frame<S>& f, S ph) const noexcept {
    S s{}, c{};
    if constexpr (Mode == detail::PhiMode::lanes && std::is_same_v<S, double>) {
      detail::sincos_kernel(ph, s, c);
    } else {
      detail::sincos(ph, s, c);
    }
    // x(t0) y^(t0)^T times R_phi S (rows r1, r2, W3; frame.hpp's rotated_frame), written out:
    // a product through loops stops the batch lane loop from vectorising.
    const Vec3<S> r1 = c * f.W1 + s * f.W2;
    const Vec3<S> r2 = c * f.W2 - s * f.W1;
    const auto& xo = x_offset_.matrix().m;
    Mat3<S> r;
    r.m[0] = xo[0] * r1[0] + xo[1] * r2[0] + xo[2] * f.W3[0];
    r.m[1] = xo[0] * r1[1] + xo[1] * r2[1] + xo[2] * f.W3[1];
    r.m[2] = xo[0] * r1[2] + xo[1] * r2[2] + xo[2] * f.W3[2];
    r.m[3] = xo[3] * r1[0] + xo[4] * r2[0] + xo[5] * f.W3[0];
    r.m[4] = xo[3] * r1[1] + xo[4] * r2[1] + xo[5] * f.W3[1];
    r.m[5] = xo[3] * r1[2] + xo[4] * r2[2] + xo[5] * f.W3[2];
    r.m[6] = xo[6] * r1[0] + xo[7] * r2[0] + xo[8] * f.W3[0];
    r.m[7] = xo[6] * r1[1] + xo[7] * r2[1] + xo[8] * f.W3[1];
    r.m[8] = xo[6] * r1[2] + xo[7] * r2[2] + xo[8] * f.W3[2];
    return r;
  }
  constexpr SO3<S> rotate(const Frame<S>& f, const detail::PhiTable<S>& phi) const noexcept {
    return SO3<S>::from_orthonormal_unchecked(rotation<detail::PhiMode::scalar>(f, phase(phi, 2)));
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
