#pragma once
// The two benchmark cases of issue 4 and their reference solutions (CVODE at rtol 1e-13),
// shared by every benchmark so that each row reports its error against the same reference.

#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/cvode.hpp>

namespace rcubic::bench {

using V3 = Vec3<double>;

struct Case {
  const char* name;
  LieQuadratic<double> data;
  SO3<double> x0;
  V3 D;  ///< the constant of the closed forms
};

/// Example 10 (delta = 0.05), and an oblique case with t0 != 0, x0 != I, D off the axes.
inline const std::vector<Case>& cases() {
  static const std::vector<Case> c{
      {"example10",
       LieQuadratic<double>(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125}),
       SO3<double>(), V3{1, 0, 0}},
      {"oblique",
       LieQuadratic<double>(0.7, 1.7 * V3{0.3, -0.8, 0.5} + 0.05 * V3{0.3, 0.5, -0.2},
                            0.05 * V3{0.2, -0.4, 0.3}, 0.05 * V3{-0.3, 0.2, 0.4}),
       SO3<double>::exp(V3{0.4, -1.1, 0.3}), 1.7 * V3{0.3, -0.8, 0.5}},
  };
  return c;
}

/// The time window of the single-evaluation rows: [t0, t0 + kShortSpan], where the closed
/// forms are meant to be used (nearly geodesic regime).
inline constexpr double kShortSpan = 2.0;
/// The window of the amortised CVODE rows (issue 4): [t0, t0 + 10].
inline constexpr double kLongSpan = 10.0;

inline std::vector<double> grid(double t0, double span, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    t[static_cast<std::size_t>(i)] = t0 + span * (i + 1) / n;
  return t;
}

/// Reference samples at `times` (CVODE Adams, rtol 1e-13, atol 1e-16).
inline std::vector<CubicState<double>> reference(const Case& c, const std::vector<double>& times) {
  CvodeOptions o;
  o.rtol = 1e-13;
  o.atol = 1e-16;
  o.max_steps_between_outputs = 1000000;
  return solve_cvode(c.data, c.x0, times, o).samples;
}

inline double attitude_error(const Mat3<double>& a, const Mat3<double>& b) {
  return frobenius_norm(a - b);
}

/// The max errors of V and x of `got` against `ref` (same times) as the counters
/// max_error_V and max_error_x of a benchmark row, so every row is a (cost, error) point.
template <class Sample>
void report_errors(benchmark::State& state, const std::vector<Sample>& got,
                   const std::vector<CubicState<double>>& ref) {
  double ev = 0, ex = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ev = std::max(ev, norm(got[k].V - ref[k].V));
    ex = std::max(ex, attitude_error(got[k].x.matrix(), ref[k].x.matrix()));
  }
  state.counters["max_error_V"] = ev;
  state.counters["max_error_x"] = ex;
}

}  // namespace rcubic::bench
