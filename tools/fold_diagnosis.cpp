// Where the spline solver's continuation stops, is there a fold? (include/rcubic/spline/README.md,
// "Globalisation"). For one of the hard keyframe sets (tests/support/irregular_keyframes.hpp),
// follows the branch of solutions z(s) of the deformed keyframes (s = 0 flat, s = 1 the data)
// with small steps in s (secant predictor, Newton to 1e-8), printing the smallest singular
// values of the finite-difference Jacobian (tests/support/shooting_jacobian.hpp) on the way;
// where the steps collapse it switches to pseudo-arclength continuation (the bordered system
// [J, dF/ds; tangent'] by dense LU) and prints s along the curve: a fold shows as sigma_min -> 0
// and s turning back. Dense and slow (seconds per Jacobian at 50 keyframes): a diagnosis, not a
// benchmark.
//
// Usage: rcubic-fold-diagnosis <amax> <ratio> <seed> [arclength steps, default 30]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <rcubic/spline.hpp>

#include "cli_args.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

namespace {

using rcubic::test::KnotDataD;
using rcubic::test::ShootingProblemD;
using Knots = std::vector<KnotDataD>;

Eigen::VectorXd scaled(const ShootingProblemD& pb, const Knots& z) {
  Eigen::VectorXd u(static_cast<Eigen::Index>(9 * z.size()));
  Knots zero(z.size(), KnotDataD{});
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    Knots one = zero;
    rcubic::test::move_unknown(pb, one, i, 1.0);  // the scale of unknown i
    const std::size_t k = static_cast<std::size_t>(i / 9);
    const int c = static_cast<int>(i % 9);
    const auto& v = c < 3 ? z[k].V : c < 6 ? z[k].dV : z[k].ddV;
    const auto& w = c < 3 ? one[k].V : c < 6 ? one[k].dV : one[k].ddV;
    u(i) = v[c % 3] / w[c % 3];
  }
  return u;
}

Knots unscaled(const ShootingProblemD& pb, const Eigen::VectorXd& u) {
  Knots z(pb.segments(), KnotDataD{});
  for (Eigen::Index i = 0; i < u.size(); ++i)
    rcubic::test::move_unknown(pb, z, i, u(i));
  return z;
}

