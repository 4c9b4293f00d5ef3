#pragma once
// Two splines compared bit for bit: their knot data, end conditions, options, J, residual and
// the samples (x, V, V', V'', V''') at every knot and at 7 points inside every interval
// (through the batch evaluation, which is bitwise the single one: test_spline_batch). ==
// on floating-point numbers: the same value, bit for bit up to the sign of zero.

#include <cstddef>
#include <string>
#include <vector>

#include <rcubic/spline.hpp>

namespace rcubic::test {

template <class S>
bool same_bits(const Vec3<S>& a, const Vec3<S>& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

template <class S>
bool same_bits(const SO3<S>& a, const SO3<S>& b) {
  return a.matrix().m == b.matrix().m;
}

template <class S>
bool same_bits(const CubicState<S>& a, const CubicState<S>& b) {
  return a.t == b.t && same_bits(a.x, b.x) && same_bits(a.V, b.V) && same_bits(a.dV, b.dV) &&
         same_bits(a.ddV, b.ddV) && same_bits(a.dddV, b.dddV);
}

template <class S>
bool same_bits(const BasicEndCondition<S>& a, const BasicEndCondition<S>& b) {
  return a.kind == b.kind && same_bits(a.V, b.V);
}

/// Every knot, and 7 points inside every interval.
template <class S>
std::vector<S> probe_times(const CubicSpline<S>& s) {
  const auto t = s.times();
  std::vector<S> out;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    for (int k = 0; k < 8; ++k)
      out.push_back(t[i] + (t[i + 1] - t[i]) * S(k) / S(8));
  }
  out.push_back(t.back());
  return out;
}

/// "" if the two splines are the same bit for bit, else what differs first.
template <class S>
std::string spline_difference(const CubicSpline<S>& a, const CubicSpline<S>& b) {
  const BasicSplineKnotData<S> da = a.knot_data(), db = b.knot_data();
  if (da.times != db.times) return "knot times";
  if (da.rotations.size() != db.rotations.size()) return "number of keyframes";
  for (std::size_t i = 0; i < da.rotations.size(); ++i) {
    if (!same_bits(da.rotations[i], db.rotations[i])) return "keyframe " + std::to_string(i);
  }
  if (da.V.size() != db.V.size()) return "number of segments";
  for (std::size_t i = 0; i < da.V.size(); ++i) {
    if (!same_bits(da.V[i], db.V[i]) || !same_bits(da.dV[i], db.dV[i]) ||
        !same_bits(da.ddV[i], db.ddV[i]))
      return "knot data of segment " + std::to_string(i);
  }
  if (!same_bits(da.start, db.start) || !same_bits(da.end, db.end)) return "end conditions";
  if (da.options.residual_tolerance != db.options.residual_tolerance ||
      da.options.max_iterations != db.options.max_iterations ||
      da.options.threads != db.options.threads)
    return "options";
  if (!(a.energy() == b.energy())) return "energy";
  if (!(a.residual() == b.residual())) return "residual";
  const std::vector<S> t = probe_times(a);
  std::vector<CubicState<S>> sa(t.size()), sb(t.size());
  a.evaluate(t, sa);
  b.evaluate(t, sb);
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!same_bits(sa[k], sb[k])) return "sample " + std::to_string(k);
  }
  return "";
}

}  // namespace rcubic::test
