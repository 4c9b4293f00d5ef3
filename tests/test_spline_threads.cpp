// SplineOptions::threads: the segment ranges (parallel/detail/segment_ranges.hpp), the shared
// dense output (SharedStepStore, spline/detail/segment_flow.hpp), and threaded builds checked
// independently (CVODE from the knot data) and against the serial build. The same builds run
// under ThreadSanitizer in test_concurrency.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <rcubic/spline.hpp>

#include "support/cvode_reference.hpp"
#include "support/irregular_keyframes.hpp"
#include "support/random_keyframes.hpp"
#include "support/shooting_jacobian.hpp"

using rcubic::CubicSpline;
using rcubic::EndCondition;
using rcubic::SplineOptions;
namespace detail = rcubic::detail;

namespace {

SplineOptions with_threads(int threads) {
  SplineOptions o;
  o.threads = threads;
  return o;
}

/// x, V, V' of `s` at 7 points per segment (knots included), for comparing two builds.
std::vector<double> samples(const CubicSpline<>& s) {
  std::vector<double> out;
  const auto& t = s.times();
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    for (int j = 0; j < 7; ++j) {
      const auto p = s.evaluate(t[i] + (t[i + 1] - t[i]) * j / 7.0);
      out.insert(out.end(), p.x.matrix().m.begin(), p.x.matrix().m.end());
      out.insert(out.end(), p.V.c.begin(), p.V.c.end());
      out.insert(out.end(), p.dV.c.begin(), p.dV.c.end());
    }
  }
  return out;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST_CASE("segment ranges: contiguous, balanced, at least kMinSegmentsPerRange each",
          "[spline][threads]") {
  for (const std::size_t n : {1u, 63u, 64u, 127u, 128u, 191u, 192u, 1000u, 1001u}) {
    for (const int threads : {1, 2, 3, 7, 64}) {
      CAPTURE(n, threads);
      const std::size_t ranges =
          detail::segment_range_count(n, threads, detail::kMinSegmentsPerRange);
      const auto most = static_cast<std::size_t>(threads);
      CHECK(ranges >= 1);
      CHECK(ranges <= most);
      if (ranges > 1) CHECK(n / ranges >= detail::kMinSegmentsPerRange);
      // As many ranges as the threads allow and the sizes admit.
      CHECK((ranges == most || (ranges + 1) * detail::kMinSegmentsPerRange > n));
      CHECK(detail::segment_range_begin(n, ranges, 0) == 0);
      CHECK(detail::segment_range_begin(n, ranges, ranges) == n);
      std::size_t shortest = n, longest = 0;
      for (std::size_t r = 0; r < ranges; ++r) {
        const std::size_t len = detail::segment_range_begin(n, ranges, r + 1) -
                                detail::segment_range_begin(n, ranges, r);
        shortest = std::min(shortest, len);
        longest = std::max(longest, len);
      }
      CHECK(longest - shortest <= 1);
    }
  }
}

TEST_CASE("for_each_segment_range runs every range once and rethrows a range's exception",
          "[spline][threads]") {
  constexpr std::size_t n = 100, ranges = 4;
  std::vector<int> runs(ranges, 0);
  std::vector<std::size_t> covered(n, 0);
  detail::for_each_segment_range(n, ranges, [&](std::size_t r, std::size_t begin, std::size_t end) {
    ++runs[r];
    for (std::size_t k = begin; k < end; ++k)
      ++covered[k];
  });
  CHECK(runs == std::vector<int>(ranges, 1));
  CHECK(covered == std::vector<std::size_t>(n, 1));

  std::vector<int> ran(ranges, 0);
  CHECK_THROWS_WITH(detail::for_each_segment_range(n, ranges,
                                                   [&](std::size_t r, std::size_t, std::size_t) {
                                                     ran[r] = 1;
                                                     if (r == 2) throw std::runtime_error("two");
                                                   }),
                    "two");
  CHECK(ran == std::vector<int>(ranges, 1));  // the other ranges ran to the end
}

TEST_CASE("SharedStepStore: the merged steps are those of one store filled in order",
          "[spline][threads]") {
  // Steps of 60 segments of a converged spline, integrated without step-length hints, so
  // that the steps do not depend on how the segments are split.
  const auto keys = rcubic::test::random_walk(60, 0.5, 17);
  const CubicSpline<> s(keys, EndCondition::natural(), EndCondition::natural());
  const auto pb = rcubic::test::natural_problem(keys);
  const auto z = rcubic::test::knot_data(s);
  const std::size_t n = pb.segments();
  auto integrate = [&](std::size_t k, auto* store) {
    detail::SegmentEnd<double> end;
    using Store = std::remove_pointer_t<decltype(store)>;
    REQUIRE(detail::integrate_segment<double, Store>(pb.t[k], pb.h[k], z[k].V, z[k].dV, z[k].ddV,
                                                     pb.q[k], end, store));
  };
  detail::StepStore<double> serial;
  for (std::size_t k = 0; k < n; ++k)
    integrate(k, &serial);
  REQUIRE(serial.coefs.size() > 1000);

  // Room for twice all (no range spills), for half (every range spills part of its steps),
  // and for none (all spill).
  for (const std::size_t room :
       {2 * serial.coefs.size(), serial.coefs.size() / 2, std::size_t{0}}) {
    CAPTURE(room);
    detail::StepStore<double> store;
    store.reserve(0, room);
    const std::vector<std::size_t> weights{20, 20, 20};
    detail::SharedStepStore<double> shared(store, weights);
    for (std::size_t r = 0; r < 3; ++r) {  // in any order: the ranges are independent
      const std::size_t range = 2 - r;
      for (std::size_t k = 20 * range; k < 20 * range + 20; ++k)
        integrate(k, &shared.range(range));
    }
    for (std::size_t r = 0; r < 3; ++r)  // the spill is exercised when the room is short
      CHECK(shared.range(r).spill.empty() == (room > serial.coefs.size()));
    shared.merge();
    REQUIRE(store.steps.size() == serial.steps.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < serial.steps.size(); ++i) {
      const auto& a = serial.steps[i];
      const auto& b = store.steps[i];
      REQUIRE(a.order == b.order);
      if (a.t0 != b.t0 || a.length != b.length) ++mismatches;
      REQUIRE(b.offset + b.order < store.coefs.size());
      for (std::uint32_t j = 0; j <= a.order; ++j) {
        const auto& ca = serial.coefs[a.offset + j];
        const auto& cb = store.coefs[b.offset + j];
        if (!(ca.v == cb.v) || ca.q.w != cb.q.w || ca.q.x != cb.q.x || ca.q.y != cb.q.y ||
            ca.q.z != cb.q.z)
          ++mismatches;
      }
    }
    CHECK(mismatches == 0);
    // What a spline's evaluation reads: the energy summed over the stored polynomials.
    CHECK(detail::stored_energy(store) == detail::stored_energy(serial));
  }
}

namespace {

struct Case {
  const char* name;
  std::vector<rcubic::Keyframe> keys;
  EndCondition start, end;
};

/// The build of `c` with each of `thread_counts`: checked by CVODE from its knot data, within
/// the tolerance of the serial build, and bitwise the same when built again.
void check_threaded_builds(const Case& c, std::initializer_list<int> thread_counts) {
  INFO(c.name);
  const std::size_t n = c.keys.size() - 1;
  REQUIRE(detail::segment_range_count(n, 2, detail::kMinSegmentsPerRange) ==
          2);  // threads are used
  const CubicSpline<> serial(c.keys, c.start, c.end);
  for (const int threads : thread_counts) {
    INFO("threads = " << threads << ": "
                      << detail::segment_range_count(n, threads, detail::kMinSegmentsPerRange)
                      << " ranges");
    const CubicSpline<> s(c.keys, c.start, c.end, with_threads(threads));
    check_passes(s, rcubic::test::check_spline(s, c.keys, c.start, c.end));
    // Two solutions within the tolerance of the same spline.
    CHECK(max_difference(samples(s), samples(serial)) <= 1e-8);
    CHECK(std::abs(s.energy() - serial.energy()) <= 1e-9 * serial.energy());
    // The same number of threads gives the same spline, bitwise.
    const CubicSpline<> again(c.keys, c.start, c.end, with_threads(threads));
    CHECK(samples(again) == samples(s));
  }
}

}  // namespace

TEST_CASE(
    "threaded builds: independently checked, the serial spline to the tolerance, and "
    "deterministic",
    "[spline][threads]") {
  // At least 2 kMinSegmentsPerRange segments each, so that 2 threads make 2 ranges; the walk
  // of 200 makes 3 with 3 threads.
  const std::vector<Case> cases{
      {"0.5 rad walk, 200 segments", rcubic::test::random_walk(200, 0.5, 5),
       EndCondition::natural(), EndCondition::natural()},
      {"clamped 1 rad walk at irregular times, 140 segments",
       rcubic::test::random_walk_at(140, 1.0, 9, [](int i) { return i + 0.4 * std::sin(i); }),
       EndCondition::clamped({0.2, 0, -0.1}), EndCondition::clamped({0, 0.3, 0})},
      {"1.5 rad, ratio 3 irregular walk of 140 keyframes (damped Newton, 28 steps)",
       rcubic::test::irregular_walk(1.5, 3, 3, 140), EndCondition::natural(),
       EndCondition::natural()},
      {"periodic loop of 141 keyframes", rcubic::test::irregular_loop(1.5, 3, 1, 140),
       EndCondition::periodic(), EndCondition::periodic()},
  };
  for (const Case& c : cases)
    check_threaded_builds(c, {2, 3});
}

TEST_CASE(
    "threaded builds through the globalisers: independently checked and the serial "
    "spline to the tolerance",
    "[spline][threads]") {
  // The direct solve stalls on this set (it fails with 49 iterations allowed, which disables
  // the globalisers); the continuation's stages and the polish take SplineOptions::threads.
  check_threaded_builds({"2.5 rad, ratio 3 irregular walk of 140 keyframes",
                         rcubic::test::irregular_walk(2.5, 3, 1, 140), EndCondition::natural(),
                         EndCondition::natural()},
                        {2});
}

TEST_CASE("SplineOptions::threads below 1 is rejected", "[spline][threads]") {
  const auto keys = rcubic::test::random_walk(4, 0.3, 1);
  for (const int threads : {0, -1}) {
    auto build = [&] {
      return CubicSpline<>(keys, EndCondition::natural(), EndCondition::natural(),
                           with_threads(threads));
    };
    CHECK_THROWS_AS(build(), rcubic::invalid_argument);
    CHECK_THROWS_WITH(build(), Catch::Matchers::Contains("SplineOptions::threads (must be >= 1)"));
  }
}
