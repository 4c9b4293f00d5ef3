#pragma once
/// @file vec3.hpp
/// `Vec3<S>`: a 3-vector, identified with so(3) through `hat(v) w = v x w` (docs/conventions.md).
///
/// A plain constexpr aggregate: `Vec3<double> v{1, 2, 3};`. No Eigen here; conversions live in
/// `rcubic/eigen.hpp`.

#include <array>
#include <concepts>
#include <cstddef>
#include <type_traits>

#include "math/cmath.hpp"

namespace rcubic {

/// A plain value (aggregate): safe to share read-only between threads.
template <class S>
struct Vec3 {
  std::array<S, 3> c{};

  constexpr S& operator[](std::size_t i) noexcept { return c[i]; }
  constexpr const S& operator[](std::size_t i) const noexcept { return c[i]; }
  [[nodiscard]] constexpr S x() const noexcept { return c[0]; }
  [[nodiscard]] constexpr S y() const noexcept { return c[1]; }
  [[nodiscard]] constexpr S z() const noexcept { return c[2]; }

  static constexpr Vec3 zero() noexcept { return Vec3{}; }
  static constexpr Vec3 unit_x() noexcept { return Vec3{S(1), S(0), S(0)}; }
  static constexpr Vec3 unit_y() noexcept { return Vec3{S(0), S(1), S(0)}; }
  static constexpr Vec3 unit_z() noexcept { return Vec3{S(0), S(0), S(1)}; }

  // Written out rather than looped: GCC -O2 keeps 3-trip loops as loops (measured with
  // callgrind in the closed forms' hot path).
  constexpr Vec3& operator+=(const Vec3& o) noexcept {
    c[0] += o.c[0];
    c[1] += o.c[1];
    c[2] += o.c[2];
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) noexcept {
    c[0] -= o.c[0];
    c[1] -= o.c[1];
    c[2] -= o.c[2];
    return *this;
  }
  constexpr Vec3& operator*=(S s) noexcept {
    c[0] *= s;
    c[1] *= s;
    c[2] *= s;
    return *this;
  }

  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;

  /// Converts the scalar type, e.g. `Vec3<long double>::cast(v)`.
  template <class T>
  static constexpr Vec3 cast(const Vec3<T>& v) noexcept {
    return Vec3{static_cast<S>(v[0]), static_cast<S>(v[1]), static_cast<S>(v[2])};
  }
};

template <class S>
constexpr Vec3<S> operator+(Vec3<S> a, const Vec3<S>& b) noexcept {
  return a += b;
}
template <class S>
constexpr Vec3<S> operator-(Vec3<S> a, const Vec3<S>& b) noexcept {
  return a -= b;
}
template <class S>
constexpr Vec3<S> operator-(const Vec3<S>& a) noexcept {
  return Vec3<S>{-a[0], -a[1], -a[2]};
}
template <class S>
constexpr Vec3<S> operator*(S s, Vec3<S> a) noexcept {
  return a *= s;
}
template <class S>
constexpr Vec3<S> operator*(Vec3<S> a, S s) noexcept {
  return a *= s;
}
template <class S>
constexpr Vec3<S> operator/(const Vec3<S>& a, S s) noexcept {
  return Vec3<S>{a[0] / s, a[1] / s, a[2] / s};
}

template <class S>
constexpr S dot(const Vec3<S>& a, const Vec3<S>& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The Lie bracket of so(3) under the identification hat(v) w = v x w.
template <class S>
constexpr Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) noexcept {
  return Vec3<S>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

template <class S>
constexpr S squared_norm(const Vec3<S>& a) noexcept {
  return dot(a, a);
}

template <class S>
constexpr S norm(const Vec3<S>& a) noexcept {
  return detail::sqrt(dot(a, a));
}

/// True when every component is finite.
template <class S>
constexpr bool isfinite(const Vec3<S>& a) noexcept {
  return detail::isfinite(a[0]) && detail::isfinite(a[1]) && detail::isfinite(a[2]);
}

/// Largest absolute component (the infinity norm).
template <class S>
constexpr S max_abs(const Vec3<S>& a) noexcept {
  S m = detail::abs(a[0]);
  if (detail::abs(a[1]) > m) m = detail::abs(a[1]);
  if (detail::abs(a[2]) > m) m = detail::abs(a[2]);
  return m;
}

/// A fixed-size 3-vector of another library, read as v[0], v[1], v[2]: Eigen's 3 x 1 and 1 x 3
/// matrices (recognised by their compile-time sizes, so that this header needs no Eigen) and
/// std::array of 3. What the public functions that take a velocity accept besides Vec3<S>
/// (EndCondition::clamped).
template <class V, class S>
concept Vec3Like = !std::same_as<std::remove_cvref_t<V>, Vec3<S>> && requires(const V& v) {
  { v[0] } -> std::convertible_to<S>;
}
&&(
    requires { requires int(V::RowsAtCompileTime) * int(V::ColsAtCompileTime) == 3; } ||
    requires { requires std::tuple_size<V>::value == 3; });

/// The Vec3<S> of a Vec3Like.
template <class S, Vec3Like<S> V>
constexpr Vec3<S> to_vec3(const V& v) noexcept {
  return Vec3<S>{S(v[0]), S(v[1]), S(v[2])};
}

}  // namespace rcubic