double sigma_min(const Eigen::MatrixXd& J) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  return svd.singularValues()(svd.singularValues().size() - 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: rcubic-fold-diagnosis <amax> <ratio> <seed> [arclength steps]\n");
    return 2;
  }
  double amax = 0, ratio = 0;
  unsigned seed = 0;
  int arc_steps = 30;
  try {
    amax = rcubic::cli::parse_number(argv[1], "amax");
    ratio = rcubic::cli::parse_number(argv[2], "ratio");
    const double seed_value = rcubic::cli::parse_number(argv[3], "seed");
    const double steps_value =
        argc > 4 ? rcubic::cli::parse_number(argv[4], "arclength steps") : 30;
    // The walk's angles are drawn from [0.2, amax] and its speeds from [1 / ratio, ratio].
    if (!(amax > 0 && amax <= 3)) throw rcubic::cli::usage_error("amax must be in (0, 3] rad");
    if (!(ratio >= 1 && ratio <= 1e6)) throw rcubic::cli::usage_error("ratio must be in [1, 1e6]");
    if (!(seed_value >= 0 && seed_value <= 4294967295.0 && std::floor(seed_value) == seed_value))
      throw rcubic::cli::usage_error("seed must be an integer in [0, 2^32)");
    if (!(steps_value >= 1 && steps_value <= 1e6 && std::floor(steps_value) == steps_value))
      throw rcubic::cli::usage_error("arclength steps must be an integer in [1, 1e6]");
    seed = static_cast<unsigned>(seed_value);
    arc_steps = static_cast<int>(steps_value);
  } catch (const rcubic::cli::usage_error& e) {
    std::fprintf(stderr, "rcubic-fold-diagnosis: %s\n", e.what());
    return 2;
  }
  const auto keys = rcubic::test::irregular_walk(amax, ratio, seed);
  auto problem = [&](double s) {
    return rcubic::test::natural_problem(rcubic::test::deformed_keyframes(keys, s));
  };
  const ShootingProblemD data = problem(1);
  const Eigen::Index N = static_cast<Eigen::Index>(9 * data.segments());
  const rcubic::SplineOptions opt{.residual_tolerance = 1e-8, .max_iterations = 50};

  // Natural-parameter continuation with small steps.
  Knots z0, z1;
  double s0 = 0, s1 = 0, ds = 0.02;
  int stages = 0;
  while (s1 < 1 && ds >= 1e-5) {
    const double s = std::min(1.0, s1 + ds);
    const ShootingProblemD pb = problem(s);
    Knots z = z1.empty() ? rcubic::detail::flat_initial_guess(pb) : z1;
    if (!z1.empty()) {  // secant through (s0, z0) and (s1, z1); (0, 0) at first
      const double f = (s - s1) / (s1 - s0);
      for (std::size_t k = 0; k < z.size(); ++k) {
        const KnotDataD prev = z0.empty() ? KnotDataD{} : z0[k];
        z[k] = KnotDataD{z1[k].V + f * (z1[k].V - prev.V), z1[k].dV + f * (z1[k].dV - prev.dV),
                         z1[k].ddV + f * (z1[k].ddV - prev.ddV)};
      }
    }
    rcubic::detail::NewtonSystem<double> system;
    rcubic::detail::StepStore<double> dense;
    double residual = 0;
    try {
      rcubic::detail::damped_newton("diagnosis", pb, z, opt, dense, system, residual);
    } catch (const rcubic::convergence_error&) {
      ds /= 2;
      continue;
    }
    z0 = std::move(z1);
    z1 = std::move(z);
    s0 = s1;
    s1 = s;
    if (++stages % 10 == 0 || ds < 0.005) {
      std::printf("s = %.6f  sigma_min(J) = %.3e\n", s1,
                  sigma_min(rcubic::test::shooting_jacobian(pb, z1)));
      std::fflush(stdout);
    }
    ds = std::min(1.5 * ds, 0.02);
  }
  if (s1 >= 1) {
    std::printf("reached s = 1 with steps in s: no fold on the way\n");
    return 0;
  }
  {
    // The knot where the null vector of J is largest: the segment a fold blocks, to compare
    // with the one the solver's error names.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(rcubic::test::shooting_jacobian(problem(s1), z1),
                                                Eigen::ComputeFullV);
    Eigen::Index knot = 0;
    svd.matrixV().col(N - 1).cwiseAbs().maxCoeff(&knot);
    std::printf("steps in s collapsed at s = %.6f; the null vector is largest at knot %ld\n", s1,
                static_cast<long>(knot / 9));
  }
  std::printf("pseudo-arclength from there\n");

  // Pseudo-arclength in y = (scaled z, s), starting from the last two points.
  const ShootingProblemD pb_scale = problem(s1);  // the scaling depends only on the times
  Eigen::VectorXd y(N + 1), y_prev(N + 1);
  y << scaled(pb_scale, z1), s1;
  y_prev << scaled(pb_scale, z0), s0;
  Eigen::VectorXd tangent = (y - y_prev).normalized();
  double step = (y - y_prev).norm();
  auto residual_at = [&](const Eigen::VectorXd& yy) {
    const ShootingProblemD pb = problem(yy(N));
    return rcubic::test::shooting_residual(pb, unscaled(pb, yy.head(N)));
  };
  for (int i = 0; i < arc_steps; ++i) {
    const ShootingProblemD pb = problem(y(N));
    const Knots z = unscaled(pb, y.head(N));
    Eigen::MatrixXd A(N + 1, N + 1);
    A.topLeftCorner(N, N) = rcubic::test::shooting_jacobian(pb, z);
    A.col(N).head(N) = (rcubic::test::shooting_residual(problem(y(N) + 1e-6), z) -
                        rcubic::test::shooting_residual(problem(y(N) - 1e-6), z)) /
                       2e-6;
    A.row(N) = tangent.transpose();
    Eigen::VectorXd e = Eigen::VectorXd::Zero(N + 1);
    e(N) = 1;
    Eigen::VectorXd t_new = A.partialPivLu().solve(e).normalized();
    if (t_new.dot(tangent) < 0) t_new = -t_new;
    tangent = t_new;
    const double sigma = sigma_min(A.topLeftCorner(N, N));
    A.row(N) = tangent.transpose();
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
    bool ok = false;
    for (int tries = 0; tries < 6 && !ok; ++tries) {
      Eigen::VectorXd yc = y + step * tangent;
      for (int it = 0; it < 8; ++it) {
        Eigen::VectorXd g(N + 1);
        g.head(N) = residual_at(yc);
        g(N) = tangent.dot(yc - y) - step;
        const double r = g.head(N).lpNorm<Eigen::Infinity>();
        if (!std::isfinite(r)) break;
        if (r < 1e-7) {
          ok = true;
          break;
        }
        yc -= lu.solve(g);
      }
      if (ok) {
        y = yc;
        step *= 1.3;
      } else {
        step /= 2;
      }
    }
    if (!ok) {
      std::printf("arclength corrector failed at s = %.6f\n", y(N));
      return 1;
    }
    std::printf("arclength %2d: s = %.6f  ds/darc = %+.3e  sigma_min(J) = %.3e\n", i, y(N),
                tangent(N), sigma);
    std::fflush(stdout);
    if (y(N) >= 1) {
      std::printf("the curve reaches s = 1 after the fold\n");
      return 0;
    }
  }
  return 0;
}
