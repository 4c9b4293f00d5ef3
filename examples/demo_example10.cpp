// Demo: the paper's Example 10 (delta = 0.05) integrated by CVODE over [0, 10].
//
// Prints the second rows of x(t) at t = 0, 1, ..., 10 (the labelled blue points of the paper's
// Figure 3) and writes the dense curve to <outdir>/example10_second_rows.csv for the gnuplot
// script examples/plot_example10_sphere.gp.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <rcubic/integrators/cvode.hpp>

int main(int argc, char** argv) {
  try {
    const std::string outdir = argc > 1 ? argv[1] : ".";
    using V3 = rcubic::Vec3<double>;
    const double delta = 0.05;
    // Eq. (17): V(0) = (1,0,0) + delta (0,1,0), V'(0) = delta (0,0,1)/2, V''(0) = delta (1,1,1)/4.
    const rcubic::LieQuadratic<double> example10(0.0, V3{1, delta, 0}, V3{0, 0, delta / 2},
                                                 V3{delta / 4, delta / 4, delta / 4});
    rcubic::CvodeOptions opts;
    opts.rtol = 1e-12;
    opts.atol = 1e-15;

    std::vector<double> times;
    for (int i = 0; i <= 1000; ++i)
      times.push_back(i / 100.0);
    const auto sol = rcubic::solve_cvode(example10, rcubic::SO3<double>(), times, opts);

    std::printf("Example 10 (delta = %.2f): second rows of x(t), CVODE Adams rtol 1e-12\n", delta);
    std::printf("%4s %21s %21s %21s\n", "t", "x21", "x22", "x23");
    for (std::size_t i = 0; i < sol.samples.size(); i += 100) {
      const auto& s = sol.samples[i];
      const auto r = s.x.matrix().row(1);
      std::printf("%4.0f %21.17f %21.17f %21.17f\n", s.t, r[0], r[1], r[2]);
    }
    std::printf("steps = %ld, rhs evaluations = %ld, max drift before projection = %.3g\n",
                sol.stats.steps, sol.stats.rhs_evals, sol.max_drift);

    const std::string path = outdir + "/example10_second_rows.csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
    std::fprintf(f, "t,x21,x22,x23\n");
    for (const auto& s : sol.samples) {
      const auto r = s.x.matrix().row(1);
      std::fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", s.t, r[0], r[1], r[2]);
    }
    if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
    std::printf("wrote %s\n", path.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "demo_example10: %s\n", e.what());
    return 2;
  }
}
