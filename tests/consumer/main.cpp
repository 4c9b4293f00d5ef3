// Uses the installed package through the umbrella header; exits 0 when the answer is right.
#include <cmath>
#include <cstdio>
#include <rcubic/rcubic.hpp>
#include <vector>

int main() {
  using V3 = rcubic::Vec3<double>;
  // A cubically reparameterised geodesic about e3: x(t) = exp((t + t^2/2) hat(e3)).
  const rcubic::LieQuadratic<double> lq(0.0, V3{0, 0, 1}, V3{0, 0, 1}, V3{});
  const auto sol = rcubic::solve_cvode(lq, rcubic::SO3<double>(), std::vector<double>{1.0});
  const double angle = sol.samples.back().x.log()[2];
  std::printf("rotation angle at t = 1: %.12f (exact 1.5)\n", angle);
  return std::abs(angle - 1.5) < 1e-8 ? 0 : 1;
}
