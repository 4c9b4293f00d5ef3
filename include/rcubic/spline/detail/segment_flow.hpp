#pragma once
/// @file spline/detail/segment_flow.hpp
/// The flow of one Riemannian cubic segment (taylor_series.hpp) with its Jacobian
/// (variation.hpp): the integration of a segment that each shooting pass runs, and its
/// accuracy.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include <Eigen/Core>

#include "step_store.hpp"
#include "taylor_series.hpp"
#include "tuning.hpp"
#include "variation.hpp"

namespace rcubic::detail {

/// The truncation tolerances of one integration: the flow's (`kTaylorTolerance` for the final,
/// exact residual and the dense output; looser in early Newton iterations, where the residual
/// is far above it) and the variational equation's.
template <class S>
struct FlowAccuracy {
  S taylor = kTaylorTolerance<S>;
  S jacobian = kJacobianTolerance<S>;
  [[nodiscard]] bool exact() const noexcept { return taylor <= kTaylorTolerance<S>; }
};
/// The state at the end of a segment.
template <class S>
struct SegmentEnd {
  Vec3<S> V, dV, ddV;
  Quat<S> q;              ///< normalised
  std::size_t steps = 0;  ///< steps taken
  std::size_t coefs = 0;  ///< sum of (order + 1) over them: the dense output's size
};

/// Rows (eta, V, V') at the end of a segment, columns (V, V', V'') at its start.
template <class S>
using SegmentJacobian = Eigen::Matrix<S, 9, 9>;

/// Integrates the segment [t0, t0 + h] from (V, V', V'', q0).
/// Steps are of equal length within the segment (the length the coefficients allow,
/// shortened so that a whole number of them fits, then the order lowered to what that length
/// needs) and the last one ends exactly at t0 + h.
/// If `dense` is given (a StepStore, or with Store = StepRange one range of shoot's threaded
/// final pass), the steps are appended to it. If `jacobian` is given, it receives the
/// Jacobian of the segment end (attitude variation eta, V, V') with respect to the knot data
/// (V, V', V''): eq. (4) and eta' = Y - V x eta summed on the same steps, each to its
/// jacobian_order (see kJacobianTolerance). In the exact pass, `residual_scale` is the time
/// scale H of term_error_sq (0: h). Nothing is allocated unless `dense` grows.
/// @return false if a coefficient is not finite or more than kMaxStepsPerSegment are needed.
template <class S, class Store = StepStore<S>>
bool integrate_segment(S t0, S h, Vec3<S> V, Vec3<S> dV, Vec3<S> ddV, Quat<S> q0,
                       SegmentEnd<S>& end, std::type_identity_t<Store>* dense = nullptr,
                       SegmentJacobian<std::type_identity_t<S>>* jacobian = nullptr,
                       const FlowAccuracy<std::type_identity_t<S>>& accuracy = {},
                       std::type_identity_t<S>* step_hint = nullptr,
                       std::type_identity_t<S> residual_scale = 0) {
  TaylorStep<S> st;
  // term_error_sq: the residual's units in the exact pass (the time scale given, else h).
  if (accuracy.exact()) st.scale = residual_scale > 0 ? residual_scale : h;
  Variation<S> var;
  if (jacobian != nullptr) var = Variation<S>::identity();
  std::size_t coefs = 0;
  S done = 0;
  S pieces = 1;
  for (int n = 0; n < kMaxStepsPerSegment; ++n) {
    const S remaining = h - done;
    // After the first step the piece length is known: asking for no more than that stops the
    // series at the order the piece needs (asking for the whole remainder took every step but
    // the last to kTaylorMaxOrder, and then lowered the order: a third of a pass's work).
    // The first step asks for kStepHintGrowth times the step length of the previous segment
    // (`step_hint`), in equal pieces, so that the series need not reach kTaylorMaxOrder to find
    // its length.
    S ask = std::min(remaining, h / pieces);
    if (n == 0 && step_hint != nullptr && *step_hint > 0 && kStepHintGrowth<S> * *step_hint < h)
      ask = h / std::ceil(h / (kStepHintGrowth<S> * *step_hint));
    if (!taylor_coefficients(V, dV, ddV, q0, ask, st, accuracy.taylor)) return false;
    bool last = !(st.length < remaining);
    if (!last) {
      // Equal pieces: the first short step fixes how many the rest of the segment takes.
      if (n == 0) {
        pieces = std::ceil(remaining / st.length * (1 - S(1e-12)));
        if (!(pieces < kMaxStepsPerSegment)) return false;
      }
      st.length = std::min(st.length, h / pieces);
      if (st.length >= remaining * (1 - 1e-12)) {  // the last piece, up to rounding
        st.length = remaining;
        last = true;
      }
      st.order = order_for(st, accuracy.taylor);
    }
    st.t0 = t0 + done;
    coefs += static_cast<std::size_t>(st.order) + 1;
    if (dense != nullptr) dense->append(st);
    if (jacobian != nullptr) {
      st.jacobian_order = order_for(st, accuracy.jacobian);
      var.advance(st);
    }
    const FlowPoint<S> e = evaluate_step(st, st.length);
    V = e.V;
    dV = e.dV;
    ddV = e.ddV;
    q0 = e.q.normalised();
    if (last) {
      if (step_hint != nullptr) *step_hint = h / static_cast<S>(n + 1);
      end = SegmentEnd<S>{V, dV, ddV, q0, static_cast<std::size_t>(n) + 1, coefs};
      if (jacobian != nullptr) {
        for (std::size_t c = 0; c < 3; ++c) {
          for (std::size_t j = 0; j < kColumns; ++j) {
            const auto r = static_cast<Eigen::Index>(c), col = static_cast<Eigen::Index>(j);
            (*jacobian)(r, col) = var.E[c][j];
            (*jacobian)(3 + r, col) = var.Y[c][j];
            (*jacobian)(6 + r, col) = var.dY[c][j];
          }
        }
      }
      return isfinite(V) && isfinite(dV) && isfinite(ddV);
    }
    done += st.length;
  }
  return false;
}

}  // namespace rcubic::detail
