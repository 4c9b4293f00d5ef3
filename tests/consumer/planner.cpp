// A planner built against rcubic::precompiled (RCUBIC_PRECOMPILED: the spline solver and the
// planning functions come from the library); exits 0 when the answers are right.
#include <cmath>
#include <cstdio>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <vector>

#if !defined(RCUBIC_PRECOMPILED)
#error "planner.cpp is the rcubic::precompiled consumer: link rcubic::precompiled"
#endif

int main() {
  using V3 = rcubic::Vec3<double>;
  // Two keyframes 1.2 rad apart about e3, 2 s apart, natural ends: the spline is the geodesic
  // at constant rate 1.2 / 2 = 0.6 rad/s, and retiming it to 0.3 rad/s doubles its duration.
  const std::vector<rcubic::Keyframe> keys{{0.0, rcubic::SO3<double>()},
                                           {2.0, rcubic::SO3<double>::exp(V3{0, 0, 1.2})}};
  const rcubic::CubicSpline spline(keys, rcubic::EndCondition::natural(),
                                   rcubic::EndCondition::natural());
  const double rate = rcubic::max_rate(spline).value;
  const auto slower = rcubic::retimed_uniform(spline, rcubic::Limits{.max_rate = 0.3}).spline;
  const double duration = slower.times().back();
  std::printf("max rate %.12f (exact 0.6), retimed duration %.12f (exact 4)\n", rate, duration);
  return std::abs(rate - 0.6) < 1e-9 && std::abs(duration - 4.0) < 1e-9 ? 0 : 1;
}
