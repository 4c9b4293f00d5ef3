// Objects documented as safe to share read-only between threads (docs/architecture.md, "Thread
// safety") are evaluated from 8 threads at once, and splines are built with threads of their
// own (SplineOptions::threads) and in batches (fit_splines), and every result is compared bit
// for bit with
// the single-threaded one. CI runs this file under ThreadSanitizer (preset tsan), which reports
// any data race even when the results happen to agree; the other builds run it as a unit test.
//
// To add a shared object: write a function that evaluates it at a few hundred times into a
// std::vector<double>, and call check_shared(that_function) in a new TEST_CASE, as below.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <latch>
#include <thread>
#include <vector>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/geometric.hpp>
#include <rcubic/integrators/hybrid.hpp>
#ifdef RCUBIC_WITH_CVODE
#include <rcubic/integrators/cvode.hpp>
#endif
#include <rcubic/spline.hpp>
#include <rcubic/spline/batch_fit.hpp>

namespace {

constexpr int kThreads = 8;
using V3 = rcubic::Vec3<double>;

const rcubic::LieQuadratic<double> kExample10(0.0, V3{1, 0.05, 0}, V3{0, 0, 0.025},
                                              V3{0.0125, 0.0125, 0.0125});

void append(std::vector<double>& out, const V3& v) {
  out.insert(out.end(), v.c.begin(), v.c.end());
}
void append(std::vector<double>& out, const rcubic::SO3<double>& x) {
  out.insert(out.end(), x.matrix().m.begin(), x.matrix().m.end());
}

/// Runs `work` once on this thread, then on kThreads threads released together by a latch,
/// and checks that every thread got exactly the single-threaded answer.
template <class Work>
void check_shared(const Work& work) {
  const std::vector<double> reference = work();
  REQUIRE(reference.size() > 100);
  std::array<std::vector<double>, kThreads> results;
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] {
      start.arrive_and_wait();
      results[static_cast<std::size_t>(i)] = work();
    });
  }
  for (auto& t : threads)
    t.join();
  for (int i = 0; i < kThreads; ++i) {
    CAPTURE(i);
    CHECK(results[static_cast<std::size_t>(i)] == reference);  // bitwise: same code, same data
  }
}

std::vector<double> times(double step, int count) {
  std::vector<double> t;
  for (int i = 0; i < count; ++i)
    t.push_back(step * i);
  return t;
}

}  // namespace

TEST_CASE("concurrency: one NearlyGeodesic evaluated from 8 threads", "[concurrency]") {
  const rcubic::NearlyGeodesic<double> shared(kExample10, rcubic::SO3<double>());
  const std::vector<double> ts = times(0.05, 200);
  check_shared([&] {
    std::vector<double> out;
    for (double t : ts) {
      append(out, shared.V1(t));
      append(out, shared.V2(t));
      for (const auto& v : shared.V2_jet(t).d)
        append(out, v);
      append(out, shared.x(t));
      append(out, shared.x_angular_velocity(t));
      out.push_back(shared.phi(t));
    }
    for (double t : {0.5, 2.0, 5.0}) {
      const auto e = shared.error_estimate(t);
      out.push_back(e.velocity);
      out.push_back(e.attitude);
    }
    out.push_back(shared.trusted_horizon(1e-6, 10.0));
    std::vector<rcubic::SO3<double>> xb(ts.size());
    std::vector<V3> vb(ts.size());
    shared.x_batch(ts, xb);
    shared.V2_batch(ts, vb);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      append(out, xb[i]);
      append(out, vb[i]);
    }
    return out;
  });
}

TEST_CASE("concurrency: shared LieQuadratic and SO3 with the pure solvers from 8 threads",
          "[concurrency]") {
  const rcubic::SO3<double> x0 = rcubic::SO3<double>::exp(V3{0.1, -0.2, 0.3});
  const std::vector<double> ts = times(0.25, 41);
  check_shared([&] {
    std::vector<double> out;
    const auto fixed = rcubic::solve_geometric_fixed(kExample10, x0, ts);
    const auto adaptive = rcubic::solve_geometric_adaptive(kExample10, x0, ts);
    const auto hybrid = rcubic::solve_hybrid(kExample10, x0, ts);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      append(out, fixed.samples[i].x);
      append(out, adaptive.samples[i].x);
      append(out, hybrid.samples[i].x);
      append(out, hybrid.samples[i].V);
      append(out, (x0 * fixed.samples[i].x).inverse());
      append(out, fixed.samples[i].x.log());
    }
    return out;
  });
}

