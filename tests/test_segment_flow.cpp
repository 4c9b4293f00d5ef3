// The Taylor-series segment flow (spline/detail/segment_flow.hpp) against CVODE, exact solutions,
// and central differences of the flow for its Jacobian.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/spline/detail/segment_flow.hpp>
#include <vector>

#include "support/cvode_reference.hpp"
#include "support/random.hpp"

using rcubic::LieQuadratic;
using rcubic::Mat3;
using rcubic::SO3;
using rcubic::detail::integrate_segment;
using SegmentEnd = rcubic::detail::SegmentEnd<double>;
using StepRecord = rcubic::detail::StepRecord<double>;
using V3 = rcubic::Vec3<double>;

namespace {

rcubic::CvodeOptions tight() {
  return rcubic::test::reference_cvode_options();
}

struct Flow {
  rcubic::detail::StepStore<double> store;
  SegmentEnd end;
};

Flow flow(const LieQuadratic<double>& lq, const SO3<double>& x0, double h) {
  Flow f;
  REQUIRE(integrate_segment(lq.t0(), h, lq.V0(), lq.dV0(), lq.ddV0(), rcubic::detail::quat_of(x0),
                            f.end, &f.store));
  return f;
}

/// Dense output at t (within the flow's range).
rcubic::detail::FlowPoint<double> at(const Flow& f, double t) {
  const auto& steps = f.store.steps;
  auto it = std::upper_bound(steps.begin(), steps.end(), t,
                             [](double tt, const StepRecord& s) { return tt < s.t0; });
  if (it != steps.begin()) --it;
  return rcubic::detail::evaluate_step(&f.store.coefs[it->offset], it->order, t - it->t0);
}

double dist(const SO3<double>& a, const SO3<double>& b) {
  return rcubic::frobenius_norm(a.matrix() - b.matrix());
}

/// Scale of the data, to make errors relative.
double scale(const V3& a, const V3& b) {
  return std::max({1.0, rcubic::norm(a), rcubic::norm(b)});
}

}  // namespace

TEST_CASE("the Taylor flow and its dense output agree with CVODE", "[segment_flow][cvode]") {
  rcubic::test::Random rng(20240501);
  double worst_x = 0, worst_v = 0, worst_dense = 0;
  int total_steps = 0, cases = 0;
  for (double h : {0.05, 0.5, 1.0, 3.0}) {
    for (int trial = 0; trial < 8; ++trial) {
      // |V| up to 2 rad/s, |V'| up to 1.5, |V''| up to 1.5, and one case starting at rest.
      const V3 V = trial == 0 ? V3{} : rng.vec_with_norm(0.05, 2.0);
      const V3 dV = rng.vec_with_norm(0.0, 1.5);
      const V3 ddV = rng.vec_with_norm(0.0, 1.5);
      const double t0 = rng.uniform(-2, 2);
      const LieQuadratic<double> lq(t0, V, dV, ddV);
      const SO3<double> x0 = SO3<double>::exp(rng.vec(2.0));
      const Flow f = flow(lq, x0, h);
      total_steps += static_cast<int>(f.store.steps.size());
      ++cases;
      std::vector<double> times;
      for (int i = 1; i <= 20; ++i)
        times.push_back(t0 + h * i / 20.0);
      const auto ref = rcubic::solve_cvode(lq, x0, times, tight());
      const auto& e = ref.samples.back();
      const double sc = scale(e.V, e.dV);
      worst_x = std::max(worst_x, dist(rcubic::detail::rotation_of(f.end.q), e.x));
      worst_v =
          std::max({worst_v, rcubic::norm(f.end.V - e.V) / sc, rcubic::norm(f.end.dV - e.dV) / sc,
                    rcubic::norm(f.end.ddV - e.ddV) / sc});
      for (const auto& s : ref.samples) {
        const auto p = at(f, s.t);
        worst_dense = std::max({worst_dense, dist(rcubic::detail::rotation_of(p.q), s.x),
                                rcubic::norm(p.V - s.V) / sc, rcubic::norm(p.dV - s.dV) / sc,
                                rcubic::norm(p.ddV - s.ddV) / sc});
      }
    }
  }
  INFO("worst |x - x_cvode|_F = " << worst_x << ", worst relative |V, V', V'' - cvode| = "
                                  << worst_v << ", dense output " << worst_dense << " over "
                                  << cases << " segments, " << total_steps << " steps");
  // CVODE at rtol 1e-13 is itself accurate to about 1e-11 over these intervals.
  CHECK(worst_x <= 5e-11);
  CHECK(worst_v <= 5e-11);
  CHECK(worst_dense <= 5e-11);
}

