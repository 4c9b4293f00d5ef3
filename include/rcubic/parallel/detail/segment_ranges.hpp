#pragma once
/// @file parallel/detail/segment_ranges.hpp
/// n independent segments of work split into contiguous ranges, run on threads of their own:
/// the segments of one shooting pass on up to SplineOptions::threads threads (shoot,
/// spline/detail/shot.hpp). Each segment's integration depends only on its own knot data, so
/// the ranges are independent; what they share (the residual's sums, the dense output's order)
/// is combined by the caller afterwards, in segment order. Knows no rcubic type.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace rcubic::detail {

/// How many ranges n segments are split into with `threads` threads (an int, as
/// SplineOptions::threads, which its callers have checked to be >= 1): at most `threads`, and
/// at most one per `min_per_range` segments (at least 1; the spline solver passes
/// kMinSegmentsPerRange, spline/detail/tuning.hpp).
inline std::size_t segment_range_count(std::size_t n, int threads,
                                       std::size_t min_per_range) noexcept {
  const std::size_t by_size = std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_per_range));
  return std::clamp<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)), 1, by_size);
}

/// The first segment of range r of `ranges` over n segments (r = ranges gives n): the ranges
/// differ in length by at most one segment.
inline std::size_t segment_range_begin(std::size_t n, std::size_t ranges, std::size_t r) noexcept {
  return n / ranges * r + std::min(r, n % ranges);
}

/// Calls body(r, begin, end) for each range r of `ranges` over n segments: range 0 on the
/// calling thread, the others on threads of their own, all joined before it returns. An
/// exception thrown by a body is rethrown here (the first range's first) after every thread
/// is joined, so no thread outlives the call.
template <class Body>
void for_each_segment_range(std::size_t n, std::size_t ranges, Body&& body) {
  if (ranges <= 1) {
    body(std::size_t{0}, std::size_t{0}, n);
    return;
  }
  std::vector<std::exception_ptr> errors(ranges);
  auto run = [&](std::size_t r) {
    try {
      body(r, segment_range_begin(n, ranges, r), segment_range_begin(n, ranges, r + 1));
    } catch (...) {
      errors[r] = std::current_exception();
    }
  };
  {
    std::vector<std::jthread> workers;
    workers.reserve(ranges - 1);
    try {
      for (std::size_t r = 1; r < ranges; ++r)
        workers.emplace_back(run, r);
    } catch (...) {  // a thread could not be started: its range runs here
      for (std::size_t r = workers.size() + 1; r < ranges; ++r)
        run(r);
    }
    run(0);
  }  // the jthreads join here
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace rcubic::detail
