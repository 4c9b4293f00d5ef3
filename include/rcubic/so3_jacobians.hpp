#pragma once
/// @file so3_jacobians.hpp
/// The right Jacobian of SO(3) and its inverse, for the left trivialisation used throughout
/// rcubic (x' = x hat(V)):
///   exp(phi + d) = exp(phi) exp(J_r(phi) d + O(|d|^2)),
///   log(exp(phi) exp(eta)) = phi + J_r^{-1}(phi) eta + O(|eta|^2).
/// With W = hat(phi), theta = |phi|:
///   J_r(phi)      = I - a W + b W^2,  a = (1 - cos theta)/theta^2, b = (theta - sin theta)/theta^3
///   J_r^{-1}(phi) = I + W/2 + c W^2,  c = (1 - (theta/2) cot(theta/2))/theta^2   (|phi| < 2 pi)
/// Below theta = 1e-3 the coefficients are taken from their Taylor series (the next term is
/// below 1e-22 there); above it the closed forms lose at most eps/theta^2 relative in a, b, c,
/// which is at most eps absolute in the matrix since W^2 is O(theta^2).

#include <cmath>

#include "mat3.hpp"
#include "vec3.hpp"

namespace rcubic {

/// J_r(phi), the right Jacobian of exp at phi.
template <class S>
Mat3<S> right_jacobian(const Vec3<S>& phi) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S th2 = squared_norm(phi), th = sqrt(th2);
  S a = 0, b = 0;
  if (th < S(1e-3)) {
    a = S(1) / 2 - th2 * (S(1) / 24 - th2 / 720);
    b = S(1) / 6 - th2 * (S(1) / 120 - th2 / 5040);
  } else {
    const S sh = sin(th / 2);
    a = 2 * sh * sh / th2;  // 1 - cos theta without the cancellation
    b = (th - sin(th)) / (th2 * th);
  }
  const Mat3<S> W = hat(phi);
  Mat3<S> J = Mat3<S>::identity();
  J -= a * W;
  J += b * (W * W);
  return J;
}

/// J_r^{-1}(phi), the inverse of right_jacobian (|phi| < 2 pi; rcubic uses it for principal
/// logarithms, |phi| <= pi).
template <class S>
Mat3<S> inverse_right_jacobian(const Vec3<S>& phi) noexcept {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S th2 = squared_norm(phi), th = sqrt(th2);
  S c = 0;
  if (th < S(1e-3)) {
    c = S(1) / 12 + th2 * (S(1) / 720 + th2 / 30240);
  } else {
    const S half = th / 2;
    c = (1 - half * cos(half) / sin(half)) / th2;
  }
  const Mat3<S> W = hat(phi);
  Mat3<S> J = Mat3<S>::identity();
  J += S(1) / 2 * W;
  J += c * (W * W);
  return J;
}

}  // namespace rcubic
