#pragma once
/// @file math/complex.hpp
/// A minimal constexpr complex number for the plane F0-perp of Theorems 2-4.
///
/// The approximants identify F0-perp with C through the basis F1, F2 (w = w1 F1 + w2 F2 <->
/// w1 + i w2). Then ad(F0) (the paper's i-tilde) is multiplication by i and
/// e-tilde(t) = exp(-d (t - t0) ad(F0)) is multiplication by e^{-iu}. std::complex is avoided
/// because its division and abs are not constexpr in C++20 and its multiplication checks for
/// NaN/inf (Annex G) at a cost the closed forms do not need.

namespace rcubic::detail {

template <class S>
struct Complex {
  S re{};
  S im{};

  friend constexpr Complex operator+(Complex a, Complex b) noexcept {
    return {a.re + b.re, a.im + b.im};
  }
  friend constexpr Complex operator-(Complex a, Complex b) noexcept {
    return {a.re - b.re, a.im - b.im};
  }
  friend constexpr Complex operator-(Complex a) noexcept { return {-a.re, -a.im}; }
  friend constexpr Complex operator*(Complex a, Complex b) noexcept {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
  }
  friend constexpr Complex operator*(S s, Complex a) noexcept { return {s * a.re, s * a.im}; }
  friend constexpr Complex operator*(Complex a, S s) noexcept { return {s * a.re, s * a.im}; }
  friend constexpr bool operator==(Complex, Complex) = default;
};

template <class S>
constexpr Complex<S> conj(Complex<S> a) noexcept {
  return {a.re, -a.im};
}

/// i a: a quarter turn, the action of ad(F0) on F0-perp.
template <class S>
constexpr Complex<S> times_i(Complex<S> a) noexcept {
  return {-a.im, a.re};
}

/// |a|^2
template <class S>
constexpr S norm2(Complex<S> a) noexcept {
  return a.re * a.re + a.im * a.im;
}

}  // namespace rcubic::detail
