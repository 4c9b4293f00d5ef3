// Example: a pose trajectory (attitude and position) through 10 keyframes, retimed to a speed
// limit, a linear acceleration limit and an angular rate limit with one time law for both
// parts (rcubic/pose.hpp).
//
// The keyframes are a camera flying a loose loop around a point while turning to face it, at
// t = 0, 1, ..., 9 s with rest at both ends (clamped V = 0 and p' = 0). Writes, for
// examples/plot_pose_trajectory.gp:
//   <outdir>/pose_trajectory.csv       t, p (3), |V|, |V'|, |p'|, |p''| of the retimed spline;
//   <outdir>/pose_trajectory_axes.csv  p and the body axes x e1, x e2, x e3 at 24 times;
//   <outdir>/pose_trajectory_keys.csv  the keyframe positions;
//   <outdir>/pose_trajectory_limits.csv the three limits;
// and prints the durations and the exact maxima before and after retiming.
#include <cmath>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <rcubic/pose.hpp>

namespace {

using V3 = rcubic::Vec3<double>;
using rcubic::SO3;

constexpr double kMaxSpeed = 1.5;               // m/s
constexpr double kMaxLinearAcceleration = 0.8;  // m/s^2
constexpr double kMaxRate = 0.6;                // rad/s

struct Keys {
  std::vector<rcubic::Keyframe> keys;
  std::vector<V3> positions;
};

/// Ten poses on a loop of radius 3 m about the origin, rising and falling, each turned to
/// look at the origin (body e1 towards it, body e3 up) with a roll that varies.
Keys flight() {
  Keys k;
  for (int i = 0; i < 10; ++i) {
    const double a = 0.7 * i;
    const V3 p{3 * std::cos(a), 3 * std::sin(a), 1.0 + 0.8 * std::sin(0.9 * i)};
    const SO3<double> heading = SO3<double>::exp(V3{0, 0, a + M_PI});
    const SO3<double> roll = SO3<double>::exp(V3{0.3 * std::sin(1.3 * i), 0, 0});
    k.keys.push_back({static_cast<double>(i), heading * roll});
    k.positions.push_back(p);
  }
  return k;
}

void write(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr || std::fputs(text.c_str(), f) < 0 || std::fclose(f) != 0) {
    throw std::runtime_error("cannot write " + path);
  }
}

std::string row(std::initializer_list<double> values) {
  std::string s;
  char buf[32];
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "%s%.10g", s.empty() ? "" : ",", v);
    s += buf;
  }
  return s + "\n";
}

void report(const char* name, const rcubic::PoseSpline<>& s) {
  std::printf(
      "%s: duration %.4f s, max |V| %.4f rad/s, max |V'| %.4f rad/s^2, max |p'| %.4f m/s, "
      "max |p''| %.4f m/s^2\n",
      name, s.times().back() - s.times().front(), rcubic::max_rate(s).value,
      rcubic::max_acceleration(s).value, rcubic::max_speed(s).value,
      rcubic::max_linear_acceleration(s).value);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string dir = argc > 1 ? argv[1] : ".";
    const Keys k = flight();
    const rcubic::PoseEndCondition rest{rcubic::EndCondition::clamped(V3{}),
                                        rcubic::LinearEndCondition::clamped(V3{})};
    const rcubic::PoseSpline<> s(k.keys, k.positions, rest, rest);
    report("as keyed", s);
    const rcubic::Limits limits{.max_rate = kMaxRate,
                                .max_speed = kMaxSpeed,
                                .max_linear_acceleration = kMaxLinearAcceleration};
    const rcubic::PoseSpline<> u = rcubic::retimed_uniform(s, limits).spline;
    report("uniform retiming", u);
    const auto r = rcubic::retimed(s, limits);
    report("per-interval retiming", r.spline);

    const rcubic::PoseSpline<>& p = r.spline;
    const auto samples = rcubic::sample_at_rate(p, 50.0);  // 50 Hz, and t_n
    std::string table = "t,px,py,pz,rate,accel,speed,linear_accel\n";
    for (const auto& e : samples) {
      table += row({e.t, e.p[0], e.p[1], e.p[2], rcubic::norm(e.V), rcubic::norm(e.dV),
                    rcubic::norm(e.dp), rcubic::norm(e.ddp)});
    }
    write(dir + "/pose_trajectory.csv", table);
    std::string axes = "px,py,pz,e1x,e1y,e1z,e2x,e2y,e2z,e3x,e3y,e3z\n";
    for (const auto& e : rcubic::sample_uniform(p, 24)) {
      const V3 a = e.x * V3{1, 0, 0}, b = e.x * V3{0, 1, 0}, c = e.x * V3{0, 0, 1};
      axes += row({e.p[0], e.p[1], e.p[2], a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
    }
    write(dir + "/pose_trajectory_axes.csv", axes);
    std::string keys = "px,py,pz\n";
    for (const auto& q : k.positions)
      keys += row({q[0], q[1], q[2]});
    write(dir + "/pose_trajectory_keys.csv", keys);
    write(dir + "/pose_trajectory_limits.csv",
          "rate,speed,linear_accel\n" + row({kMaxRate, kMaxSpeed, kMaxLinearAcceleration}));
    std::printf("wrote %s/pose_trajectory*.csv (%zu samples)\n", dir.c_str(), samples.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pose_trajectory: %s\n", e.what());
    return 1;
  }
}
