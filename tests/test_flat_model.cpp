// The flat model of the shooting problem (flat_model_step, rcubic/spline/detail/flat_model.hpp)
// and the refinement of the direct solve's start with it (refine_initial_guess, initial_guess.hpp).
// The step is checked against the equations that define it (every segment's linearised
// attitude and velocity conditions, V' continuity and the ends, with the flat segment map
// written out here), not against its own tridiagonal solve; the refinement against exact
// residuals of the splines' shooting problem.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include <rcubic/spline.hpp>
#include <rcubic/spline/detail/initial_guess.hpp>

#include "support/random_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;
namespace detail = rcubic::detail;
using Knots = std::vector<detail::KnotData<double>>;

namespace {

std::vector<Keyframe> walk(int n, double step, std::uint32_t seed) {
  return rcubic::test::random_walk_at(n, step, seed, [](int i) { return i + 0.2 * (i % 3); });
}

/// The exact (flow tolerance 1e-14) max-norm residual of z.
double residual(const detail::ShootingProblem<double>& pb, const Knots& z) {
  detail::Shot<double> shot;
  detail::shoot(pb, std::span<const detail::KnotData<double>>(z), shot,
                static_cast<detail::NewtonSystem<double>*>(nullptr));
  return shot.max_residual;
}

}  // namespace

using rcubic::test::max_difference;
using rcubic::test::shooting_problem;
using rcubic::test::solve_from;

TEST_CASE("one flat model step solves the flat model's linearised conditions",
          "[spline][flat_model]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return V3{u(rng), u(rng), u(rng)}; };
  const auto keys = walk(7, 0.6, 11);
  const V3 w0{0.3, -0.2, 0.5}, w1{-0.1, 0.4, 0.2};
  for (const auto& [start, end] : {std::pair{EndCondition::natural(), EndCondition::natural()},
                                   std::pair{EndCondition::clamped(w0), EndCondition::clamped(w1)},
                                   std::pair{EndCondition::natural(), EndCondition::clamped(w1)},
                                   std::pair{EndCondition::periodic(), EndCondition::periodic()}}) {
    std::vector<Keyframe> k = keys;
    if (start.is_periodic()) k.back().R = k.front().R;
    const auto pb = shooting_problem(k, start, end);
    const std::size_t n = pb.segments();
    Knots z(n);
    std::vector<V3> rho(n), V_end(n), dV_end(n);
    for (std::size_t i = 0; i < n; ++i) {
      z[i] = {vec(), vec(), vec()};
      rho[i] = vec();
      V_end[i] = vec();
      dV_end[i] = vec();
    }
    Knots stepped = z;
    detail::flat_model_step<double>(pb, stepped, rho, V_end, dV_end);
    // The flat segment map: the attitude moves by h a + h^2 b / 2 + h^3 c / 6, the end
    // velocity by a + h b + h^2 c / 2, the end V' by b + h c, for changes (a, b, c) of
    // (V, V', V'') at the segment start.
    double worst = 0;
    auto note = [&](const V3& r) { worst = std::max(worst, rcubic::max_abs(r)); };
    auto change = [&](std::size_t i) {
      return detail::KnotData<double>{stepped[i].V - z[i].V, stepped[i].dV - z[i].dV,
                                      stepped[i].ddV - z[i].ddV};
    };
    for (std::size_t i = 0; i < n; ++i) {
      const double h = pb.h[i];
      const auto d = change(i);
      note(rho[i] + h * d.V + (h * h / 2) * d.dV + (h * h * h / 6) * d.ddV);
      const V3 end_V = V_end[i] + d.V + h * d.dV + (h * h / 2) * d.ddV;
      const V3 end_dV = dV_end[i] + d.dV + h * d.ddV;
      if (i + 1 < n || pb.periodic()) {
        const std::size_t j = i + 1 < n ? i + 1 : 0;
        note(end_V - stepped[j].V);
        note(end_dV - stepped[j].dV);
      } else {
        note(end.is_clamped() ? end_V - w1 : end_dV);
      }
    }
    if (!pb.periodic()) note(start.is_clamped() ? stepped[0].V - w0 : stepped[0].dV);
    INFO("ends " << (start.is_periodic()  ? "periodic"
                     : start.is_clamped() ? "clamped"
                                          : "natural")
                 << " / "
                 << (end.is_periodic()  ? "periodic"
                     : end.is_clamped() ? "clamped"
                                        : "natural")
                 << ": largest condition " << worst);
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("refine_initial_guess contracts the rotation-vector start and keeps an exact one",
          "[spline][flat_model][warm_start]") {
  const auto nat = EndCondition::natural();
  // 0.1-0.6 rad walks at irregular times: the refined start's exact residual is at most half
  // the rotation-vector start's (measured 2.1-14 times smaller), and Newton from it reaches
  // the same spline.
  for (const auto& [step, seed] :
       {std::pair{0.1, 1u}, std::pair{0.5, 2u}, std::pair{0.5, 3u}, std::pair{0.6, 4u}}) {
    const auto keys = walk(40, step, seed);
    const auto pb = shooting_problem(keys, nat, nat);
    const Knots rotvec = detail::rotvec_initial_guess(pb);
    Knots refined = rotvec;
    detail::refine_initial_guess(pb, refined);
    const double before = residual(pb, rotvec), after = residual(pb, refined);
    INFO(step << " rad, seed " << seed << ": residual " << before << " -> " << after);
    REQUIRE(before <= detail::kRefineMaxResidual<double>);  // a start the refinement acts on
    CHECK(after <= 0.5 * before);
    CHECK(max_difference(detail::initial_guess(pb), refined) == 0.0);  // within the angle bound
    const double apart = max_difference(solve_from(pb, rotvec), solve_from(pb, refined));
    INFO("Newton from the two starts: knot data " << apart << " apart");
    CHECK(apart <= 1e-8);
  }
  // Keyframes on one geodesic at constant speed: the rotation-vector start is the solution,
  // and the refinement leaves it alone.
  const V3 w{0.3, -0.7, 0.4};
  std::vector<Keyframe> keys;
  for (int i = 0; i <= 12; ++i) {
    const double t = 0.5 * i + 0.05 * (i % 2);
    keys.push_back(Keyframe{t, SO3<double>::exp(t * w)});
  }
  const auto pb = shooting_problem(keys, EndCondition::clamped(w), EndCondition::clamped(w));
  const Knots rotvec = detail::rotvec_initial_guess(pb);
  Knots refined = rotvec;
  detail::refine_initial_guess(pb, refined);
  CHECK(max_difference(refined, rotvec) == 0.0);
}
