#pragma once
/// @file spline/detail/shot.hpp
/// One shooting pass: every segment integrated from given knot data (on the threads of
/// SplineOptions::threads), and the scaled residual of the conditions of problem.hpp.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "../../parallel/detail/segment_ranges.hpp"
#include "huge_page_allocator.hpp"
#include "problem.hpp"
#include "segment_flow.hpp"
#include "tuning.hpp"

namespace rcubic::detail {

/// One integration of every segment from given knot data, with the scaled residual.
template <class S>
struct Shot {
  std::vector<SegmentEnd<S>, HugePageAllocator<SegmentEnd<S>>> ends;
  /// rotation residuals log(R_{k+1}^T x_k(t_{k+1}))
  std::vector<Vec3<S>, HugePageAllocator<Vec3<S>>> rho;
  bool linearised = false;  ///< the system received every segment's Jacobian here
  S max_residual = std::numeric_limits<S>::infinity();
  S merit = std::numeric_limits<S>::infinity();  ///< sum of squares
  bool ok = false;
  bool exact = false;             ///< integrated at kTaylorTolerance (the residual is the true one)
  std::size_t worst_segment = 0;  ///< the segment whose conditions have the largest residual
  S runner_up = 0;                ///< the largest residual of any other segment's conditions
};

/// Integrates every segment from z and fills the residual. With `system`, each segment's
/// Jacobian is handed to system->linearise(pb, z, out, k, J) as soon as the segment is done
/// (so no Jacobian is stored; system->begin_linearisation(pb) is called first); with `dense`,
/// every step is appended to it (the final pass). ok = false if a segment could not be
/// integrated (a diverging trial point). `accuracy` sets the truncation tolerances
/// (FlowAccuracy; the default is the exact one).
///
/// `threads` > 1 splits the segments into contiguous ranges (parallel/detail/segment_ranges.hpp),
/// each integrated on a thread of its own with its own step-length hint, so the steps, and the
/// result's rounding, depend on the number of ranges; the residual is summed afterwards in
/// segment order. With one range this is the serial pass.
template <class S, class System>
void shoot(const ShootingProblem<S>& pb, std::span<const KnotData<std::type_identity_t<S>>> z,
           Shot<S>& out, System* system, StepStore<std::type_identity_t<S>>* dense = nullptr,
           const FlowAccuracy<std::type_identity_t<S>>& accuracy = {}, int threads = 1) {
  const std::size_t n = pb.segments();
  out.ends.resize(n);
  out.rho.resize(n);
  out.linearised = false;
  out.ok = false;
  out.max_residual = out.merit = std::numeric_limits<S>::infinity();
  out.exact = accuracy.exact();
  out.worst_segment = 0;
  out.runner_up = 0;
  if (system != nullptr) system->begin_linearisation(pb);
  // Range r integrates segments [begin, end): failed[r] is the first it could not integrate
  // (end if none), linearised[r] whether the system took each of its Jacobians.
  const std::size_t ranges = segment_range_count(n, threads, kMinSegmentsPerRange);
  std::vector<std::size_t> failed(ranges);
  std::vector<char> linearised(ranges, 0);
  // With several ranges, the dense output is shared out between them (SharedStepStore).
  std::optional<SharedStepStore<S>> shared;
  if (dense != nullptr && ranges > 1) {
    std::vector<std::size_t> weights(ranges);
    for (std::size_t r = 0; r < ranges; ++r)
      weights[r] = segment_range_begin(n, ranges, r + 1) - segment_range_begin(n, ranges, r);
    shared.emplace(*dense, weights);
  }
  for_each_segment_range(n, ranges, [&](std::size_t r, std::size_t begin, std::size_t end) {
    bool took_all = system != nullptr;
    SegmentJacobian<S> J;
    S step_hint = 0;  // the last segment's step length (integrate_segment)
    failed[r] = end;
    for (std::size_t k = begin; k < end; ++k) {
      SegmentEnd<S>& e = out.ends[k];
      // The same call into either store: the range's share of the shared one, or `dense`.
      // The exact pass measures truncation in the units of the conditions at t_{k+1}, whose
      // V and V' mismatches are scaled by hbar[k + 1] (term_error_sq).
      auto integrate_into = [&]<class Store>(Store* store) {
        return integrate_segment<S, Store>(pb.t[k], pb.h[k], z[k].V, z[k].dV, z[k].ddV, pb.q[k], e,
                                           store, system != nullptr ? &J : nullptr, accuracy,
                                           &step_hint, std::max(pb.h[k], pb.hbar[k + 1]));
      };
      if (!(shared ? integrate_into(&shared->range(r)) : integrate_into(dense))) {
        failed[r] = k;
        return;
      }
      out.rho[k] = (pb.R[k + 1].inverse() * rotation_of(e.q)).log();
      if (took_all) took_all = system->linearise(pb, z, out, k, J);
    }
    linearised[r] = took_all ? 1 : 0;
  });
  for (std::size_t r = 0; r < ranges; ++r) {
    if (failed[r] != segment_range_begin(n, ranges, r + 1)) {
      out.worst_segment = failed[r];
      return;
    }
  }
  if (shared) shared->merge();
  S worst = 0, sum = 0;
  std::size_t segment = 0;  // the segment whose conditions are being added
  auto add = [&](const Vec3<S>& r) {
    const S m = max_abs(r);
    if (m > worst) {
      if (segment != out.worst_segment) out.runner_up = std::max(out.runner_up, worst);
      worst = m;
      out.worst_segment = segment;
    } else if (segment != out.worst_segment) {
      out.runner_up = std::max(out.runner_up, m);
    }
    sum += squared_norm(r);
  };
  if (!pb.periodic()) {
    add(pb.start.is_clamped() ? (z[0].V - pb.start.V) * pb.h[0] : z[0].dV * (pb.h[0] * pb.h[0]));
  }
  for (std::size_t k = 0; k < n; ++k) {
    segment = k;
    const SegmentEnd<S>& e = out.ends[k];
    add(out.rho[k]);
    if (k + 1 < n || pb.periodic()) {  // continuity at t_{k+1}, or across the wrap to t_0
      const std::size_t next = k + 1 < n ? k + 1 : 0;
      const S s = pb.hbar[next];
      add((e.V - z[next].V) * s);
      add((e.dV - z[next].dV) * (s * s));
    }
  }
  if (!pb.periodic()) {
    const S hn = pb.h[n - 1];
    const SegmentEnd<S>& last = out.ends[n - 1];
    add(pb.end.is_clamped() ? (last.V - pb.end.V) * hn : last.dV * (hn * hn));
  }
  out.max_residual = worst;
  out.merit = sum;
  out.ok = std::isfinite(sum);
  out.linearised = system != nullptr && out.ok &&
                   std::all_of(linearised.begin(), linearised.end(), [](char c) { return c != 0; });
}

}  // namespace rcubic::detail
