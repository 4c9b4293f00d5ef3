#pragma once
// The two cases of bench_cases.hpp, built from the legacy headers (see README.md).
#include <vector>

#include "rcubic/approx.hpp"

namespace rcubic::legacy_bench {

using V3 = Vec3<double>;

inline const std::vector<NearlyGeodesic<double>>& approximants() {
  static const std::vector<NearlyGeodesic<double>> ng{
      NearlyGeodesic<double>(
          LieQuadratic<double>(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125}),
          SO3<double>(), V3{1, 0, 0}),
      NearlyGeodesic<double>(
          LieQuadratic<double>(0.7, 1.7 * V3{0.3, -0.8, 0.5} + 0.05 * V3{0.3, 0.5, -0.2},
                               0.05 * V3{0.2, -0.4, 0.3}, 0.05 * V3{-0.3, 0.2, 0.4}),
          SO3<double>::exp(V3{0.4, -1.1, 0.3}), 1.7 * V3{0.3, -0.8, 0.5}),
  };
  return ng;
}

/// bench_cases.hpp's grid: n times in (t0, t0 + span].
inline std::vector<double> grid(double t0, double span, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    t[static_cast<std::size_t>(i)] = t0 + span * (i + 1) / n;
  return t;
}

}  // namespace rcubic::legacy_bench