#ifdef RCUBIC_WITH_CVODE
// A CvodeSolver is NOT shareable (mutable SUNDIALS state); separate solvers, each with its own
// SUNContext, are independent: solve_cvode builds one per call.
TEST_CASE("concurrency: separate CVODE integrations on 8 threads", "[concurrency]") {
  const std::vector<double> ts = times(0.5, 21);
  check_shared([&] {
    std::vector<double> out;
    const auto sol = rcubic::solve_cvode(kExample10, rcubic::SO3<double>(), ts);
    for (const auto& s : sol.samples) {
      append(out, s.x);
      append(out, s.V);
    }
    return out;
  });
}
#endif

TEST_CASE("concurrency: one CubicSpline evaluated from 8 threads", "[concurrency]") {
  std::vector<rcubic::Keyframe> keys;
  for (int i = 0; i < 12; ++i) {
    const double s = 0.4 * i;
    keys.push_back({0.5 * i, rcubic::SO3<double>::exp(V3{s, 0.3 * std::sin(s), -0.2 * s})});
  }
  const rcubic::CubicSpline shared(keys, rcubic::EndCondition::natural(),
                                   rcubic::EndCondition::natural());
  const std::vector<double> ts = times(5.5 / 400, 401);
  check_shared([&] {
    std::vector<double> out;
    for (double t : ts) {
      const auto p = shared.evaluate(t);
      append(out, p.x);
      append(out, p.V);
      append(out, p.dV);
      append(out, p.ddV);
    }
    // The batch member too (it keeps its walking position on the stack, not in the spline).
    std::vector<rcubic::SplineSample> batch(ts.size());
    shared.evaluate(ts, batch);
    for (const auto& p : batch) {
      append(out, p.x);
      append(out, p.V);
    }
    out.push_back(shared.energy());
    return out;
  });
}

// SplineOptions::threads: each of the 8 threads builds a 200-segment spline with 2 and 3
// threads of its own (the segment ranges of parallel/detail/segment_ranges.hpp and the shared
// dense output); a build with a given number of threads is deterministic, so every result
// must equal the first bit for bit.
TEST_CASE("concurrency: CubicSplines built with SplineOptions::threads from 8 threads",
          "[concurrency]") {
  std::vector<rcubic::Keyframe> keys;
  for (int i = 0; i <= 200; ++i) {
    const double s = 0.35 * i;
    keys.push_back(
        {0.5 * i + 0.1 * std::sin(i), rcubic::SO3<double>::exp(V3{s, std::sin(s), -0.3 * s})});
  }
  check_shared([&] {
    std::vector<double> out;
    for (const int threads : {2, 3}) {
      rcubic::SplineOptions options;
      options.threads = threads;
      const rcubic::CubicSpline s(keys, rcubic::EndCondition::natural(),
                                  rcubic::EndCondition::natural(), options);
      for (int k = 0; k <= 256; ++k) {
        const auto p = s.evaluate(keys.back().t * k / 256);
        append(out, p.x);
        append(out, p.V);
      }
      out.push_back(s.energy());
    }
    return out;
  });
}

// fit_splines: each of the 8 threads fits a batch of 12 splines on 3 worker threads of its own
// (spline/batch_fit.hpp), and rebuilds one shared spline from its knot data; every result must
// equal the serial fits bit for bit.
TEST_CASE("concurrency: batches of splines fitted by fit_splines from 8 threads", "[concurrency]") {
  std::vector<rcubic::SplineProblem> problems;
  for (int p = 0; p < 12; ++p) {
    rcubic::SplineProblem problem;
    for (int i = 0; i <= 6 + p % 4; ++i) {
      const double s = (0.2 + 0.03 * p) * i;
      problem.keyframes.push_back(
          {0.4 * i, rcubic::SO3<double>::exp(V3{s, 0.5 * std::sin(s + p), -0.2 * s})});
    }
    if (p % 2 == 1) problem.end = rcubic::EndCondition::clamped(V3{0.1, 0.0, -0.2});
    problems.push_back(std::move(problem));
  }
  const rcubic::CubicSpline shared(problems[0].keyframes, rcubic::EndCondition::natural(),
                                   rcubic::EndCondition::natural());
  auto samples = [](const rcubic::CubicSpline<double>& s, std::vector<double>& out) {
    for (int k = 0; k <= 64; ++k) {
      const auto p = s.evaluate(s.times().back() * k / 64);
      append(out, p.x);
      append(out, p.V);
    }
    out.push_back(s.energy());
  };
  std::vector<double> serial;
  for (const auto& p : problems)
    samples(rcubic::CubicSpline<double>(p.keyframes, p.start, p.end, p.options), serial);
  samples(shared, serial);
  auto work = [&] {
    std::vector<double> out;
    for (const auto& s :
         rcubic::fit_splines<double>(problems, rcubic::BatchFitOptions{.threads = 3}))
      samples(s, out);
    samples(rcubic::CubicSpline<double>(shared.knot_data()), out);
    return out;
  };
  CHECK(work() == serial);  // on this thread (Catch2's assertions are not thread-safe)
  check_shared(work);
}
