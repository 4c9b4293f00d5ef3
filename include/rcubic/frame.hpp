#pragma once
/// @file frame.hpp
/// The rotations of Definitions 2 and 3 that reconstruct a Riemannian cubic from its Lie
/// quadratic (Lemma 1), and the angular velocity of the reconstructed curve.
///
/// Definition 3 as printed, S(X1, X2) with first row (|X1| X2 - <X1,X2> X1) / sqrt(...), is a
/// unit vector only when |X1| = 1 (NOTES.md). rcubic uses the corrected frame with rows
///   W1 = unit(X2 - <X2, W3> W3),   W2 = W3 x W1,   W3 = X1 / |X1|,
/// which agrees with the printed one when |X1| = 1 and is in SO(3) for all X1, X2 that are
/// linearly independent.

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
  Mat3<S> matrix;      ///< rows W1, W2, W3
  Vec3<S> W1, W2, W3;  ///< the rows
  S x1_norm{};         ///< |X1|
  S n{};               ///< |X2 - <X2, W3> W3|, the part of X2 orthogonal to X1
};

/// Relative size below which X2's part orthogonal to X1 is treated as zero: the direction W1
/// is then known to no better than sqrt(eps) and S(X1, X2) is reported undefined.
template <class S>
constexpr S frame_tolerance() noexcept {
  return detail::sqrt(std::numeric_limits<S>::epsilon());
}

/// S(X1, X2), or std::nullopt when X1 and X2 are (numerically) linearly dependent or not
/// finite.
template <class S>
constexpr std::optional<Frame<S>> try_frame(const Vec3<S>& X1, const Vec3<S>& X2) noexcept {
  const S n1 = norm(X1);
  const S n2 = norm(X2);
  if (!(n1 > S(0)) || !(n2 > S(0)) || !detail::isfinite(n1) || !detail::isfinite(n2)) {
    return std::nullopt;
  }
  Frame<S> f;
  f.x1_norm = n1;
  f.W3 = X1 / n1;
  const Vec3<S> N = X2 - dot(X2, f.W3) * f.W3;
  f.n = norm(N);
  if (!(f.n > frame_tolerance<S>() * n2)) return std::nullopt;
  f.W1 = N / f.n;
  f.W2 = cross(f.W3, f.W1);
  f.matrix = Mat3<S>::from_rows(f.W1, f.W2, f.W3);
  return f;
}

/// S(X1, X2). @throws rcubic::undefined_frame when X1, X2 are linearly dependent.
template <class S>
constexpr Frame<S> frame(const Vec3<S>& X1, const Vec3<S>& X2) {
  auto f = try_frame(X1, X2);
  if (!f) {
    throw undefined_frame(
        "frame S(X1, X2) of Definition 3 is undefined: X1 = V'' and X2 = V''' are linearly "
        "dependent (|X1| = " +
        std::to_string(static_cast<double>(norm(X1))) +
        ", |X2| = " + std::to_string(static_cast<double>(norm(X2))) + ")");
  }
  return *f;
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
