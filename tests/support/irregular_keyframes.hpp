#pragma once
// The hard keyframe families of the spline solver's convergence tests and benchmark (one
// generator per family, seeded): used by tests/test_spline.cpp, tests/test_convergence.cpp and
// bench/bench_spline.cpp.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::test {

/// The hard families of issue 10: 50 keyframes (or `count`), angle per interval uniform in
/// [amin, amax], mean angular speed (angle / interval) a clamped random walk in log with
/// adjacent ratios up to `ratio` (so intervals spread over up to two decades).
inline std::vector<rcubic::Keyframe> irregular_walk(double amax, double ratio, unsigned seed,
                                                    int count = 50, double amin = 0.2) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> g(0, 1);
  auto unit = [&] {
    const rcubic::Vec3<double> v{g(rng), g(rng), g(rng)};
    return v / rcubic::norm(v);
  };
  std::vector<rcubic::Keyframe> keys;
  rcubic::SO3<double> R = rcubic::SO3<double>::exp(2.0 * unit());
  double t = 0, log_speed = 0;
  for (int i = 0; i < count; ++i) {
    keys.push_back({t, R});
    const double a = amin + (amax - amin) * U(rng);
    if (i > 0) log_speed += std::log(ratio) * (2 * U(rng) - 1);
    log_speed = std::clamp(log_speed, -std::log(ratio), std::log(ratio));
    R = R * rcubic::SO3<double>::exp(a * unit());
    t += a / std::exp(log_speed);
  }
  return keys;
}

/// irregular_walk closed into a loop for periodic ends: a 51st (count + 1st) keyframe, the
/// first one's rotation, after the mean angular speed's time for the closing angle (at least
/// 0.2 rad).
inline std::vector<rcubic::Keyframe> irregular_loop(double amax, double ratio, unsigned seed,
                                                    int count = 50) {
  auto keys = irregular_walk(amax, ratio, seed, count);
  double speed = 0;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    speed +=
        rcubic::norm((keys[k].R.inverse() * keys[k + 1].R).log()) / (keys[k + 1].t - keys[k].t);
  }
  speed /= static_cast<double>(keys.size() - 1);
  const double closing = rcubic::norm((keys.back().R.inverse() * keys.front().R).log());
  keys.push_back({keys.back().t + std::max(closing, 0.2) / speed, keys.front().R});
  return keys;
}

/// Issue 10's smooth motions sampled at irregular times: 50 keyframes of the rotation x' =
/// x hat(w(t)), w(t) a sum of three random sinusoids per axis scaled so that max |w| = 6 rad/s
/// on the samples of the integration, sampled at intervals h = hmax 10^(-d u), u uniform in
/// [0, 1] and d = 1 + (seed % 2) decades (odd seeds: two decades, even seeds: one). The motion
/// is integrated by the exponential midpoint rule with steps of at most 1e-3 s (how accurately
/// does not matter: the keyframes are the data).
inline std::vector<rcubic::Keyframe> smooth_irregular_motion(double hmax, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const double decades = 1 + (seed % 2);
  std::vector<double> t{0};
  for (int i = 1; i < 50; ++i)
    t.push_back(t.back() + hmax * std::pow(10.0, -decades * U(rng)));
  double amp[3][3], freq[3][3], phase[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int j = 0; j < 3; ++j) {
      amp[a][j] = 2 * U(rng) - 1;
      freq[a][j] = 0.5 + 2.5 * U(rng);
      phase[a][j] = 6.283185307179586 * U(rng);
    }
  }
  auto raw = [&](double tt) {
    rcubic::Vec3<double> w{};
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < 3; ++j)
        w[a] += amp[a][j] * std::sin(freq[a][j] * tt + phase[a][j]);
    }
    return w;
  };
  const int steps_per_unit = 1000;
  const int total = static_cast<int>(std::ceil(t.back() * steps_per_unit));
  double peak = 0;
  for (int i = 0; i <= total; ++i)
    peak = std::max(peak, rcubic::norm(raw(t.back() * i / total)));
  const double scale = 6.0 / peak;
  std::vector<rcubic::Keyframe> keys;
  rcubic::SO3<double> R = rcubic::SO3<double>::exp(rcubic::Vec3<double>{0.3, -0.5, 0.2});
  keys.push_back({t[0], R});
  for (std::size_t k = 1; k < t.size(); ++k) {
    const int m = static_cast<int>(std::ceil((t[k] - t[k - 1]) * steps_per_unit));
    const double dt = (t[k] - t[k - 1]) / m;
    for (int i = 0; i < m; ++i)
      R = R * rcubic::SO3<double>::exp((scale * dt) * raw(t[k - 1] + (i + 0.5) * dt));
    keys.push_back({t[k], R});
  }
  return keys;
}

}  // namespace rcubic::test
