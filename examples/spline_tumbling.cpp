// Example: a natural Riemannian cubic spline through 8 keyframes of a tumbling body, beside
// the C^2 rotation-vector cubic spline (the construction of scipy's RotationSpline, with
// natural ends) through the same keyframes.
//
// The keyframes sample a torque-free rigid body with principal moments (1, 2, 3) spun up
// near its unstable intermediate axis (Euler's equations, integrated here by RK4 only to
// make the keyframes), at t = 0, 1, ..., 7 s. Writes <outdir>/spline_tumbling.csv with
// t, |V| and |V'| of both splines and the body z-axis x(t) e3 of both, and
// <outdir>/spline_tumbling_keys.csv with the keyframes' body z-axes, for
// examples/plot_spline_tumbling.gp; prints J and the peak |V'| of both.
#include <algorithm>
#include <array>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <rcubic/spline.hpp>

#include "../support/rotvec_spline_baseline.hpp"

namespace {

using V3 = rcubic::Vec3<double>;
using rcubic::SO3;

/// Torque-free rigid body: I w' = (I w) x w (body frame), x' = x hat(w).
std::vector<rcubic::Keyframe> tumbling_keyframes() {
  const V3 I{1, 2, 3};
  auto rate = [&](const V3& w) {
    const V3 L{I[0] * w[0], I[1] * w[1], I[2] * w[2]};
    const V3 c = rcubic::cross(L, w);
    return V3{c[0] / I[0], c[1] / I[1], c[2] / I[2]};
  };
  V3 w{0.5, 1.5, 0.3};  // near the intermediate axis: it flips over
  SO3<double> x = SO3<double>::exp(V3{0.3, -0.2, 0.5});
  std::vector<rcubic::Keyframe> keys{{0.0, x}};
  const int per_second = 2000;
  const double h = 1.0 / per_second;
  for (int k = 1; k <= 7; ++k) {
    for (int i = 0; i < per_second; ++i) {
      // RK4 on w; x advanced by the midpoint rate (the keyframes only need to be plausible).
      const V3 k1 = rate(w), k2 = rate(w + 0.5 * h * k1), k3 = rate(w + 0.5 * h * k2),
               k4 = rate(w + h * k3);
      const V3 wmid = w + (0.5 * h) * k1;
      x = x * SO3<double>::exp(h * wmid);
      w = w + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    keys.push_back({static_cast<double>(k), x});
  }
  return keys;
}

V3 body_z(const SO3<double>& x) {
  return x * V3{0, 0, 1};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string outdir = argc > 1 ? argv[1] : ".";
    const auto keys = tumbling_keyframes();
    const rcubic::CubicSpline spline(keys, rcubic::EndCondition::natural(),
                                     rcubic::EndCondition::natural());
    const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);

    const std::string path = outdir + "/spline_tumbling.csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
    std::fprintf(f, "t,V,dV,V_base,dV_base,z1,z2,z3,zb1,zb2,zb3\n");
    double peak = 0, peak_base = 0;
    const int samples = 1400;
    for (int i = 0; i <= samples; ++i) {
      const double t = i == samples ? keys.back().t : keys.back().t * i / samples;
      const auto s = spline.evaluate(t);
      const auto b = base.evaluate(t);
      peak = std::max(peak, rcubic::norm(s.dV));
      peak_base = std::max(peak_base, rcubic::norm(b.dV));
      const V3 z = body_z(s.x), zb = body_z(b.x);
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t,
                   rcubic::norm(s.V), rcubic::norm(s.dV), rcubic::norm(b.V), rcubic::norm(b.dV),
                   z[0], z[1], z[2], zb[0], zb[1], zb[2]);
    }
    if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
    const std::string kpath = outdir + "/spline_tumbling_keys.csv";
    std::FILE* k = std::fopen(kpath.c_str(), "w");
    if (k == nullptr) throw std::runtime_error("cannot write " + kpath);
    std::fprintf(k, "t,z1,z2,z3\n");
    for (const auto& key : keys) {
      const V3 z = body_z(key.R);
      std::fprintf(k, "%.17g,%.17g,%.17g,%.17g\n", key.t, z[0], z[1], z[2]);
    }
    if (std::fclose(k) != 0) throw std::runtime_error("cannot write " + kpath);

    std::printf("Natural spline through 8 keyframes of a tumbling body (I = 1, 2, 3)\n");
    std::printf(
        "Riemannian cubic spline: J = %.6f, peak |V'| = %.4f rad/s^2, %d Newton "
        "iterations, residual %.2g\n",
        spline.energy(), peak, spline.iterations(), spline.residual());
    std::printf("rotation-vector spline:  J = %.6f, peak |V'| = %.4f rad/s^2 (J ratio %.4f)\n",
                base.energy(), peak_base, base.energy() / spline.energy());
    std::printf("wrote %s and %s\n", path.c_str(), kpath.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spline_tumbling: %s\n", e.what());
    return 2;
  }
}
