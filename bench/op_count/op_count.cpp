// Operation count of one x^(t) or V^2(t) evaluation (issue 4: "state the flop and trig count
// per evaluation"). Evaluates one of them N times on Example 10 (delta = 0.05); op_count.py
// runs this under callgrind with per-instruction counts and classifies the executed
// instructions with objdump. usage: rcubic-op-count N x|V2
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <rcubic/approx.hpp>

int main(int argc, char** argv) {
  if (argc != 3 || (std::strcmp(argv[2], "x") != 0 && std::strcmp(argv[2], "V2") != 0)) {
    std::fprintf(stderr, "usage: rcubic-op-count N x|V2\n");
    return 2;
  }
  using V3 = rcubic::Vec3<double>;
  const int n = std::atoi(argv[1]);
  const bool x = std::strcmp(argv[2], "x") == 0;
  const rcubic::LieQuadratic<double> lq(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                        V3{0.0125, 0.0125, 0.0125});
  const rcubic::NearlyGeodesic<double> ng(lq, rcubic::SO3<double>(), V3{1, 0, 0});
  double times[64];
  for (int i = 0; i < 64; ++i)
    times[i] = 2.0 * (i + 1) / 64;  // the window of the single-evaluation benchmarks
  volatile double sink = 0;
  for (int i = 0; i < n; ++i) {
    const double t = times[i & 63];
    sink = sink + (x ? ng.x(t).matrix().m[1] : ng.V2(t)[1]);
  }
  std::printf("%.17g\n", static_cast<double>(sink));
  return 0;
}
