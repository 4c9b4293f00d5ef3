#pragma once
/// @file spline/batch_fit.hpp
/// Many splines fitted in one call, spread over threads: one problem (keyframes, end
/// conditions, solver options) per spline, each solved by the CubicSpline constructor on
/// whichever worker thread takes it next. Every fit is independent and the solver keeps no
/// state between fits, so each result is bit for bit the spline of a CubicSpline built from
/// that problem alone, whatever the number of threads or the order the problems are taken in
/// (tests/test_spline_batch.cpp, tests/test_concurrency.cpp). A problem's own
/// SplineOptions::threads still splits its segments (the threads multiply).

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "../validate.hpp"
#include "options.hpp"

namespace rcubic {

/// One spline to fit: the CubicSpline constructor's arguments. `SplineProblem` is the double one.
template <class S>
struct BasicSplineProblem {
  std::vector<BasicKeyframe<S>> keyframes;
  BasicEndCondition<S> start = BasicEndCondition<S>::natural();
  BasicEndCondition<S> end = BasicEndCondition<S>::natural();
  SplineOptions options{};
};
using SplineProblem = BasicSplineProblem<double>;

struct BatchFitOptions {
  /// Worker threads (>= 1): at most this many fits run at once. 1 fits on the calling thread;
  /// more start that many threads (never more than there are problems), joined before the
  /// call returns.
  int threads = 1;
};

/// One problem's outcome: its spline, or the exception its fit threw.
template <class S>
class BasicFitResult {
 public:
  explicit BasicFitResult(CubicSpline<S>&& spline) : spline_(std::move(spline)) {}
  explicit BasicFitResult(std::exception_ptr error) : error_(std::move(error)) {}

  [[nodiscard]] bool ok() const noexcept { return spline_.has_value(); }
  /// The spline. @throws what the fit threw, if it failed.
  [[nodiscard]] const CubicSpline<S>& spline() const& {
    if (!spline_) std::rethrow_exception(error_);
    return *spline_;
  }
  /// The spline, moved out. @throws what the fit threw, if it failed.
  [[nodiscard]] CubicSpline<S> spline() && {
    if (!spline_) std::rethrow_exception(error_);
    return std::move(*spline_);
  }
  /// What the fit threw (null if it succeeded).
  [[nodiscard]] const std::exception_ptr& error() const noexcept { return error_; }

 private:
  std::optional<CubicSpline<S>> spline_;
  std::exception_ptr error_;
};
using FitResult = BasicFitResult<double>;

namespace detail {

/// Fits problems[i] into out[i] on `threads` workers taking the next index in turn, so that
/// the indices are claimed in increasing order. With `stop_at_failure`, no index is claimed
/// after a fit has failed: every index below a failed one has been claimed, so the lowest
/// failure among the fits done is the lowest failure of the batch.
template <class S>
void fit_into(std::span<const BasicSplineProblem<S>> problems, int threads, bool stop_at_failure,
              std::vector<std::optional<BasicFitResult<S>>>& out) {
  out.clear();
  out.resize(problems.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    while (!(stop_at_failure && failed.load(std::memory_order_relaxed))) {
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= problems.size()) return;
      const BasicSplineProblem<S>& p = problems[i];
      try {
        out[i].emplace(CubicSpline<S>(std::span<const BasicKeyframe<S>>(p.keyframes), p.start,
                                      p.end, p.options));
      } catch (...) {
        out[i].emplace(std::current_exception());
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };
  const std::size_t workers =
      std::min(static_cast<std::size_t>(threads), std::max<std::size_t>(problems.size(), 1));
  {
    std::vector<std::jthread> pool;
    pool.reserve(workers - 1);
    for (std::size_t w = 1; w < workers; ++w)
      pool.emplace_back(work);
    work();
  }  // joined here
}

}  // namespace detail

/// Fits every problem (each as CubicSpline(problem.keyframes, problem.start, problem.end,
/// problem.options) would) on options.threads threads; result i is problem i's spline or
/// the exception its fit threw. A failed fit does not stop the others.
/// @throws rcubic::invalid_argument for options.threads < 1; std::system_error if a thread
///         cannot be started.
template <class S>
std::vector<BasicFitResult<S>> try_fit_splines(std::span<const BasicSplineProblem<S>> problems,
                                               const BatchFitOptions& options = {}) {
  detail::require_positive_count("try_fit_splines", "BatchFitOptions::threads (must be >= 1)",
                                 options.threads);
  std::vector<std::optional<BasicFitResult<S>>> slots;
  detail::fit_into(problems, options.threads, false, slots);
  std::vector<BasicFitResult<S>> results;
  results.reserve(slots.size());
  for (auto& r : slots)
    results.push_back(std::move(*r));
  return results;
}

/// The splines of every problem, in order (each as CubicSpline(problem.keyframes,
/// problem.start, problem.end, problem.options) would), fitted on options.threads threads.
/// After a fit fails no further problem is started.
/// @throws rcubic::batch_error for the lowest-numbered problem whose fit failed: its message
///         is "fit_splines: problem <i>: " and that fit's, `index()` is i and `cause()` what
///         it threw. rcubic::invalid_argument for options.threads < 1.
template <class S>
std::vector<CubicSpline<S>> fit_splines(std::span<const BasicSplineProblem<S>> problems,
                                        const BatchFitOptions& options = {}) {
  constexpr const char* who = "fit_splines";
  detail::require_positive_count(who, "BatchFitOptions::threads (must be >= 1)", options.threads);
  std::vector<std::optional<BasicFitResult<S>>> slots;
  detail::fit_into(problems, options.threads, true, slots);
  for (std::size_t i = 0; i < slots.size(); ++i) {
    if (slots[i] && !slots[i]->ok()) {
      std::string what = "unknown exception";
      try {
        std::rethrow_exception(slots[i]->error());
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      throw batch_error(std::string(who) + ": problem " + std::to_string(i) + ": " + what, i,
                        slots[i]->error());
    }
  }
  std::vector<CubicSpline<S>> splines;
  splines.reserve(slots.size());
  for (auto& r : slots)
    splines.push_back(std::move(*r).spline());
  return splines;
}

}  // namespace rcubic

// rcubic::precompiled: this area's instantiations for double, declared extern.
#if defined(RCUBIC_PRECOMPILED)
#define RCUBIC_PRECOMPILE_BATCH_FIT
#include "../precompiled/instantiations.hpp"
#endif
