#pragma once
// An independent long-double solver of the ODEs that DEFINE the approximants (docs/conventions.md,
// docs/approximants.md):
//   Y1''' + D x Y1'' = 0                      (eq. 5 with q0 = 1)
//   Y2''' + D x Y2'' = 2 Y1'' x Y1,  Y2, Y2', Y2'' = 0 at t0   (eq. 4, n = 2)
// by the Taylor series method (order 40, steps with d h <= 1/4), so the closed forms can be
// checked to near double rounding. Nothing here shares code with rcubic/approx.hpp.

#include <array>
#include <cmath>

#include <rcubic/vec3.hpp>

namespace rcubic::test {

struct PerturbationDerivatives {
  std::array<Vec3<long double>, 4> Y1{};  // Y1^{(k)}, k = 0..3
  std::array<Vec3<long double>, 4> Y2{};
};

class PerturbationTaylor {
 public:
  static constexpr int kOrder = 40;

  PerturbationTaylor(const Vec3<long double>& D, const Vec3<long double>& Y0,
                     const Vec3<long double>& dY0, const Vec3<long double>& ddY0)
      : D_(D) {
    y1_ = {Y0, dY0, ddY0};
  }

  /// Derivatives 0..3 of Y1 and Y2 at tau >= 0 (integrates from 0 each call).
  PerturbationDerivatives at(long double tau) const {
    const long double d = norm(D_);
    const long double hmax = d > 0 ? std::min(0.25L, 0.25L / d) : 0.25L;
    const int steps = std::max(1, static_cast<int>(std::ceil(tau / hmax)));
    const long double h = tau / steps;
    std::array<Vec3<long double>, 3> y1 = y1_, y2{};
    PerturbationDerivatives out;
    for (int s = 0; s < steps; ++s)
      out = step(y1, y2, h);
    return out;
  }

 private:
  // One Taylor step of size h from (y1, y2) = (Y, Y', Y''); updates them, returns derivs 0..3.
  PerturbationDerivatives step(std::array<Vec3<long double>, 3>& y1,
                               std::array<Vec3<long double>, 3>& y2, long double h) const {
    std::array<Vec3<long double>, kOrder + 4> a{}, b{};  // Taylor coefficients Y^{(n)}/n!
    a[0] = y1[0];
    a[1] = y1[1];
    a[2] = y1[2] / 2.0L;
    b[0] = y2[0];
    b[1] = y2[1];
    b[2] = y2[2] / 2.0L;
    for (int n = 0; n + 3 < kOrder + 4; ++n) {
      const auto un = static_cast<std::size_t>(n);
      a[un + 3] = cross(D_, a[un + 2]) * (-1.0L / (n + 3));
      Vec3<long double> c{};  // coefficient n of Y1'' x Y1
      for (int k = 0; k <= n; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        c += cross(static_cast<long double>((k + 2) * (k + 1)) * a[uk + 2], a[un - uk]);
      }
      const long double f = static_cast<long double>((n + 3) * (n + 2) * (n + 1));
      b[un + 3] = (static_cast<long double>((n + 2) * (n + 1)) * (-1.0L) * cross(D_, b[un + 2]) +
                   2.0L * c) /
                  f;
    }
    PerturbationDerivatives out;
    for (int j = 0; j < 4; ++j) {
      Vec3<long double> s1{}, s2{};
      for (int n = kOrder + 3; n >= j; --n) {  // Horner in h of sum n!/(n-j)! a_n h^(n-j)
        long double fall = 1;
        for (int m = 0; m < j; ++m)
          fall *= static_cast<long double>(n - m);
        s1 = s1 * h + fall * a[static_cast<std::size_t>(n)];
        s2 = s2 * h + fall * b[static_cast<std::size_t>(n)];
      }
      out.Y1[static_cast<std::size_t>(j)] = s1;
      out.Y2[static_cast<std::size_t>(j)] = s2;
    }
    y1 = {out.Y1[0], out.Y1[1], out.Y1[2]};
    y2 = {out.Y2[0], out.Y2[1], out.Y2[2]};
    return out;
  }

  Vec3<long double> D_;
  std::array<Vec3<long double>, 3> y1_{};
};

}  // namespace rcubic::test
