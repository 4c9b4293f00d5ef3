#pragma once
/// @file sampling.hpp
/// Batch and uniform sampling through a spline's public batch `evaluate(t, out)`, and
/// sign-continuous quaternion streams.
///
/// The batch member walks the dense output's steps for non-decreasing times, so the uniform
/// and fixed-rate samplers (whose times are sorted) cost O(1) a point: the step polynomials,
/// and no binary search. A spline type without a batch member is sampled one `evaluate(t)` at
/// a time. Times within a few ulps outside [t_0, t_n] are clamped to the end as by
/// `CubicSpline::evaluate`; `sample` continues the end cubics beyond on request.

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "../error.hpp"
#include "../spline.hpp"
#include "../spline/extrapolation.hpp"

namespace rcubic {

/// out[k] = spline.evaluate(t[k], extrapolation). Any order of t; non-decreasing t costs O(1)
/// a point. With Extrapolation::continue_cubic a time outside [t_0, t_n] is evaluated on the
/// end cubic continued (spline/extrapolation.hpp); a spline type whose evaluate takes no
/// Extrapolation accepts only Extrapolation::none.
/// @throws rcubic::invalid_argument if the sizes differ, and what evaluate throws (a time
///         outside [t_0, t_n] without continue_cubic). Through the batch member, nothing is
///         written then; a spline type without one has `out` written up to the failing time.
template <AttitudeSpline Spline, class Sample>
void sample(const Spline& spline, std::span<const spline_scalar_t<Spline>> t, std::span<Sample> out,
            Extrapolation extrapolation = Extrapolation::none) {
  if (t.size() != out.size()) {
    throw invalid_argument("sample: " + std::to_string(t.size()) + " times but room for " +
                           std::to_string(out.size()) + " samples");
  }
  if constexpr (requires { spline.evaluate(t, out, extrapolation); }) {
    spline.evaluate(t, out, extrapolation);
  } else if constexpr (requires { spline.evaluate(t[0], extrapolation); }) {
    for (std::size_t k = 0; k < t.size(); ++k)
      out[k] = spline.evaluate(t[k], extrapolation);
  } else {
    if (extrapolation != Extrapolation::none) {
      throw invalid_argument("sample: this spline type has no extrapolation");
    }
    if constexpr (requires { spline.evaluate(t, out); }) {
      spline.evaluate(t, out);
    } else {
      for (std::size_t k = 0; k < t.size(); ++k)
        out[k] = spline.evaluate(t[k]);
    }
  }
}

/// `count` >= 2 times spread evenly over [t_0, t_n], both ends included (the last is t_n
/// exactly).
template <AttitudeSpline Spline>
std::vector<spline_scalar_t<Spline>> uniform_times(const Spline& spline, std::size_t count) {
  using S = spline_scalar_t<Spline>;
  if (count < 2) {
    throw invalid_argument("uniform_times: need a count >= 2, got " + std::to_string(count));
  }
  const auto knots = spline.times();
  const S a = knots.front(), b = knots.back();
  std::vector<S> t(count);
  for (std::size_t k = 0; k + 1 < count; ++k)
    t[k] = std::min(b, a + (b - a) * static_cast<S>(k) / static_cast<S>(count - 1));
  t.back() = b;
  return t;
}

/// Times t_0 + k / rate, k = 0, 1, ..., and t_n last, so that the samples reach the end: t_n
/// is the last grid time where it is on the grid (to 1e-9 of a period), and is appended after
/// the last grid time below it otherwise (the last interval is then shorter). rate in samples
/// per time unit, finite and > 0.
template <AttitudeSpline Spline>
std::vector<spline_scalar_t<Spline>> times_at_rate(const Spline& spline,
                                                   spline_scalar_t<Spline> rate) {
  using S = spline_scalar_t<Spline>;
  if (!(std::isfinite(rate) && rate > 0)) {
    throw invalid_argument("times_at_rate: " +
                           detail::describe("rate (must be finite and > 0)", rate));
  }
  const auto knots = spline.times();
  const S a = knots.front(), b = knots.back();
  const S periods = (b - a) * rate;
  if (!(periods < S(1e9))) {
    throw invalid_argument("times_at_rate: more than 1e9 samples at this rate");
  }
  const auto last = static_cast<std::size_t>(std::floor(periods + S(1e-9)));
  std::vector<S> t(last + 1);
  for (std::size_t k = 0; k <= last; ++k)
    t[k] = std::min(b, a + static_cast<S>(k) / rate);
  if (std::abs(periods - static_cast<S>(last)) <= S(1e-9)) {
    t.back() = b;  // on the grid: exactly t_n, not a rounding away from it
  } else {
    t.push_back(b);
  }
  return t;
}

/// The spline at `count` evenly spread times (uniform_times).
template <AttitudeSpline Spline>
auto sample_uniform(const Spline& spline, std::size_t count) {
  const auto t = uniform_times(spline, count);
  std::vector<decltype(spline.evaluate(t[0]))> out(t.size());
  sample(spline, std::span(t), std::span(out));
  return out;
}

/// The spline at t_0 + k / rate and at t_n (times_at_rate).
template <AttitudeSpline Spline>
auto sample_at_rate(const Spline& spline, spline_scalar_t<Spline> rate) {
  const auto t = times_at_rate(spline, rate);
  std::vector<decltype(spline.evaluate(t[0]))> out(t.size());
  sample(spline, std::span(t), std::span(out));
  return out;
}

/// Flips q[k] to -q[k] wherever <q[k], q[k-1]> < 0 (after the earlier flips), so that the
/// stream has no sign jumps: q and -q are the same rotation, and SO3::quaternion() returns
/// w >= 0, which jumps when w crosses 0. q[0] is kept. Any quaternion layout (the dot product
/// does not depend on the component order), any scalar type S.
template <class S>
void make_sign_continuous(std::span<std::array<S, 4>> q) noexcept {
  for (std::size_t k = 1; k < q.size(); ++k) {
    const auto& p = q[k - 1];
    auto& c = q[k];
    if (p[0] * c[0] + p[1] * c[1] + p[2] * c[2] + p[3] * c[3] < 0) {
      for (auto& v : c)
        v = -v;
    }
  }
}

/// The scalar-first quaternions (w, x, y, z) of samples with member x (an SO3<S>), made
/// sign-continuous.
template <class Sample>
auto quaternion_stream(std::span<const Sample> samples)
    -> std::vector<decltype(samples[0].x.quaternion())> {
  std::vector<decltype(samples[0].x.quaternion())> q;
  q.reserve(samples.size());
  for (const auto& s : samples)
    q.push_back(s.x.quaternion());
  make_sign_continuous(std::span(q));
  return q;
}

}  // namespace rcubic
