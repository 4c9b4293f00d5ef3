#pragma once
// Checks that hold for the samples of ANY solver (anything that models rcubic::EvaluatedCubic):
// the invariants of a Lie quadratic (eqs. 2 and 3, |V''|^2, <V, C> - |V'|^2 / 2), x on SO(3),
// and the distance between two solvers' samples at the same times.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <rcubic/cubic_state.hpp>
#include <rcubic/lie_quadratic.hpp>
#include <rcubic/so3.hpp>
#include <stdexcept>

namespace rcubic::test {

template <class S>
struct InvariantErrors {
  S C = 0;               ///< max |V'' - V' x V - C| / |C| (eq. 2: C is constant)
  S third = 0;           ///< max |V''' - V'' x V| / |V'''(t0)|, eq. (3)
  S c = 0;               ///< max | |V''|^2 - c | / c
  S energy = 0;          ///< max |<V, C> - |V'|^2/2 - e0| / |e0|
  S orthonormality = 0;  ///< max ||x^T x - I||_F
};

/// The invariants of the cubic with initial data `lq` on every sample of `samples` (a range of
/// EvaluatedCubic). Each is relative to its value at t0, which must not vanish.
template <class Range>
auto invariant_errors(const LieQuadratic<typename Range::value_type::Scalar>& lq,
                      const Range& samples) {
  using Sample = typename Range::value_type;
  static_assert(EvaluatedCubic<Sample>);
  using S = typename Sample::Scalar;
  const Vec3<S> C0 = lq.C();
  const S c0 = lq.c(), e0 = lq.energy_invariant(), third0 = norm(lq.dddV0());
  if (!(norm(C0) > S(0) && c0 > S(0) && e0 != S(0) && third0 > S(0))) {
    throw std::invalid_argument("invariant_errors: an invariant vanishes at t0");
  }
  InvariantErrors<S> w;
  for (const Sample& s : samples) {
    w.C = std::max(w.C, norm(s.ddV - cross(s.dV, s.V) - C0) / norm(C0));
    w.third = std::max(w.third, norm(s.dddV - cross(s.ddV, s.V)) / third0);
    w.c = std::max(w.c, std::abs(squared_norm(s.ddV) - c0) / c0);
    w.energy = std::max(
        w.energy, std::abs(LieQuadratic<S>::energy_invariant(s.V, s.dV, C0) - e0) / std::abs(e0));
    w.orthonormality = std::max(w.orthonormality, SO3<S>::orthonormality_error(s.x.matrix()));
  }
  return w;
}

template <class S>
struct StateDistance {
  S x = 0;     ///< max ||x_a - x_b||_F
  S V = 0;     ///< max |V_a - V_b|
  S dV = 0;    ///< max |V'_a - V'_b|
  S ddV = 0;   ///< max |V''_a - V''_b|
  S dddV = 0;  ///< max |V'''_a - V'''_b|
};

/// The largest differences between two solvers' samples at the same times (a and b are ranges
/// of EvaluatedCubic of the same length, with equal t).
template <class RangeA, class RangeB>
auto max_distance(const RangeA& a, const RangeB& b) {
  using S = typename RangeA::value_type::Scalar;
  static_assert(EvaluatedCubic<typename RangeA::value_type>);
  static_assert(EvaluatedCubic<typename RangeB::value_type>);
  if (a.size() != b.size()) throw std::invalid_argument("max_distance: different sample counts");
  StateDistance<S> d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (static_cast<S>(a[i].t) != static_cast<S>(b[i].t)) {
      throw std::invalid_argument("max_distance: samples at different times");
    }
    d.x = std::max(d.x, frobenius_norm(a[i].x.matrix() - b[i].x.matrix()));
    d.V = std::max(d.V, norm(a[i].V - b[i].V));
    d.dV = std::max(d.dV, norm(a[i].dV - b[i].dV));
    d.ddV = std::max(d.ddV, norm(a[i].ddV - b[i].ddV));
    d.dddV = std::max(d.dddV, norm(a[i].dddV - b[i].dddV));
  }
  return d;
}

}  // namespace rcubic::test
