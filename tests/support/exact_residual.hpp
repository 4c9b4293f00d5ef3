#pragma once
// A spline's exact residual checked in long double: its knot data integrated again by the
// exact pass (shoot at the default, exact accuracy) in double, as the solver did, and in long
// double, whose truncation tolerance and rounding are both far below double's. Used by
// tests/test_spline.cpp ("the reported residual is the true one") and by bench/bench_spline.cpp
// (BM_spline_exact_residual, the hard irregular walks). Any end conditions.

#include <algorithm>
#include <vector>

#include <rcubic/spline.hpp>
#include <rcubic/spline/detail/time_scale.hpp>

namespace rcubic::test {

/// The time axis an exact pass integrates on: the solver's tau (spline/detail/time_scale.hpp,
/// recomputed from the keyframe times: in double it is the solver's own pass) or the
/// keyframes' physical time, from t_0 (an independent integration in another unit).
enum class PassTime { solver, physical };

/// The end condition `c` in scalar T.
template <class T>
BasicEndCondition<T> end_condition_as(const EndCondition& c) {
  BasicEndCondition<T> out;
  out.kind = static_cast<typename BasicEndCondition<T>::Kind>(c.kind);
  out.V = Vec3<T>::cast(c.V);
  return out;
}

/// The exact pass of `s`'s knot data in scalar T, with its end conditions; `hbar` receives the
/// knots' time scales (in the pass's time).
template <class T>
detail::Shot<T> exact_pass(const CubicSpline<>& s, const std::vector<Keyframe>& keys,
                           std::vector<T>& hbar, PassTime time = PassTime::solver) {
  std::vector<T> t;
  std::vector<SO3<T>> R;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    t.push_back(static_cast<T>(keys[i].t));
    R.push_back(SO3<T>::cast(s.keyframe(i)));
  }
  const auto scale = time == PassTime::solver
                         ? detail::TimeScale<T>::of(t.front(), t.back() - t.front(), t.size() - 1)
                         : detail::TimeScale<T>{t.front(), 0};
  if (time == PassTime::solver) {
    for (T& ti : t)
      ti = scale.to_solver(ti);
  }
  auto in_time = [&](const EndCondition& c) {
    BasicEndCondition<T> e = end_condition_as<T>(c);
    if (e.is_clamped()) e.V = scale.to_solver(e.V, 1);
    return e;
  };
  const detail::ShootingProblem<T> pb(t, R, in_time(s.start_condition()),
                                      in_time(s.end_condition()));
  std::vector<detail::KnotData<T>> z(s.segments());
  for (std::size_t k = 0; k < z.size(); ++k) {
    const auto d = s.segment_data(k);
    z[k] = {scale.to_solver(Vec3<T>::cast(d.V0()), 1), scale.to_solver(Vec3<T>::cast(d.dV0()), 2),
            scale.to_solver(Vec3<T>::cast(d.ddV0()), 3)};
  }
  detail::Shot<T> shot;
  detail::shoot<T, detail::NewtonSystem<T>>(pb, z, shot, nullptr);
  hbar = pb.hbar;
  return shot;
}

struct ExactResidualCheck {
  bool integrated = false;  ///< both passes integrated every segment
  double reported = 0;      ///< s.residual()
  double double_pass = 0;   ///< the double exact pass's max residual (= reported)
  double long_double = 0;   ///< the long double pass's: the true residual
  double discrepancy = 0;   ///< largest scaled difference of the segment ends
};

/// The largest difference between the double and the long double exact pass over the scaled
/// quantities the residual compares: the rotation mismatch (radians), V at each segment end
/// times hbar, V' times hbar^2.
inline ExactResidualCheck check_exact_residual(const CubicSpline<>& s,
                                               const std::vector<Keyframe>& keys,
                                               PassTime time = PassTime::solver) {
  using L = long double;
  std::vector<double> hbar;
  std::vector<L> hbar_l;
  const auto d = exact_pass<double>(s, keys, hbar, time);
  const auto l = exact_pass<L>(s, keys, hbar_l, time);
  ExactResidualCheck c;
  c.integrated = d.ok && l.ok;
  c.reported = s.residual();
  c.double_pass = d.max_residual;
  c.long_double = static_cast<double>(l.max_residual);
  if (!c.integrated) return c;
  for (std::size_t k = 0; k < s.segments(); ++k) {
    const L hb = hbar_l[k + 1];
    c.discrepancy =
        std::max({c.discrepancy, static_cast<double>(norm(Vec3<L>::cast(d.rho[k]) - l.rho[k])),
                  static_cast<double>(norm(Vec3<L>::cast(d.ends[k].V) - l.ends[k].V) * hb),
                  static_cast<double>(norm(Vec3<L>::cast(d.ends[k].dV) - l.ends[k].dV) * hb * hb)});
  }
  return c;
}

}  // namespace rcubic::test
