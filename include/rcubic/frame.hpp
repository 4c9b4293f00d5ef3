#pragma once
/// @file frame.hpp
/// The rotations of Definitions 2 and 3 that reconstruct a Riemannian cubic from its Lie
/// quadratic (Lemma 1), and the angular velocity of the reconstructed curve.
///
/// Definition 3 as printed, S(X1, X2) with first row (|X1| X2 - <X1,X2> X1) / sqrt(...), is a
/// unit vector only when |X1| = 1 (docs/conventions.md, "Paper errata"). rcubic uses the corrected
/// frame with rows
///   W1 = unit(X2 - <X2, W3> W3),   W2 = W3 x W1,   W3 = X1 / |X1|,
/// which agrees with the printed one when |X1| = 1 and is in SO(3) for all X1, X2 that are
/// linearly independent.

#include <limits>
#include <optional>
#include <string>

#include "error.hpp"
#include "so3.hpp"

namespace rcubic {

/// Definition 2: R_r, the clockwise rotation by r of the (e1, e2) plane, from cos r and sin r.
template <class S>
constexpr Mat3<S> rotation_R(S cos_r, S sin_r) noexcept {
  return Mat3<S>{{cos_r, sin_r, S(0), -sin_r, cos_r, S(0), S(0), S(0), S(1)}};
}

/// The frame S(X1, X2) of Definition 3 (corrected, see above) with the quantities its
/// derivative needs.
template <class S>
struct Frame {
  Vec3<S> W1, W2, W3;  ///< the rows of S(X1, X2)
  S x1_norm{};         ///< |X1|
  S n{};               ///< |X2 - <X2, W3> W3|, the part of X2 orthogonal to X1

