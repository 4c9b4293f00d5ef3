#pragma once
/// @file spline/detail/step_store.hpp
/// The dense output of a shooting pass: the Taylor steps of every segment (their polynomials
/// are the solution), stored for evaluation and for J, serially or by several threads at once.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "huge_page_allocator.hpp"
#include "taylor_series.hpp"

namespace rcubic::detail {

/// A stored step: its coefficients are coefs[offset .. offset + order] of its StepStore.
template <class S>
struct StepRecord {
  S t0 = 0;
  S length = 0;
  std::uint32_t offset = 0, order = 0;
};

/// One order of a step's polynomials.
template <class S>
struct Coef {
  Vec3<S> v;
  Quat<S> q;
};

/// The steps of one integration of a whole spline, with only the coefficients each step
/// uses, contiguously (about 1 kB per step; in huge pages once large, huge_page_allocator.hpp).
template <class S>
struct StepStore {
  std::vector<StepRecord<S>> steps;
  std::vector<Coef<S>, HugePageAllocator<Coef<S>>> coefs;

  void clear() noexcept {
    steps.clear();
    coefs.clear();
  }
  void reserve(std::size_t n_steps, std::size_t n_coefs) {
    steps.reserve(n_steps);
    coefs.reserve(n_coefs);
  }
  void append(const TaylorStep<S>& st) {
    steps.push_back(StepRecord<S>{st.t0, st.length, static_cast<std::uint32_t>(coefs.size()),
                                  static_cast<std::uint32_t>(st.order)});
    for (std::size_t k = 0; k <= static_cast<std::size_t>(st.order); ++k)
      coefs.push_back(Coef<S>{st.v[k], st.q[k]});
  }
};

/// One range's share of a StepStore that several threads fill at once (shoot's threaded final
/// pass, shot.hpp): the range writes its coefficients into the slots [next, end) of the
/// shared store's coefs, sized beforehand, and keeps its step records; past `end` it goes on
/// in `spill` (records from `first_spilled` on point there). Writing into the shared store,
/// instead of into a store of the thread's own that is copied after, matters: those
/// temporary megabytes were freed back to the system and faulted in again on every build
/// (30 times the page faults of a serial build at n = 400, and half the threads' gain).
template <class S>
struct StepRange {
  Coef<S>* slots = nullptr;  ///< the shared store's coefs.data()
  std::uint32_t next = 0, end = 0;
  std::vector<StepRecord<S>> steps;
  std::vector<Coef<S>> spill;
  std::size_t first_spilled = 0;  ///< steps.size() until the slots run out

  void append(const TaylorStep<S>& st) {
    const auto count = static_cast<std::uint32_t>(st.order) + 1;
    if (spill.empty() && end - next >= count) {
      steps.push_back(StepRecord<S>{st.t0, st.length, next, count - 1});
      for (std::size_t k = 0; k < count; ++k)
        slots[next + k] = Coef<S>{st.v[k], st.q[k]};
      next += count;
      return;
    }
    if (spill.empty()) first_spilled = steps.size();
    steps.push_back(
        StepRecord<S>{st.t0, st.length, static_cast<std::uint32_t>(spill.size()), count - 1});
    for (std::size_t k = 0; k < count; ++k)
      spill.push_back(Coef<S>{st.v[k], st.q[k]});
  }
};

/// Fills `store` for `ranges` ranges of segments, in order: store's coefs are resized to its
/// capacity (the caller's reservation) and shared out in proportion to `weights` (the ranges'
/// segment counts); range(r) is then written by one thread each; merge() puts the step
/// records in order and moves the spilled coefficients in. The slots a range leaves unused
/// stay as gaps (the records address their coefficients by offset).
template <class S>
class SharedStepStore {
 public:
  SharedStepStore(StepStore<S>& store, std::span<const std::size_t> weights)
      : store_(store), ranges_(weights.size()) {
    store_.steps.clear();
    store_.coefs.resize(store_.coefs.capacity());
    std::size_t total = 0;
    for (const std::size_t w : weights)
      total += w;
    std::size_t used = 0, begin = 0;
    for (std::size_t r = 0; r < ranges_.size(); ++r) {
      used += weights[r];
      const std::size_t end = total > 0 ? store_.coefs.size() * used / total : 0;
      ranges_[r].slots = store_.coefs.data();
      ranges_[r].next = static_cast<std::uint32_t>(begin);
      ranges_[r].end = static_cast<std::uint32_t>(end);
      begin = end;
    }
  }
  StepRange<S>& range(std::size_t r) noexcept { return ranges_[r]; }

