// Run under valgrind by ctest: one natural and one clamped spline solve with evaluation, and
// one failure path (times not increasing). Exit status 0 means the answers were sane; valgrind
// adds its own status for leaks and errors.
#include <cmath>
#include <rcubic/spline.hpp>
#include <vector>

int main() {
  using V3 = rcubic::Vec3<double>;
  std::vector<rcubic::Keyframe> keys;
  for (int i = 0; i < 6; ++i) {
    const double s = 0.5 * i;
    keys.push_back({1.0 * i, rcubic::SO3<double>::exp(V3{s, 0.2 * std::cos(s), 0.1 * s})});
  }
  const rcubic::CubicSpline natural(keys, rcubic::EndCondition::natural(),
                                    rcubic::EndCondition::natural());
  const rcubic::CubicSpline clamped(keys, rcubic::EndCondition::clamped(V3{0.5, 0, 0}),
                                    rcubic::EndCondition::clamped(V3{0.5, 0, 0}));
  for (const auto* s : {&natural, &clamped}) {
    if (!(s->residual() <= 1e-10)) return 1;
    for (int j = 0; j <= 50; ++j) {
      const auto p = s->evaluate(0.1 * j);
      if (!rcubic::isfinite(p.V) || !rcubic::isfinite(p.x.matrix())) return 1;
    }
  }
  std::vector<rcubic::Keyframe> bad = keys;
  bad[3].t = bad[2].t;
  try {
    const rcubic::CubicSpline s(bad, rcubic::EndCondition::natural(),
                                rcubic::EndCondition::natural());
    return 1;
  } catch (const rcubic::invalid_argument&) {
    return 0;  // the failure path must free everything too
  }
}