TEST_CASE("exact solutions: geodesic and reparameterised geodesic and Corollary 1",
          "[segment_flow][exact]") {
  SECTION("a geodesic exp(t V) over 10 rad in several steps") {
    const V3 V{0.3, -2.0, 1.1};
    const double h = 10.0 / rcubic::norm(V);
    const Flow f = flow(LieQuadratic<double>(0, V, V3{}, V3{}), SO3<double>(), h);
    CHECK(f.store.steps.size() > 1);
    double worst = 0;
    for (int i = 0; i <= 50; ++i) {
      const double t = h * i / 50.0;
      const auto p = at(f, t);
      worst = std::max({worst, dist(rcubic::detail::rotation_of(p.q), SO3<double>::exp(t * V)),
                        rcubic::norm(p.V - V), rcubic::norm(p.dV), rcubic::norm(p.ddV)});
    }
    CHECK(worst <= 1e-13);
  }
  SECTION("V = q(t) D, x = exp(Q(t) D) with Q' = q") {
    const V3 D{0.6, 0.0, -0.8};
    const double a = 0.4, b = -0.7, c = 0.9;  // q = a + b t + c t^2
    const Flow f = flow(LieQuadratic<double>(0, a * D, b * D, 2 * c * D), SO3<double>(), 2.0);
    double worst = 0;
    for (int i = 0; i <= 40; ++i) {
      const double t = 2.0 * i / 40.0;
      const double Q = a * t + b * t * t / 2 + c * t * t * t / 3;
      const auto p = at(f, t);
      worst = std::max({worst, dist(rcubic::detail::rotation_of(p.q), SO3<double>::exp(Q * D)),
                        rcubic::norm(p.V - (a + b * t + c * t * t) * D),
                        rcubic::norm(p.dV - (b + 2 * c * t) * D), rcubic::norm(p.ddV - 2 * c * D)});
    }
    CHECK(worst <= 1e-13);
  }
  SECTION("x = exp(tA) exp(tB) with <A, B> = 0 (Corollary 1): V = exp(-tB) A + B") {
    const V3 A{0.0, 0.9, 0.3}, B{1.2, 0.0, 0.0};
    const V3 dV0 = rcubic::cross(A, B);                     // d/dt exp(-tB) A = -B x (.)
    const V3 ddV0 = rcubic::cross(B, rcubic::cross(B, A));  // (-B x)^2 A
    const Flow f = flow(LieQuadratic<double>(0, A + B, dV0, ddV0), SO3<double>(), 4.0);
    double worst = 0;
    for (int i = 0; i <= 40; ++i) {
      const double t = 4.0 * i / 40.0;
      const SO3<double> eB = SO3<double>::exp(-t * B);
      const auto p = at(f, t);
      const SO3<double> x = SO3<double>::exp(t * A) * SO3<double>::exp(t * B);
      worst = std::max({worst, dist(rcubic::detail::rotation_of(p.q), x),
                        rcubic::norm(p.V - (eB * A + B)),
                        rcubic::norm(p.dV - rcubic::cross(eB * A, B))});
    }
    CHECK(worst <= 1e-12);
  }
}

TEST_CASE("x stays on SO(3) and |V''| is conserved (Section 6)", "[segment_flow]") {
  const LieQuadratic<double> lq(0, V3{1.1, -0.4, 0.7}, V3{0.5, 0.9, -0.3}, V3{-0.8, 0.2, 1.0});
  const Flow f = flow(lq, SO3<double>::exp(V3{0.2, 0.3, -0.1}), 6.0);
  double drift = 0, c_drift = 0;
  for (int i = 0; i <= 600; ++i) {
    const auto p = at(f, 6.0 * i / 600.0);
    const auto x = rcubic::detail::rotation_of(p.q);
    drift = std::max(drift, SO3<double>::orthonormality_error(x.matrix()));
    c_drift = std::max(c_drift, std::abs(rcubic::squared_norm(p.ddV) - lq.c()) / lq.c());
  }
  INFO("orthonormality drift " << drift << ", relative drift of |V''|^2 " << c_drift);
  CHECK(drift <= 16 * std::numeric_limits<double>::epsilon());
  // V'' is the least accurate output (about 3e-12 absolute per unit segment, see
  // kTaylorTolerance); over these 6 time units |V''|^2 drifts by about 2e-11.
  CHECK(c_drift <= 1e-10);
}