  void merge() {
    store_.coefs.resize(ranges_.empty() ? 0 : ranges_.back().next);
    for (StepRange<S>& r : ranges_) {
      const auto base = static_cast<std::uint32_t>(store_.coefs.size());
      store_.coefs.insert(store_.coefs.end(), r.spill.begin(), r.spill.end());
      for (std::size_t i = 0; i < r.steps.size(); ++i) {
        StepRecord<S> rec = r.steps[i];
        if (!r.spill.empty() && i >= r.first_spilled) rec.offset += base;
        store_.steps.push_back(rec);
      }
    }
  }

 private:
  StepStore<S>& store_;
  std::vector<StepRange<S>> ranges_;
};

/// The solution at a point of a step.
template <class S>
struct FlowPoint {
  Vec3<S> V, dV, ddV;
  Quat<S> q;  ///< not normalised
};

/// V, V', V'' and q at s in [0, length] of a step with coefficients c[0..order] (Horner with
/// derivatives).
template <class S>
FlowPoint<S> evaluate_step(const Coef<S>* c, std::size_t order, S s) noexcept {
  std::size_t k = order;
  Vec3<S> b0 = c[k].v, b1{}, b2{};
  Quat<S> q = c[k].q;
  while (k-- > 0) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + c[k].v;
    q.w = q.w * s + c[k].q.w;
    q.x = q.x * s + c[k].q.x;
    q.y = q.y * s + c[k].q.y;
    q.z = q.z * s + c[k].q.z;
  }
  return FlowPoint<S>{b0, b1, S(2) * b2, q};
}

template <class S>
FlowPoint<S> evaluate_step(const TaylorStep<S>& st, S s) noexcept {
  const auto p = static_cast<std::size_t>(st.order);
  Vec3<S> b0 = st.v[p], b1{}, b2{};
  Quat<S> q = st.q[p];
  for (std::size_t k = p; k-- > 0;) {
    b2 = b2 * s + b1;
    b1 = b1 * s + b0;
    b0 = b0 * s + st.v[k];
    q.w = q.w * s + st.q[k].w;
    q.x = q.x * s + st.q[k].x;
    q.y = q.y * s + st.q[k].y;
    q.z = q.z * s + st.q[k].z;
  }
  return FlowPoint<S>{b0, b1, S(2) * b2, q};
}

/// int_0^length |V'(s)|^2 ds over a step with coefficients c[0..p], in O(p): along a solution
/// of eq. (2), V'' = V' x V + C with C constant, d|V'|^2/ds = 2 <V', V''> = 2 <C, V'>, so
/// |V'(s)|^2 = |V'(0)|^2 + 2 <C, V(s) - V(0)>. With V = sum v_k s^k and C = 2 v_2 - v_1 x v_0
/// (eq. 2 at s = 0) the integral is L |v_1|^2 + 2 <C, sum_{k>=1} v_k L^{k+1} / (k+1)>, L the
/// step's length (the O(p^2) double sum of the squared polynomial gives the same to the
/// series' truncation error). The sum is taken by Horner's rule, so that no power of L is
/// formed (L^(p+1) overflows for steps longer than about 1e14 when p = 20, although the terms
/// v_k L^k are of the size of V). A negative result, which rounding can give where V' nearly
/// vanishes, is 0; a NaN stays NaN.
template <class S>
S step_energy(const Coef<S>* c, std::size_t p, S length) noexcept {
  const Vec3<S> C = S(2) * c[2].v - cross(c[1].v, c[0].v);
  Vec3<S> rise = c[p].v / static_cast<S>(p + 1);  // int_0^L (V(s) - V(0)) ds / L^2, by Horner
  for (std::size_t k = p - 1; k >= 1; --k)
    rise = rise * length + c[k].v / static_cast<S>(k + 1);
  const S J = length * squared_norm(c[1].v) + S(2) * length * dot(C, rise * length);
  return J < 0 ? S(0) : J;
}

}  // namespace rcubic::detail
