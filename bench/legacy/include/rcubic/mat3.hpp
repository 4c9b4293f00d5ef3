#pragma once
/// @file mat3.hpp
/// `Mat3<S>`: a row-major 3x3 matrix, with `hat` and `vee` between so(3) and E^3.

#include <array>
#include <cstddef>

#include "vec3.hpp"

namespace rcubic {

/// A plain value (aggregate): safe to share read-only between threads.
template <class S>
struct Mat3 {
  /// Row-major entries: m[3 * row + col]. (The loops below carry `#pragma GCC unroll`: GCC -O2
  /// keeps short fixed-trip loops as loops, which callgrind showed in the closed forms' hot path.)
  std::array<S, 9> m{};

  constexpr S& operator()(std::size_t r, std::size_t c) noexcept { return m[3 * r + c]; }
  constexpr const S& operator()(std::size_t r, std::size_t c) const noexcept {
    return m[3 * r + c];
  }

  static constexpr Mat3 zero() noexcept { return Mat3{}; }
  static constexpr Mat3 identity() noexcept {
    return Mat3{{S(1), S(0), S(0), S(0), S(1), S(0), S(0), S(0), S(1)}};
  }
  static constexpr Mat3 from_rows(const Vec3<S>& r0, const Vec3<S>& r1,
                                  const Vec3<S>& r2) noexcept {
    return Mat3{{r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2]}};
  }
  static constexpr Mat3 from_columns(const Vec3<S>& c0, const Vec3<S>& c1,
                                     const Vec3<S>& c2) noexcept {
    return Mat3{{c0[0], c1[0], c2[0], c0[1], c1[1], c2[1], c0[2], c1[2], c2[2]}};
  }

  [[nodiscard]] constexpr Vec3<S> row(std::size_t r) const noexcept {
    return Vec3<S>{m[3 * r], m[3 * r + 1], m[3 * r + 2]};
  }
  [[nodiscard]] constexpr Vec3<S> col(std::size_t c) const noexcept {
    return Vec3<S>{m[c], m[3 + c], m[6 + c]};
  }

  [[nodiscard]] constexpr Mat3 transpose() const noexcept {
    return Mat3{{m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}};
  }
  [[nodiscard]] constexpr S trace() const noexcept { return m[0] + m[4] + m[8]; }
  [[nodiscard]] constexpr S determinant() const noexcept {
    return dot(row(0), cross(row(1), row(2)));
  }

  constexpr Mat3& operator+=(const Mat3& o) noexcept {
#pragma GCC unroll 9
    for (std::size_t i = 0; i < 9; ++i)
      m[i] += o.m[i];
    return *this;
  }
  constexpr Mat3& operator-=(const Mat3& o) noexcept {
#pragma GCC unroll 9
    for (std::size_t i = 0; i < 9; ++i)
      m[i] -= o.m[i];
    return *this;
  }
  constexpr Mat3& operator*=(S s) noexcept {
#pragma GCC unroll 9
    for (auto& x : m)
      x *= s;
    return *this;
  }

  friend constexpr bool operator==(const Mat3&, const Mat3&) = default;

  template <class T>
  static constexpr Mat3 cast(const Mat3<T>& a) noexcept {
    Mat3 r;
#pragma GCC unroll 9
    for (std::size_t i = 0; i < 9; ++i)
      r.m[i] = static_cast<S>(a.m[i]);
    return r;
  }
};

template <class S>
constexpr Mat3<S> operator+(Mat3<S> a, const Mat3<S>& b) noexcept {
  return a += b;
}
template <class S>
constexpr Mat3<S> operator-(Mat3<S> a, const Mat3<S>& b) noexcept {
  return a -= b;
}
template <class S>
constexpr Mat3<S> operator*(S s, Mat3<S> a) noexcept {
  return a *= s;
}

template <class S>
constexpr Mat3<S> operator*(const Mat3<S>& a, const Mat3<S>& b) noexcept {
  Mat3<S> r;
#pragma GCC unroll 9
  for (std::size_t i = 0; i < 3; ++i) {
#pragma GCC unroll 9
    for (std::size_t j = 0; j < 3; ++j) {
      r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
    }
  }
  return r;
}

template <class S>
constexpr Vec3<S> operator*(const Mat3<S>& a, const Vec3<S>& v) noexcept {
  return Vec3<S>{dot(a.row(0), v), dot(a.row(1), v), dot(a.row(2), v)};
}

/// Frobenius norm.
template <class S>
constexpr S frobenius_norm(const Mat3<S>& a) noexcept {
  S s = 0;
#pragma GCC unroll 9
  for (S x : a.m)
    s += x * x;
  return detail::sqrt(s);
}

template <class S>
constexpr bool isfinite(const Mat3<S>& a) noexcept {
#pragma GCC unroll 9
  for (S x : a.m) {
    if (!detail::isfinite(x)) return false;
  }
  return true;
}

/// hat(v) is the skew matrix with hat(v) w = v x w.
template <class S>
constexpr Mat3<S> hat(const Vec3<S>& v) noexcept {
  return Mat3<S>{{S(0), -v[2], v[1], v[2], S(0), -v[0], -v[1], v[0], S(0)}};
}

/// Inverse of hat on skew matrices; for a general matrix it returns vee of its skew part.
template <class S>
constexpr Vec3<S> vee(const Mat3<S>& a) noexcept {
  return Vec3<S>{(a(2, 1) - a(1, 2)) / S(2), (a(0, 2) - a(2, 0)) / S(2),
                 (a(1, 0) - a(0, 1)) / S(2)};
}

}  // namespace rcubic
