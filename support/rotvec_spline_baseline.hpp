#pragma once
// The comparison baseline of bench/bench_spline.cpp, tests/ and examples/spline_tumbling.cpp
// (not part of the library): the C^2
// rotation-vector cubic spline that scipy's RotationSpline constructs, re-implemented here
// from its construction (scipy/spatial/transform/_rotation_spline.py), with a choice of ends.
//
// On [t_k, t_{k+1}], x(t) = R_k exp(Theta_k(s)), s = t - t_k, with Theta_k a cubic polynomial
// in the rotation vector: Theta_k(0) = 0, Theta_k(h_k) = theta_k = log(R_k^T R_{k+1}) (the
// principal logarithm, as scipy's as_rotvec), Theta_k'(0) = w_k and
// Theta_k'(h_k) = J_r(theta_k)^{-1} w_{k+1}, where w_j is the body angular velocity at knot j
// and J_r the right Jacobian of SO(3):
//   V = J_r(Theta) Theta',   V' = J_r(Theta) Theta'' + N(Theta, Theta')
// with N the term quadratic in Theta' (scipy's _angular_acceleration_nonlinear_term). The knot
// velocities make V' continuous at interior knots: a block tridiagonal system in w_j whose
// nonlinear part N is iterated to a fixed point (scipy iterates at most 10 times to 1e-9; this
// copy iterates to 1e-14 or throws). Ends: `chord`, scipy's w_0 = theta_0/h_0 and
// w_n = theta_{n-1}/h_{n-1}; `natural`, V' = 0 at t_0 and t_n like rcubic's natural spline.
//
// It is C^2 and interpolating but its segments are not Riemannian cubics, so it is not
// critical for J = int |V'|^2 (tests/test_spline.cpp shows this, and the bench measures how
// far its J is above the true spline's).
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::bench {

class RotvecSpline {
 public:
  enum class Ends { natural, chord };

  struct Sample {
    SO3<double> x;
    Vec3<double> V, dV;
  };

  RotvecSpline(std::span<const Keyframe> keys, Ends ends) {
    const std::size_t n = keys.size() - 1;
    if (keys.size() < 2) throw std::invalid_argument("RotvecSpline: need 2 keyframes");
    for (const Keyframe& k : keys) {
      t_.push_back(k.t);
      R_.push_back(k.R);
    }
    for (std::size_t k = 0; k < n; ++k) {
      h_.push_back(t_[k + 1] - t_[k]);
      theta_.push_back((R_[k].inverse() * R_[k + 1]).log());
    }
    w_.assign(n + 1, Vec3<double>{});
    for (std::size_t j = 0; j <= n; ++j)
      w_[j] = theta_[std::min(j, n - 1)] / h_[std::min(j, n - 1)];
    std::vector<Vec3<double>> N(n);  // N at the end of each segment, from the last iterate
    for (iterations_ = 0; iterations_ < 200; ++iterations_) {
      for (std::size_t k = 0; k < n; ++k)
        N[k] = nonlinear(theta_[k], to_rotvec_rate(theta_[k], w_[k + 1]));
      const std::vector<Vec3<double>> w = solve_rates(N, ends);
      double change = 0, size = 0;
      for (std::size_t j = 0; j <= n; ++j) {
        change = std::max(change, max_abs(w[j] - w_[j]));
        size = std::max(size, max_abs(w[j]));
      }
      w_ = w;
      if (change <= 1e-14 * (1 + size)) break;
    }
    if (iterations_ == 200) throw std::runtime_error("RotvecSpline: fixed point not reached");
  }

  [[nodiscard]] Sample evaluate(double t) const {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    std::size_t k = it == t_.begin() ? 0 : static_cast<std::size_t>(it - t_.begin()) - 1;
    k = std::min(k, h_.size() - 1);
    const double h = h_[k], s = t - t_[k];
    const Vec3<double> wk = w_[k], th = theta_[k];
    const Vec3<double> thd = to_rotvec_rate(th, w_[k + 1]);
    const Vec3<double> c2 = (3.0 * th - 2.0 * h * wk - h * thd) / (h * h);
    const Vec3<double> c3 = (-2.0 * th + h * wk + h * thd) / (h * h * h);
    const Vec3<double> T = s * wk + (s * s) * c2 + (s * s * s) * c3;
    const Vec3<double> dT = wk + (2 * s) * c2 + (3 * s * s) * c3;
    const Vec3<double> ddT = 2.0 * c2 + (6 * s) * c3;
    Sample out;
    out.x = R_[k] * SO3<double>::exp(T);
    out.V = right_jacobian(T, dT);
    out.dV = right_jacobian(T, ddT) + nonlinear(T, dT);
    return out;
  }

  /// J = int |V'|^2 dt, by 16-point Gauss-Legendre on each segment (V' is smooth there).
  [[nodiscard]] double energy() const {
    double J = 0;
    for (std::size_t k = 0; k < h_.size(); ++k) {
      for (std::size_t i = 0; i < 8; ++i) {
        for (double sign : {-1.0, 1.0}) {
          const double t = t_[k] + 0.5 * h_[k] * (1 + sign * kNodes[i]);
          J += 0.5 * h_[k] * kWeights[i] * squared_norm(evaluate(t).dV);
        }
      }
    }
    return J;
  }

  [[nodiscard]] int iterations() const noexcept { return iterations_; }

 private:
  static constexpr std::array<double, 8> kNodes{
      0.0950125098376374401853193, 0.2816035507792589132304605, 0.4580167776572273863424194,
      0.6178762444026437484466718, 0.7554044083550030338951012, 0.8656312023878317438804679,
      0.9445750230732325760779884, 0.9894009349916499325961542};
  static constexpr std::array<double, 8> kWeights{
      0.1894506104550684962853967, 0.1826034150449235888667637, 0.1691565193950025381893121,
      0.1495959888165767320815017, 0.1246289712555338720524763, 0.0951585116824927848099251,
      0.0622535239386478928628438, 0.0271524594117540948517806};

  /// sum_{m >= 0} c(m) x^m for x = theta^2 < 0.25, 12 terms (error below 1e-17).
  template <class C>
  static double series(double x, C c) {
    double sum = 0, p = 1;
    for (int m = 0; m < 12; ++m, p *= x)
      sum += c(m) * p;
    return sum;
  }
  static double fact(int k) {
    double f = 1;
    for (int i = 2; i <= k; ++i)
      f *= i;
    return f;
  }

  /// J_r(T) u = u - a T x u + b T x (T x u), a = (1 - cos)/th^2, b = (th - sin)/th^3.
  static Vec3<double> right_jacobian(const Vec3<double>& T, const Vec3<double>& u) {
    const double x = squared_norm(T), th = std::sqrt(x);
    double a, b;
    if (x < 0.25) {  // series: (1 - cos)/th^2 = sum (-1)^m th^2m/(2m+2)!, likewise b
      a = series(x, [](int m) { return (m % 2 ? -1.0 : 1.0) / fact(2 * m + 2); });
      b = series(x, [](int m) { return (m % 2 ? -1.0 : 1.0) / fact(2 * m + 3); });
    } else {
      a = (1 - std::cos(th)) / x;
      b = (th - std::sin(th)) / (x * th);
    }
    const Vec3<double> Tu = cross(T, u);
    return u - a * Tu + b * cross(T, Tu);
  }

  /// J_r(T)^{-1} w = w + T x w / 2 + c T x (T x w), c = (1 - (th/2) cot(th/2)) / th^2.
  static Vec3<double> to_rotvec_rate(const Vec3<double>& T, const Vec3<double>& w) {
    const double x = squared_norm(T), th = std::sqrt(x);
    double c;
    if (x < 0.25) {
      c = 1.0 / 12 + x * (1.0 / 720 + x * (1.0 / 30240 + x * (1.0 / 1209600)));
    } else {
      c = (1 - 0.5 * th * std::cos(0.5 * th) / std::sin(0.5 * th)) / x;
    }
    const Vec3<double> Tw = cross(T, w);
    return w + 0.5 * Tw + c * cross(T, Tw);
  }

  /// N(T, T') = d/dt[J_r(T)] T' = (T.T') (k1 T x T' + k2 T x (T x T')) + k3 T' x (T x T').
  static Vec3<double> nonlinear(const Vec3<double>& T, const Vec3<double>& dT) {
    const double x = squared_norm(T), th = std::sqrt(x);
    double k1, k2, k3;
    if (x < 0.25) {
      // k1 = (2(1 - cos) - th sin)/th^4 = sum_{m>=2} (-1)^(m+1) (2-2m) th^(2m-4) / (2m)!
      k1 = series(x, [](int i) {
        const int m = i + 2;
        return (m % 2 ? 1.0 : -1.0) * (2.0 - 2 * m) / fact(2 * m);
      });
      // k2 = (-2 th + 3 sin - th cos)/th^5 = sum_{m>=2} (-1)^m (2-2m) th^(2m-4) / (2m+1)!
      k2 = series(x, [](int i) {
        const int m = i + 2;
        return (m % 2 ? -1.0 : 1.0) * (2.0 - 2 * m) / fact(2 * m + 1);
      });
      k3 = series(x, [](int m) { return (m % 2 ? -1.0 : 1.0) / fact(2 * m + 3); });
    } else {
      k1 = (2 * (1 - std::cos(th)) - th * std::sin(th)) / (x * x);
      k2 = (-2 * th + 3 * std::sin(th) - th * std::cos(th)) / (x * x * th);
      k3 = (th - std::sin(th)) / (x * th);
    }
    const Vec3<double> cp = cross(T, dT);
    return dot(T, dT) * (k1 * cp + k2 * cross(T, cp)) + k3 * cross(dT, cp);
  }

  /// One linear solve for the knot rates with the nonlinear terms N held fixed.
  std::vector<Vec3<double>> solve_rates(const std::vector<Vec3<double>>& N, Ends ends) const {
    using M3 = Eigen::Matrix3d;
    using V3e = Eigen::Vector3d;
    const std::size_t n = h_.size();
    auto Jr = [](const Vec3<double>& T) {  // J_r(T) as a matrix
      M3 m;
      for (int c = 0; c < 3; ++c) {
        Vec3<double> e{};
        e[static_cast<std::size_t>(c)] = 1;
        const Vec3<double> col = right_jacobian(T, e);
        m.col(c) << col[0], col[1], col[2];
      }
      return m;
    };
    auto Jr_inv = [](const Vec3<double>& T) {
      M3 m;
      for (int c = 0; c < 3; ++c) {
        Vec3<double> e{};
        e[static_cast<std::size_t>(c)] = 1;
        const Vec3<double> col = to_rotvec_rate(T, e);
        m.col(c) << col[0], col[1], col[2];
      }
      return m;
    };
    auto ev = [](const Vec3<double>& v) { return V3e(v[0], v[1], v[2]); };
    std::vector<M3> L(n + 1, M3::Zero()), D(n + 1, M3::Zero()), U(n + 1, M3::Zero());
    std::vector<V3e> b(n + 1, V3e::Zero());
    const bool chord = ends == Ends::chord;
    if (chord) {
      D[0].setIdentity();
      b[0] = ev(theta_[0] / h_[0]);
      D[n].setIdentity();
      b[n] = ev(theta_[n - 1] / h_[n - 1]);
    } else {
      D[0] = (4 / h_[0]) * M3::Identity();
      U[0] = (2 / h_[0]) * Jr_inv(theta_[0]);
      b[0] = ev((6 / (h_[0] * h_[0])) * theta_[0]);
      const double hl = h_[n - 1];
      L[n] = (2 / hl) * Jr(theta_[n - 1]);
      D[n] = (4 / hl) * M3::Identity();
      b[n] = ev((6 / (hl * hl)) * theta_[n - 1] - N[n - 1]);
    }
    for (std::size_t j = 1; j < n; ++j) {
      const double hl = h_[j - 1], hr = h_[j];
      L[j] = (2 / hl) * Jr(theta_[j - 1]);
      D[j] = (4 * (1 / hl + 1 / hr)) * M3::Identity();
      U[j] = (2 / hr) * Jr_inv(theta_[j]);
      b[j] = ev((6 / (hl * hl)) * theta_[j - 1] + (6 / (hr * hr)) * theta_[j] - N[j - 1]);
    }
    for (std::size_t j = 1; j <= n; ++j) {  // block Thomas (diagonally dominant)
      const M3 m = L[j] * D[j - 1].inverse();
      D[j] -= m * U[j - 1];
      b[j] -= m * b[j - 1];
    }
    std::vector<Vec3<double>> w(n + 1);
    V3e next = D[n].inverse() * b[n];
    w[n] = Vec3<double>{next(0), next(1), next(2)};
    for (std::size_t j = n; j-- > 0;) {
      next = D[j].inverse() * (b[j] - U[j] * next);
      w[j] = Vec3<double>{next(0), next(1), next(2)};
    }
    return w;
  }

  std::vector<double> t_, h_;
  std::vector<SO3<double>> R_;
  std::vector<Vec3<double>> theta_, w_;
  int iterations_ = 0;
};

}  // namespace rcubic::bench
