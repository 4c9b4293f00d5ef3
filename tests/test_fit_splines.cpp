// rcubic::fit_splines and try_fit_splines (spline/batch_fit.hpp): every spline of a batch is
// the one CubicSpline builds from that problem alone, bit for bit, on 1 to 4 threads; a failing
// problem in the middle is reported by its index (fit_splines) or in its place
// (try_fit_splines) with the exception its fit threw.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include <rcubic/spline/batch_fit.hpp>

#include "support/random_keyframes.hpp"
#include "support/spline_bits.hpp"

using rcubic::BatchFitOptions;
using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::SplineProblem;
using rcubic::test::random_walk;
using rcubic::test::spline_difference;
using V3 = rcubic::Vec3<double>;

namespace {

/// Nine problems of 6-13 keyframes with every kind of end; problem `bad` (if < 9) has two
/// equal knot times, which the CubicSpline constructor rejects (invalid_argument).
std::vector<SplineProblem> problems(std::size_t bad = 9) {
  std::vector<SplineProblem> out;
  for (std::uint32_t i = 0; i < 9; ++i) {
    SplineProblem p{
        .keyframes = random_walk(5 + static_cast<int>(i), 0.3 + 0.05 * i, 100 + i, 0.5 + 0.1 * i)};
    if (i % 3 == 1) p.start = EndCondition::clamped(V3{0.2, -0.1, 0.3});
    if (i % 3 == 2) p.end = EndCondition::clamped_world(V3{0.0, 0.4, -0.2});
    if (i == 4) p.options.residual_tolerance = 1e-12;
    if (i == bad) p.keyframes[3].t = p.keyframes[2].t;
    out.push_back(std::move(p));
  }
  return out;
}

/// Problem i fitted alone.
CubicSpline<double> alone(const SplineProblem& p) {
  return CubicSpline<double>(p.keyframes, p.start, p.end, p.options);
}

}  // namespace

TEST_CASE("fit_splines: each spline is the one fitted alone, bit for bit, on any number of threads",
          "[spline][batch_fit]") {
  const std::vector<SplineProblem> ps = problems();
  std::vector<CubicSpline<double>> serial;
  for (const SplineProblem& p : ps)
    serial.push_back(alone(p));
  for (const int threads : {1, 2, 4}) {
    CAPTURE(threads);
    const std::vector<CubicSpline<double>> fitted =
        rcubic::fit_splines<double>(ps, BatchFitOptions{.threads = threads});
    REQUIRE(fitted.size() == ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      CAPTURE(i);
      CHECK(spline_difference(fitted[i], serial[i]).empty());
    }
    const std::vector<rcubic::FitResult> tried =
        rcubic::try_fit_splines<double>(ps, BatchFitOptions{.threads = threads});
    REQUIRE(tried.size() == ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      REQUIRE(tried[i].ok());
      CHECK(tried[i].error() == nullptr);
      CHECK(spline_difference(tried[i].spline(), serial[i]).empty());
    }
  }
  CHECK(rcubic::fit_splines(std::span<const SplineProblem>()).empty());
}

TEST_CASE("fit_splines: a failing problem in the middle is named by its index",
          "[spline][batch_fit][errors]") {
  const std::vector<SplineProblem> ps = problems(4);
  for (const int threads : {1, 3}) {
    CAPTURE(threads);
    try {
      (void)rcubic::fit_splines<double>(ps, BatchFitOptions{.threads = threads});
      FAIL("no exception");
    } catch (const rcubic::batch_error& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(e.index() == 4);
      CHECK(what.rfind("fit_splines: problem 4: CubicSpline: keyframe times must be strictly "
                       "increasing",
                       0) == 0);
      CHECK_THROWS_AS(std::rethrow_exception(e.cause()), rcubic::invalid_argument);
    }
  }
}

TEST_CASE("try_fit_splines: a failing problem's exception is in its place, the others are fitted",
          "[spline][batch_fit][errors]") {
  std::vector<SplineProblem> ps = problems(4);
  // And one that does not converge: a tolerance below what double resolves, without the
  // globalisers (the iteration budget stops a solve only once it no longer contracts).
  ps[6].keyframes = random_walk(8, 1.2, 3);
  ps[6].options.residual_tolerance = 1e-300;
  ps[6].options.globalise = false;
  for (const int threads : {1, 2}) {
    CAPTURE(threads);
    const std::vector<rcubic::FitResult> r =
        rcubic::try_fit_splines<double>(ps, BatchFitOptions{.threads = threads});
    REQUIRE(r.size() == ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      CAPTURE(i);
      if (i == 4) {
        CHECK_FALSE(r[i].ok());
        CHECK_THROWS_AS(r[i].spline(), rcubic::invalid_argument);
        CHECK_THROWS_AS(std::rethrow_exception(r[i].error()), rcubic::invalid_argument);
      } else if (i == 6) {
        CHECK_FALSE(r[i].ok());
        CHECK_THROWS_AS(r[i].spline(), rcubic::convergence_error);
      } else {
        REQUIRE(r[i].ok());
        CHECK(spline_difference(r[i].spline(), alone(ps[i])).empty());
      }
    }
  }
}

TEST_CASE("fit_splines: threads below 1 are invalid_argument", "[spline][batch_fit][errors]") {
  const std::vector<SplineProblem> ps = problems();
  CHECK_THROWS_AS(rcubic::fit_splines<double>(ps, BatchFitOptions{.threads = 0}),
                  rcubic::invalid_argument);
  CHECK_THROWS_AS(rcubic::try_fit_splines<double>(ps, BatchFitOptions{.threads = -1}),
                  rcubic::invalid_argument);
}
