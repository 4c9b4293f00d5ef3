// A new user's planner: one translation unit that builds a spline through keyframes, finds its
// exact peak rate and acceleration, retimes it to limits, optimises its knot times and samples
// the result. bench/compile_time.sh compiles it header-only and against rcubic::precompiled
// (-DRCUBIC_PRECOMPILED); run it to check that both builds plan the same motion.
#include <cstdio>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <vector>

int main() {
  using rcubic::SO3;
  using V3 = rcubic::Vec3<double>;
  std::vector<rcubic::Keyframe> keys;
  SO3<double> R;
  for (int i = 0; i <= 6; ++i) {
    keys.push_back(rcubic::Keyframe{0.7 * i + 0.1 * (i % 3), R});
    R = R * SO3<double>::exp(V3{0.4, 0.2 * (i % 2), -0.3});
  }
  const rcubic::CubicSpline spline(keys, rcubic::EndCondition::natural(),
                                   rcubic::EndCondition::natural());
  const rcubic::Extremum rate = rcubic::max_rate(spline);
  const rcubic::Extremum acceleration = rcubic::max_acceleration(spline);
  const rcubic::Limits limits{.max_rate = 1.0, .max_acceleration = 2.0};
  const auto uniform = rcubic::retimed_uniform(spline, limits);
  const auto retimed = rcubic::retimed(spline, limits);
  const auto optimised = rcubic::optimise_times(retimed.spline);
  const auto samples = rcubic::sample_uniform(optimised.spline, 50);
  const auto quaternions = rcubic::quaternion_stream(std::span(samples));
  std::printf("max |V| %.6f at %.4f, max |V'| %.6f at %.4f\n", rate.value, rate.t,
              acceleration.value, acceleration.t);
  std::printf("duration: uniform %.6f, retimed %.6f, optimised %.6f (J %.6g -> %.6g)\n",
              uniform.spline.times().back(), retimed.spline.times().back(),
              optimised.spline.times().back(), optimised.energy_before, optimised.energy_after);
  std::printf("%zu samples, last quaternion %.6f %.6f %.6f %.6f\n", samples.size(),
              quaternions.back()[0], quaternions.back()[1], quaternions.back()[2],
              quaternions.back()[3]);
  return 0;
}
