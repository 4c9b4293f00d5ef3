// The spline solver's warm start (rcubic/spline/detail/initial_guess.hpp): the knot data of the
// C^2 rotation-vector spline, checked against the independent implementation of that spline
// in support/rotvec_spline_baseline.hpp, exact on a geodesic, and landing on the same
// spline (the same branch) as Newton's method from the flat start.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <rcubic/spline.hpp>
#include <rcubic/spline/detail/initial_guess.hpp>

#include "../support/rotvec_spline_baseline.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/random.hpp"
#include "support/random_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

using rcubic::EndCondition;
using rcubic::Keyframe;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;
namespace detail = rcubic::detail;

namespace {

/// The tests' random walk at irregular times t_i = i + 0.2 (i mod 3).
std::vector<Keyframe> random_walk(int n, double step, std::uint32_t seed) {
  return rcubic::test::random_walk_at(n, step, seed, [](int i) { return i + 0.2 * (i % 3); });
}

}  // namespace

using rcubic::test::max_difference;
using rcubic::test::shooting_problem;
using rcubic::test::solve_from;

TEST_CASE("the warm start is the rotation-vector spline of the test baseline",
          "[spline][warm_start]") {
  // Natural ends: V and V' at every knot against the baseline's evaluate (its own fixed point
  // of the nonlinear term, to 1e-14), and V'' against a central difference of its V'.
  const auto keys = random_walk(30, 0.5, 11);
  const auto nat = EndCondition::natural();
  const auto pb = shooting_problem(keys, nat, nat);
  const auto z = detail::rotvec_initial_guess(pb, 40);
  const rcubic::bench::RotvecSpline base(keys, rcubic::bench::RotvecSpline::Ends::natural);
  double dv = 0, ddv = 0, dddv = 0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const auto s = base.evaluate(keys[k].t);
    const double e = 1e-5;
    // One-sided: before t_k is the previous segment, where V'' differs.
    const V3 fd = (base.evaluate(keys[k].t + e).dV - s.dV) / e;
    dv = std::max(dv, rcubic::max_abs(s.V - z[k].V));
    ddv = std::max(ddv, rcubic::max_abs(s.dV - z[k].dV));
    dddv = std::max(dddv, rcubic::max_abs(fd - z[k].ddV));
  }
  INFO("V " << dv << ", V' " << ddv << ", V'' (against a difference quotient) " << dddv);
  // Both sides are fixed points of the nonlinear term iterated to about 1e-14 per pass.
  CHECK(dv <= 1e-10);
  CHECK(ddv <= 1e-10);
  CHECK(dddv <= 1e-4);
  // The first passes of the fixed point are already close: the default (2 passes) is what
  // the solver starts from.
  CHECK(max_difference(detail::rotvec_initial_guess(pb), z) <= 1e-2);
}

TEST_CASE("the warm start is exact on a geodesic at constant speed with clamped ends",
          "[spline][warm_start]") {
  const V3 w{0.3, -0.7, 0.4};
  const SO3<double> x0 = SO3<double>::exp(V3{0.2, 0.1, -0.5});
  std::vector<Keyframe> keys;
  for (int i = 0; i <= 12; ++i) {
    const double t = 0.5 * i + 0.05 * (i % 2);
    keys.push_back(Keyframe{t, x0 * SO3<double>::exp(t * w)});
  }
  for (const bool clamped : {false, true}) {
    const auto end = clamped ? EndCondition::clamped(w) : EndCondition::natural();
    const auto z = detail::rotvec_initial_guess(shooting_problem(keys, end, end));
    double err = 0;
    for (const auto& k : z)
      err =
          std::max({err, rcubic::max_abs(k.V - w), rcubic::max_abs(k.dV), rcubic::max_abs(k.ddV)});
    // Rounding only: the chords' (a few eps of 0.5 rad) times 6 / h^2 = 24 in V' and V''.
    INFO((clamped ? "clamped" : "natural") << ": knot data error " << err);
    CHECK(err <= 1e-13);
  }
}

TEST_CASE("Newton from the warm start lands on the spline Newton reaches from the flat start",
          "[spline][warm_start][pi]") {
  // The branch documented in spline.hpp is the one continued from the flat spline; the
  // rotation-vector start uses the same principal chords, so both starts give one spline.
  const auto nat = EndCondition::natural();
  std::vector<std::vector<Keyframe>> sets{random_walk(40, 0.5, 3), random_walk(40, 1.0, 4)};
  const SO3<double> x0 = SO3<double>::exp(V3{0.2, -0.4, 0.1});
  for (const double a : {M_PI - 1e-3, -(M_PI - 1e-3)}) {  // the "near pi" cases, 3 keyframes
    sets.push_back({{0, x0},
                    {2, x0 * SO3<double>::exp(V3{0, 0, a})},
                    {3, x0 * SO3<double>::exp(V3{0, 0, a}) * SO3<double>::exp(V3{0.3, 0, 0})}});
  }
  int hard = 0;
  // Hard families within the angle bound of warm_start (chords up to 1 rad).
  for (unsigned seed = 1; seed <= 8; ++seed)
    sets.push_back(rcubic::test::irregular_walk(1.0, 3, seed));
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto pb = shooting_problem(sets[i], nat, nat);
    std::vector<detail::KnotData<double>> flat;
    try {
      flat = solve_from(pb, detail::flat_initial_guess(pb));
    } catch (const rcubic::convergence_error& e) {
      INFO("set " << i << ": " << e.what());
      REQUIRE(i >= 4);  // only a hard family may need the continuation
      continue;
    }
    hard += i >= 4 ? 1 : 0;
    const auto warm = solve_from(pb, detail::rotvec_initial_guess(pb));
    const auto refined = solve_from(pb, detail::initial_guess(pb));  // the solver's own start
    INFO("set " << i << ": knot data differ by " << max_difference(flat, warm) << " and "
                << max_difference(flat, refined));
    CHECK(max_difference(flat, warm) <= 1e-8);
    CHECK(max_difference(flat, refined) <= 1e-8);
  }
  CHECK(hard >= 4);  // the comparison covered most of the hard family
}

TEST_CASE("beyond the angle bound the solver starts from the flat spline", "[spline][warm_start]") {
  // irregular_walk(1.5, 3, 4) has chords up to 1.5 rad; there Newton from the rotation-vector
  // start reaches another critical point of J than from the flat start, which is why
  // initial_guess keeps the flat start beyond kRotvecStartMaxAngle.
  const auto nat = EndCondition::natural();
  const auto pb = shooting_problem(rcubic::test::irregular_walk(1.5, 3, 4), nat, nat);
  const auto flat = solve_from(pb, detail::flat_initial_guess(pb));
  const auto rotvec = solve_from(pb, detail::rotvec_initial_guess(pb));
  CHECK(max_difference(flat, rotvec) > 1e-3);  // two different splines
  // The spline the public constructor builds is the one Newton reaches from the flat start.
  const auto keys = rcubic::test::irregular_walk(1.5, 3, 4);
  const auto built = rcubic::test::knot_data(rcubic::CubicSpline<>(keys, nat, nat));
  CHECK(max_difference(built, flat) <= 1e-8);
  CHECK(max_difference(built, rotvec) > 1e-3);
}
