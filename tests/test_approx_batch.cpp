// The batch evaluators agree with the single evaluation (to rounding), on both sides of the Phi
// series switch, for every tail length, and reject bad input the same way.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <rcubic/approx.hpp>
#include <vector>

using rcubic::LieQuadratic;
using rcubic::NearlyGeodesic;
using rcubic::SO3;
using V3 = rcubic::Vec3<double>;

namespace {

struct Case {
  const char* name;
  LieQuadratic<double> lq;
  V3 D;
};

std::vector<Case> cases() {
  return {
      {"Example 10",
       LieQuadratic<double>(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0.0125, 0.0125}),
       V3{1, 0, 0}},
      {"oblique",
       LieQuadratic<double>(0.7, V3{0.55, -1.33, 0.9}, V3{0.02, 0.01, -0.03},
                            V3{-0.01, 0.02, 0.015}),
       V3{0.51, -1.36, 0.85}},
      {"d = 1e3",
       LieQuadratic<double>(3.0, V3{620, 800, 30}, V3{1e4, -2e4, 1.5e4}, V3{2e7, 1e7, -1e7}),
       V3{600, 800, 0}},
  };
}

}  // namespace

TEST_CASE("x_batch and V2_batch equal x and V2 to rounding", "[approx][batch]") {
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Case& c : cases()) {
    const NearlyGeodesic<double> ng(c.lq, SO3<double>::exp(V3{0.1, -0.4, 0.2}), c.D);
    // times on both sides of u = 2 and beyond; lengths 1, 7, 8, 9 and 1000 cover every tail
    const double span = 8.0 / ng.d();
    for (std::size_t n : {1u, 7u, 8u, 9u, 1000u}) {
      std::vector<double> t(n);
      for (std::size_t i = 0; i < n; ++i)
        t[i] = c.lq.t0() + span * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
      std::vector<SO3<double>> xs(n);
      std::vector<V3> vs(n);
      ng.x_batch(t, xs);
      ng.V2_batch(t, vs);
      double worst_x = 0, worst_v = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double u = ng.d() * (t[i] - c.lq.t0());
        worst_x = std::max(worst_x,
                           rcubic::frobenius_norm(xs[i].matrix() - ng.x(t[i]).matrix()) / (1 + u));
        const V3 v = ng.V2(t[i]);
        worst_v = std::max(worst_v, rcubic::norm(vs[i] - v) / rcubic::norm(v) / (1 + u));
      }
      INFO(c.name << ", n = " << n << ": max ||x_batch - x||_F / (1+u) = " << worst_x
                  << ", max |V2_batch - V2| / |V2| / (1+u) = " << worst_v);
      CHECK(worst_x <= 64 * eps);
      CHECK(worst_v <= 64 * eps);
    }
  }
}

TEST_CASE("batch evaluators reject bad input like the single ones", "[approx][batch][errors]") {
  const NearlyGeodesic<double> ng(cases()[0].lq, SO3<double>(), V3{1, 0, 0});
  std::vector<double> t{0.1, 0.2, std::numeric_limits<double>::quiet_NaN(), 0.4};
  std::vector<SO3<double>> xs(4);
  std::vector<V3> vs(4);
  CHECK_THROWS_AS(ng.x_batch(t, xs), rcubic::invalid_argument);
  CHECK_THROWS_AS(ng.V2_batch(t, vs), rcubic::invalid_argument);
  std::vector<SO3<double>> short_out(3);
  CHECK_THROWS_AS(ng.x_batch(std::vector<double>{1, 2, 3, 4}, short_out), rcubic::invalid_argument);
  // beta = 0: x does not exist, in batch as in single evaluation
  const LieQuadratic<double> nb(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025}, V3{0.0125, 0, 0});
  const NearlyGeodesic<double> ngb(nb, SO3<double>(), V3{1, 0, 0});
  std::vector<double> ok{0.5, 1.0};
  std::vector<SO3<double>> two(2);
  CHECK_THROWS_AS(ngb.x_batch(ok, two), rcubic::degenerate_input);
  // A reparameterised geodesic takes the exact branch in batch too.
  const V3 a{0.48, -0.6, 0.64};
  const NearlyGeodesic<double> geo(LieQuadratic<double>(0.0, 0.9 * a, -0.2 * a, 0.06 * a),
                                   SO3<double>(), a);
  geo.x_batch(ok, two);
  CHECK(rcubic::frobenius_norm(two[1].matrix() - geo.x(1.0).matrix()) == 0.0);
}