  /// S(X1, X2) itself, with rows W1, W2, W3.
  [[nodiscard]] constexpr Mat3<S> matrix() const noexcept { return Mat3<S>::from_rows(W1, W2, W3); }
};

/// Relative size below which X2's part orthogonal to X1 is treated as zero: the direction W1
/// is then known to no better than sqrt(eps) and S(X1, X2) is reported undefined.
template <class S>
constexpr S frame_tolerance() noexcept {
  return detail::sqrt(std::numeric_limits<S>::epsilon());
}

namespace detail {

/// Squares of max-norms inside [frame_min_square, frame_max_square] neither underflow nor
/// overflow in try_frame (with a factor 1/eps^2 of margin for the products it forms).
template <class S>
constexpr S frame_min_square() noexcept {
  constexpr S eps = std::numeric_limits<S>::epsilon();
  return std::numeric_limits<S>::min() / (eps * eps);
}
template <class S>
constexpr S frame_max_square() noexcept {
  constexpr S eps = std::numeric_limits<S>::epsilon();
  return std::numeric_limits<S>::max() * (eps * eps);
}

/// S(X1, X2) under construction: W3 = X1 / |X1| and N, X2's part orthogonal to W3, with |N|^2.
/// The steps below are shared by try_frame and the batch kernels of x^ (which always take the
/// second pass: a branch would stop their lane loops from vectorising).
template <class S>
struct FrameDraft {
  Vec3<S> W3, N;
  S x1_norm{}, nsq{};
};

/// One Gram-Schmidt pass, for |X1|^2 = n1sq in the normal range above.
template <class S>
[[gnu::always_inline]] constexpr FrameDraft<S> frame_first_pass(const Vec3<S>& X1,
                                                                const Vec3<S>& X2,
                                                                S n1sq) noexcept {
  FrameDraft<S> g;
  g.x1_norm = detail::sqrt(n1sq);
  g.W3 = (S(1) / g.x1_norm) * X1;
  g.N = X2 - dot(X2, g.W3) * g.W3;
  g.nsq = squared_norm(g.N);
  return g;
}

/// The second pass ("twice is enough"): restores <N, W3> = 0 to rounding.
template <class S>
[[gnu::always_inline]] constexpr void frame_second_pass(FrameDraft<S>& g) noexcept {
  g.N = g.N - dot(g.N, g.W3) * g.W3;
  g.nsq = squared_norm(g.N);
}

/// The square below which X2's part orthogonal to X1 counts as zero (S undefined): that of
/// frame_tolerance |X2|. (A threshold rather than a bool-returning test: GCC does not
/// vectorise the batch lane loops through the bool.)
template <class S>
[[gnu::always_inline]] constexpr S frame_undefined_below(S n2sq) noexcept {
  constexpr S tol = frame_tolerance<S>();
  return tol * tol * n2sq;
}

/// The rows W1 = N / |N|, W2 = W3 x W1, W3.
template <class S>
[[gnu::always_inline]] constexpr Frame<S> frame_finish(const FrameDraft<S>& g) noexcept {
  Frame<S> f;
  f.x1_norm = g.x1_norm;
  f.W3 = g.W3;
  f.n = detail::sqrt(g.nsq);
  f.W1 = (S(1) / f.n) * g.N;
  f.W2 = cross(f.W3, f.W1);
  return f;
}

/// try_frame for X1, X2 whose squared norms n1sq, n2sq are in the normal range above.
template <class S>
constexpr std::optional<Frame<S>> frame_in_range(const Vec3<S>& X1, const Vec3<S>& X2, S n1sq,
                                                 S n2sq) noexcept {
  FrameDraft<S> g = frame_first_pass(X1, X2, n1sq);
  if (!(g.nsq > frame_undefined_below(n2sq))) return std::nullopt;
  // One Gram-Schmidt pass leaves an error of eps |X2| in N, i.e. <W1, W3> ~ eps |X2| / |N|:
  // up to sqrt(eps) at the acceptance threshold (fuzz finding). Where |N| < |X2| / 2 (X2
  // within 30 degrees of X1) a second pass restores orthogonality to rounding; elsewhere
  // ||S^T S - I||_F stays below 8 eps with one pass, and the evaluation pays one comparison.
  if (g.nsq * S(4) < n2sq) frame_second_pass(g);
  return frame_finish(g);
}

/// try_frame for X1, X2 whose squares would underflow or overflow (|X2| = 1e-161 gave
/// ||S^T S - I||_F = 0.03, fuzz finding): S(X1, X2) depends only on their directions, so they
/// are scaled to max-norm 1 first. Cold: x^ reaches it only for extreme data.
template <class S>
[[gnu::cold]] constexpr std::optional<Frame<S>> frame_scaled(const Vec3<S>& X1,
                                                             const Vec3<S>& X2) noexcept {
  const S m1 = max_abs(X1), m2 = max_abs(X2);
  if (!(m1 > S(0)) || !(m2 > S(0)) || !detail::isfinite(m1) || !detail::isfinite(m2)) {
    return std::nullopt;
  }
  const Vec3<S> U1 = (S(1) / m1) * X1, U2 = (S(1) / m2) * X2;
  auto f = frame_in_range(U1, U2, squared_norm(U1), squared_norm(U2));
  if (!f) return std::nullopt;
  f->x1_norm *= m1;
  f->n *= m2;
  if (!detail::isfinite(f->x1_norm) || !detail::isfinite(f->n)) return std::nullopt;
  return f;
}

}  // namespace detail

/// S(X1, X2), or std::nullopt when X1 and X2 are (numerically) linearly dependent or not
/// finite. Orthonormal to rounding for all finite X1, X2 (of any magnitude) it accepts.
template <class S>
constexpr std::optional<Frame<S>> try_frame(const Vec3<S>& X1, const Vec3<S>& X2) noexcept {
  const S n1sq = squared_norm(X1);
  const S n2sq = squared_norm(X2);
  constexpr S lo = detail::frame_min_square<S>(), hi = detail::frame_max_square<S>();
  // The common case: both squares in range (the four comparisons also reject 0, inf and NaN),
  // where the unscaled formulas hold.
  if (n1sq >= lo && n1sq <= hi && n2sq >= lo && n2sq <= hi) {
    return detail::frame_in_range(X1, X2, n1sq, n2sq);
  }
  return detail::frame_scaled(X1, X2);
}

/// S(X1, X2). @throws rcubic::undefined_frame when X1, X2 are linearly dependent.
template <class S>
constexpr Frame<S> frame(const Vec3<S>& X1, const Vec3<S>& X2) {
  auto f = try_frame(X1, X2);
  if (!f) {
    throw undefined_frame(
        "frame S(X1, X2) of Definition 3 is undefined: X1 = V'' and X2 = V''' are linearly "
        "dependent (" +
        detail::describe("|X1|", norm(X1)) + ", " + detail::describe("|X2|", norm(X2)) + ")");
  }
  return *f;
}

/// R_r S for the frame f, with c = cos r and s = sin r (Definition 2 times Definition 3): only
/// the first two rows mix.
template <class S>
constexpr Mat3<S> rotated_frame(S c, S s, const Frame<S>& f) noexcept {
  return Mat3<S>::from_rows(c * f.W1 + s * f.W2, c * f.W2 - s * f.W1, f.W3);
}

/// Body angular velocity y^{-1} y' of y(t) = R_{phi(t)} S(W(t), W'(t)), where f = S(W, W')
/// at t, X3 = W''(t) and dphi = phi'(t):
///   Omega = -(n / |X1|) W2 - (phi' + <X3, W2> / n) W3
/// (its W1 component vanishes identically). Derived for Theorem 4 and checked against a
/// central difference (docs/approximants.md).
template <class S>
constexpr Vec3<S> frame_angular_velocity(const Frame<S>& f, const Vec3<S>& X3, S dphi) noexcept {
  return (-(f.n / f.x1_norm)) * f.W2 - (dphi + dot(X3, f.W2) / f.n) * f.W3;
}

}  // namespace rcubic
