#pragma once
/// @file approx/detail/batch_impl.hpp
/// Batch evaluation of V^2 and x^ (NearlyGeodesic::V2_batch, x_batch). Included by
/// <rcubic/approx.hpp>.
///
/// Blocks of kLanes times are evaluated in loops over lanes whose bodies are straight-line
/// code, so that the compiler vectorises across t (with -O3 -march=native: AVX2 / AVX-512
/// here). The bodies are the single evaluation's own kernels (terms, f2, v2, the
/// accelerations, phase, the frame steps of frame.hpp, rotation) with the Phi table and sincos
/// in PhiMode::lanes: both Phi branches computed and selected, the branch-free sincos kernel.
/// x_batch vectorises only with -fno-math-errno (GCC 12 keeps std::sqrt scalar while it may
/// have to set errno; rcubic never reads errno); without it the results are the same, just not
/// vectorised. Lanes with a non-finite t, outside the kernel's range, or with an undefined
/// frame are flagged and recomputed by the single evaluation, which returns the same value or
/// throws the documented error.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <type_traits>

#include "../../math/fast_sincos.hpp"
#include "../nearly_geodesic.hpp"

namespace rcubic {

template <class S>
inline Vec3<S> NearlyGeodesic<S>::v2_lane(S tau) const noexcept {
  const auto P = detail::phi_table<S, detail::PhiMode::lanes>(tau, d_);
  return v2_value(terms(tau, P), P);
}

template <class S>
inline void NearlyGeodesic<S>::x_lane_accelerations(S tau, Vec3<S>& X1, Vec3<S>& X2,
                                                    S& ph) const noexcept {
  const auto P = detail::phi_table<S, detail::PhiMode::lanes>(tau, d_);
  const FrameInputs a = accelerations<false>(tau, P);
  X1 = a.X1;
  X2 = a.X2;
  ph = phase(P, 2);
}

template <class S>
inline void NearlyGeodesic<S>::x_lane_rotation(const Vec3<S>& X1, const Vec3<S>& X2, S ph,
                                               std::array<S, 9>& out, bool& ok) const noexcept {
  // try_frame's steps (frame.hpp) without its branches: always the second Gram-Schmidt pass
  // (try_frame takes it only within 30 degrees; sending those lanes to the single evaluation
  // would make batches of such data scalar), and lanes that try_frame would scale (squares
  // outside the normal range) or reject are flagged instead. std::sqrt vectorises only where
  // it need not set errno: compile with -fno-math-errno.
  const S n1sq = squared_norm(X1), n2sq = squared_norm(X2);
  detail::FrameDraft<S> g = detail::frame_first_pass(X1, X2, n1sq);
  constexpr S lo = detail::frame_min_square<S>(), hi = detail::frame_max_square<S>();
  // products of 0/1 values, not && (control flow) or & on bools (clang warns)
  ok = S(n1sq >= lo) * S(n1sq <= hi) * S(n2sq >= lo) * S(n2sq <= hi) *
           S(g.nsq > detail::frame_undefined_below(n2sq)) *
           S(std::abs(ph) < detail::kFastSincosLimit) !=
       S(0);
  detail::frame_second_pass(g);
  const Mat3<S> r = rotation<detail::PhiMode::lanes>(detail::frame_finish(g), ph);
#pragma GCC unroll 9
  for (std::size_t j = 0; j < 9; ++j)
    out[j] = r.m[j];
}

template <class S>
void NearlyGeodesic<S>::V2_batch(std::span<const S> t, std::span<Vec3<S>> out) const {
  require_same_length(t.size(), out.size(), "V2_batch");
  if constexpr (std::is_same_v<S, double>) {
    for (std::size_t b = 0; b < t.size(); b += detail::kLanes) {
      const std::size_t n = std::min(detail::kLanes, t.size() - b);
      std::array<S, detail::kLanes> tau{};
      for (std::size_t l = 0; l < detail::kLanes; ++l)
        tau[l] = t[b + (l < n ? l : n - 1)] - t0_;
      std::array<std::array<S, detail::kLanes>, 3> v{};
      for (std::size_t l = 0; l < detail::kLanes; ++l) {
        const Vec3<S> r = v2_lane(tau[l]);
        v[0][l] = r[0];
        v[1][l] = r[1];
        v[2][l] = r[2];
      }
      for (std::size_t l = 0; l < n; ++l) {
        const Vec3<S> r{v[0][l], v[1][l], v[2][l]};
        const bool in_range = detail::abs(S(0.5) * d_ * tau[l]) < detail::kFastSincosLimit;
        out[b + l] = isfinite(r) && in_range ? r : V2(t[b + l]);
      }
    }
  } else {
    for (std::size_t i = 0; i < t.size(); ++i)
      out[i] = V2(t[i]);
  }
}

template <class S>
void NearlyGeodesic<S>::x_batch(std::span<const S> t, std::span<SO3<S>> out) const {
  require_same_length(t.size(), out.size(), "x_batch");
  if constexpr (std::is_same_v<S, double>) {
    if (geodesic_ || beta_zero_ || !frame_at_t0_) {
      for (std::size_t i = 0; i < t.size(); ++i)
        out[i] = x(t[i]);
      return;
    }
    for (std::size_t b = 0; b < t.size(); b += detail::kLanes) {
      const std::size_t n = std::min(detail::kLanes, t.size() - b);
      std::array<S, detail::kLanes> tau{};
      for (std::size_t l = 0; l < detail::kLanes; ++l)
        tau[l] = t[b + (l < n ? l : n - 1)] - t0_;
      // Stage 1 and stage 2 are separate lane loops (each vectorises; one fused loop does not).
      std::array<std::array<S, detail::kLanes>, 3> x1{}, x2{};
      std::array<S, detail::kLanes> ph{};
      for (std::size_t l = 0; l < detail::kLanes; ++l) {
        Vec3<S> X1, X2;
        x_lane_accelerations(tau[l], X1, X2, ph[l]);
        x1[0][l] = X1[0];
        x1[1][l] = X1[1];
        x1[2][l] = X1[2];
        x2[0][l] = X2[0];
        x2[1][l] = X2[1];
        x2[2][l] = X2[2];
      }
      std::array<std::array<S, detail::kLanes>, 9> m{};
      std::array<S, detail::kLanes> ok{};  // 1 or 0: a double keeps the loop in one type
      for (std::size_t l = 0; l < detail::kLanes; ++l) {
        std::array<S, 9> r{};
        bool lane_ok = false;
        x_lane_rotation(Vec3<S>{x1[0][l], x1[1][l], x1[2][l]},
                        Vec3<S>{x2[0][l], x2[1][l], x2[2][l]}, ph[l], r, lane_ok);
        m[0][l] = r[0];  // written out so that the lane loop stays a single loop
        m[1][l] = r[1];
        m[2][l] = r[2];
        m[3][l] = r[3];
        m[4][l] = r[4];
        m[5][l] = r[5];
        m[6][l] = r[6];
        m[7][l] = r[7];
        m[8][l] = r[8];
        ok[l] = lane_ok ? S(1) : S(0);
      }
      for (std::size_t l = 0; l < n; ++l) {
        Mat3<S> r;
        for (std::size_t j = 0; j < 9; ++j)
          r.m[j] = m[j][l];
        const bool in_range = detail::abs(S(0.5) * d_ * tau[l]) < detail::kFastSincosLimit;
        out[b + l] = ok[l] != S(0) && in_range && isfinite(r)
                         ? SO3<S>::from_orthonormal_unchecked(r)
                         : x(t[b + l]);
      }
    }
  } else {
    for (std::size_t i = 0; i < t.size(); ++i)
      out[i] = x(t[i]);
  }
}

}  // namespace rcubic
