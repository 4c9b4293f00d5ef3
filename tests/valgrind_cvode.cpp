// Run under valgrind by ctest: one CVODE integration (Adams and BDF) and one failure path.
// Exit status 0 means the answers were sane; valgrind adds its own status for leaks/errors.
#include <rcubic/integrators/cvode.hpp>
#include <vector>

int main() {
  using V3 = rcubic::Vec3<double>;
  const rcubic::LieQuadratic<double> example9(0.0, V3{1.005, 0.006, -0.01},
                                              V3{-0.005, -0.00449, 0.0}, V3{0.001, -0.005, 0.005});
  const std::vector<double> times{0.0, 1.0, 5.0, 10.0, 25.0};
  for (auto method : {rcubic::CvodeMethod::adams, rcubic::CvodeMethod::bdf}) {
    rcubic::CvodeOptions opts;
    opts.method = method;
    const auto sol = rcubic::solve_cvode(example9, rcubic::SO3<double>(), times, opts);
    if (sol.samples.size() != times.size() || !(sol.max_drift < 1e-6)) return 1;
  }
  rcubic::CvodeOptions few;
  few.max_steps_between_outputs = 3;
  try {
    (void)rcubic::solve_cvode(example9, rcubic::SO3<double>(), times, few);
    return 1;
  } catch (const rcubic::solver_error&) {
    return 0;  // the failure path must free everything too
  }
}
