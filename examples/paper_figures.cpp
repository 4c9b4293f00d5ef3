// Data for the paper's Figures 1, 2 and 3, from rcubic's own output (CVODE and the closed
// forms); examples/plot_figure*.gp turn them into PNGs (run by the demo preset).
//
//   Figure 1: Example 9, V (CVODE), V^1, V^2 and the degree-2 Taylor polynomial, t in [0, 5]
//   Figure 2: the same for t in [0, 25] (without Taylor)
//   Figure 3: Example 10 (delta = 0.05), second rows of x (CVODE) and of x^ on [0, 10]
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/cvode.hpp>

namespace {

using V3 = rcubic::Vec3<double>;

struct File {
  explicit File(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
    if (f_ == nullptr) throw std::runtime_error("cannot write " + path);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  ~File() {
    if (f_ != nullptr) std::fclose(f_);
  }
  std::FILE* get() const { return f_; }
  void close() {
    const int rc = std::fclose(f_);
    f_ = nullptr;
    if (rc != 0) throw std::runtime_error("cannot write " + path_);
  }

 private:
  std::string path_;
  std::FILE* f_;
};

rcubic::CvodeOptions tight() {
  rcubic::CvodeOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-15;
  return o;
}

void put(std::FILE* f, const V3& v) {
  std::fprintf(f, ",%.10g,%.10g,%.10g", v[0], v[1], v[2]);
}

/// Example 9 on [0, T]: t, V, V^1, V^2, Taylor (degree 2 about t0).
void example9(const std::string& path, double T) {
  const rcubic::LieQuadratic<double> lq(0.0, V3{1.005, 0.006, -0.01}, V3{-0.005, -0.00449, 0},
                                        V3{0.001, -0.005, 0.005});
  const rcubic::NearlyGeodesic<double> approx(lq, rcubic::SO3<double>(), V3{1, 0, 0});
  std::vector<double> times;
  for (int i = 0; i <= 1000; ++i)
    times.push_back(T * i / 1000.0);
  const auto sol = rcubic::solve_cvode(lq, rcubic::SO3<double>(), times, tight());
  File out(path);
  std::fprintf(out.get(), "# t,V(3),V1hat(3),V2hat(3),taylor2(3)\n");
  double e1 = 0, e2 = 0, et = 0;
  for (const auto& s : sol.samples) {
    const V3 taylor = lq.V0() + s.t * lq.dV0() + (s.t * s.t / 2) * lq.ddV0();
    std::fprintf(out.get(), "%.6g", s.t);
    put(out.get(), s.V);
    put(out.get(), approx.V1(s.t));
    put(out.get(), approx.V2(s.t));
    put(out.get(), taylor);
    std::fprintf(out.get(), "\n");
    e1 = std::max(e1, rcubic::norm(s.V - approx.V1(s.t)));
    e2 = std::max(e2, rcubic::norm(s.V - approx.V2(s.t)));
    et = std::max(et, rcubic::norm(s.V - taylor));
  }
  out.close();
  std::printf("Example 9 on [0, %g]: max|V - V^1| = %.3g, max|V - V^2| = %.3g, Taylor %.3g\n", T,
              e1, e2, et);
}

/// Example 10 (delta = 0.05): t, second row of x, second row of x^.
void example10(const std::string& path) {
  const double delta = 0.05;
  const rcubic::LieQuadratic<double> lq(0.0, V3{1, delta, 0}, V3{0, 0, delta / 2},
                                        V3{delta / 4, delta / 4, delta / 4});
  const rcubic::NearlyGeodesic<double> approx(lq, rcubic::SO3<double>(), V3{1, 0, 0});
  std::vector<double> times;
  for (int i = 0; i <= 1000; ++i)
    times.push_back(i / 100.0);
  const auto sol = rcubic::solve_cvode(lq, rcubic::SO3<double>(), times, tight());
  File out(path);
  std::fprintf(out.get(), "# t,x row 2 (3),xhat row 2 (3)\n");
  std::printf("Example 10 (delta = 0.05): ||x - x^||_F at t =");
  for (const auto& s : sol.samples) {
    const auto xh = approx.x(s.t).matrix();
    std::fprintf(out.get(), "%.6g", s.t);
    put(out.get(), s.x.matrix().row(1));
    put(out.get(), xh.row(1));
    std::fprintf(out.get(), "\n");
    const int i = static_cast<int>(s.t * 100 + 0.5);
    if (i % 100 == 0 && i > 0) {
      std::printf(" %d: %.2g", i / 100, rcubic::frobenius_norm(s.x.matrix() - xh));
    }
  }
  std::printf("\n");
  out.close();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string dir = argc > 1 ? argv[1] : ".";
    example9(dir + "/figure1.csv", 5.0);
    example9(dir + "/figure2.csv", 25.0);
    example10(dir + "/figure3.csv");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "paper_figures: %s\n", e.what());
    return 2;
  }
}