TEST_CASE("the variational Jacobian matches central differences of the flow",
          "[segment_flow][jacobian]") {
  rcubic::test::Random rng(77);
  for (double h : {0.1, 1.0, 2.5}) {
    const LieQuadratic<double> lq(0.3, rng.vec_with_norm(0.2, 1.5), rng.vec_with_norm(0.1, 1.0),
                                  rng.vec_with_norm(0.1, 1.0));
    const SO3<double> x0 = SO3<double>::exp(rng.vec(1.5));
    const Flow base = flow(lq, x0, h);
    rcubic::detail::SegmentJacobian<double> J;
    SegmentEnd jend;
    REQUIRE(integrate_segment(lq.t0(), h, lq.V0(), lq.dV0(), lq.ddV0(), rcubic::detail::quat_of(x0),
                              jend, nullptr, &J));
    const SO3<double> xe = rcubic::detail::rotation_of(base.end.q);
    double worst = 0, size = 0;
    const double d = 1e-6;
    for (int j = 0; j < 9; ++j) {
      auto perturbed = [&](double sgn) {
        V3 V = lq.V0(), dV = lq.dV0(), ddV = lq.ddV0();
        V3* target = j < 3 ? &V : (j < 6 ? &dV : &ddV);
        (*target)[static_cast<std::size_t>(j % 3)] += sgn * d;
        return flow(LieQuadratic<double>(lq.t0(), V, dV, ddV), x0, h).end;
      };
      const SegmentEnd p = perturbed(1), m = perturbed(-1);
      // eta: x(+d) = x exp(d eta + ...), so log(x^T x(+d)) - log(x^T x(-d)) = 2 d eta + O(d^3).
      const V3 eta = ((xe.inverse() * rcubic::detail::rotation_of(p.q)).log() -
                      (xe.inverse() * rcubic::detail::rotation_of(m.q)).log()) /
                     (2 * d);
      const V3 dV = (p.V - m.V) / (2 * d), ddV = (p.dV - m.dV) / (2 * d);
      for (int r = 0; r < 3; ++r) {
        const auto ur = static_cast<std::size_t>(r);
        worst = std::max({worst, std::abs(J(r, j) - eta[ur]), std::abs(J(3 + r, j) - dV[ur]),
                          std::abs(J(6 + r, j) - ddV[ur])});
      }
    }
    size = J.cwiseAbs().maxCoeff();
    INFO("h = " << h << ": max |J - central difference| = " << worst << ", max |J| = " << size);
    // Central differences with d = 1e-6 are accurate to about 1e-9 relative; the Jacobian is
    // summed to kJacobianTolerance (measured: 1.5e-6 relative at h = 1, 2.8e-6 at h = 2.5). A
    // wrong term in eq. (4) or in eta' would be an O(1) error.
    CHECK(worst <= 10 * rcubic::detail::kJacobianTolerance<double> * size);
  }
}

TEST_CASE("the right Jacobian and its inverse match differences of exp and log",
          "[so3][jacobian]") {
  // Independent of the closed forms: central differences of exp and log themselves.
  const double eps = 1e-6;
  for (const V3 phi : {V3{1e-5, -2e-5, 3e-6}, V3{0.3, -0.2, 0.5}, V3{1.2, 0.4, -2.1}}) {
    const auto Jr = rcubic::right_jacobian(phi), Ji = rcubic::inverse_right_jacobian(phi);
    const SO3<double> X = SO3<double>::exp(phi);
    double fd_jr = 0, fd_ji = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      V3 d{};
      d[c] = eps;
      // exp(phi + d) = exp(phi) exp(J_r d): column c of J_r.
      const V3 col_jr = ((X.inverse() * SO3<double>::exp(phi + d)).log() -
                         (X.inverse() * SO3<double>::exp(phi - d)).log()) /
                        (2 * eps);
      // log(exp(phi) exp(d)) = phi + J_r^{-1} d: column c of J_r^{-1}.
      const V3 col_ji =
          ((X * SO3<double>::exp(d)).log() - (X * SO3<double>::exp(-d)).log()) / (2 * eps);
      fd_jr = std::max(fd_jr, rcubic::norm(col_jr - Jr.col(c)));
      fd_ji = std::max(fd_ji, rcubic::norm(col_ji - Ji.col(c)));
    }
    const double inv = rcubic::frobenius_norm(Jr * Ji - rcubic::Mat3<double>::identity());
    INFO("|phi| = " << rcubic::norm(phi) << ": J_r vs differences " << fd_jr
                    << ", J_r^-1 vs differences " << fd_ji << ", |J_r J_r^-1 - I| " << inv);
    CHECK(fd_jr <= 1e-9);
    CHECK(fd_ji <= 1e-9);
    CHECK(inv <= 1e-15);
  }
}

TEST_CASE("one quaternion-to-matrix formula: SO3 and the attitude series agree",
          "[so3][quaternion]") {
  // q and -q give the same rotation, and the matrix round-trips through SO3::quaternion().
  const rcubic::Quaternion<double> q = rcubic::Quaternion<double>{0.3, -0.5, 0.7, 0.2}.normalised();
  const SO3<double> a = SO3<double>::from_quaternion(q.w, q.x, q.y, q.z);
  const SO3<double> b =
      rcubic::detail::rotation_of(rcubic::Quaternion<double>{-q.w, -q.x, -q.y, -q.z});
  CHECK(dist(a, b) <= 1e-15);
  const auto back = a.unit_quaternion();
  const double s = back.w * q.w < 0 ? -1 : 1;
  CHECK(std::abs(back.w - s * q.w) + std::abs(back.x - s * q.x) + std::abs(back.y - s * q.y) +
            std::abs(back.z - s * q.z) <=
        1e-15);
  // Rotation by angle th about axis n is q = (cos th/2, sin th/2 n): check against Rodrigues.
  const V3 n{0.6, 0.0, 0.8};
  const double th = 1.1;
  const SO3<double> c = rcubic::detail::rotation_of(rcubic::Quaternion<double>{
      std::cos(th / 2), std::sin(th / 2) * n[0], std::sin(th / 2) * n[1], std::sin(th / 2) * n[2]});
  CHECK(dist(c, SO3<double>::exp(th * n)) <= 1e-15);
}
