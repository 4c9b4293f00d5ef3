// libFuzzer target: the NearlyGeodesic constructor (Theorems 2-4) and every evaluation on
// arbitrary doubles, finite and non-finite: t0, V, V', V'', D and the evaluation times.
//
// Properties (docs/approximants.md, "Degenerate cases"; include/rcubic/approx.hpp):
//  - construction succeeds or throws rcubic::invalid_argument (non-finite data or D) or
//    rcubic::degenerate_input (d = 0 or too small);
//  - V1, V2, V1_jet, V2_jet, Y1_jet, Y2_jet return only finite values or throw
//    invalid_argument; phi, x, x_angular_velocity and error_estimate return only finite values
//    or throw invalid_argument, degenerate_input or undefined_frame;
//  - x(t) is a rotation (||R^T R - I||_F <= 1e-12); try_x(t) is std::nullopt exactly when x(t)
//    throws, and otherwise the same rotation to the bit;
//  - x_batch and V2_batch on all the times of one input return rotations / finite vectors,
//    and throw exactly when one of the single evaluations would;
//  - the parameters A0, A1, B, beta, gamma, rho are finite, gamma in [0, 2 pi); gamma throws
//    degenerate_input only when beta = 0, rho also when -2 c2 / (d^2 beta) exceeds double.
// No other exception, no crash, no sanitizer report.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

#include <rcubic/approx.hpp>

#include "fuzz_input.hpp"

namespace {

using rcubic::fuzz::finite;
using rcubic::fuzz::require;
using NG = rcubic::NearlyGeodesic<double>;
using V3 = rcubic::Vec3<double>;

[[noreturn]] void undocumented(const char* what, const std::exception& e) {
  std::fprintf(stderr, "%s threw an undocumented exception: %s\n", what, e.what());
  std::abort();
}

/// For V1..Y2_jet: a finite value or rcubic::invalid_argument.
template <class F, class Check>
void velocity_like(const char* what, F&& f, Check&& check) {
  try {
    check(f());
  } catch (const rcubic::invalid_argument&) {
  } catch (const std::exception& e) {
    undocumented(what, e);
  }
}

/// For phi, x, x_angular_velocity, error_estimate: a finite value or one of the three
/// documented exceptions. Returns whether a value was returned.
template <class F, class Check>
bool attitude_like(const char* what, F&& f, Check&& check) {
  try {
    check(f());
    return true;
  } catch (const rcubic::invalid_argument&) {
  } catch (const rcubic::degenerate_input&) {
  } catch (const rcubic::undefined_frame&) {
  } catch (const std::exception& e) {
    undocumented(what, e);
  }
  return false;
}

template <int N>
void check_jet(const rcubic::Vec3Jet<double, N>& j, const char* what) {
  for (const auto& v : j.d)
    require(finite(v), what);
}

void evaluate(const NG& ng, double v0_norm, double t) {
  velocity_like(
      "V1", [&] { return ng.V1(t); }, [](const V3& v) { require(finite(v), "V1"); });
  velocity_like(
      "V2", [&] { return ng.V2(t); }, [](const V3& v) { require(finite(v), "V2"); });
  velocity_like(
      "V1_jet", [&] { return ng.V1_jet(t); }, [](const auto& j) { check_jet(j, "V1_jet"); });
  velocity_like(
      "V2_jet", [&] { return ng.V2_jet(t); }, [](const auto& j) { check_jet(j, "V2_jet"); });
  velocity_like(
      "Y1_jet", [&] { return ng.Y1_jet(t); }, [](const auto& j) { check_jet(j, "Y1_jet"); });
  velocity_like(
      "Y2_jet", [&] { return ng.Y2_jet(t); }, [](const auto& j) { check_jet(j, "Y2_jet"); });

  attitude_like(
      "phi", [&] { return ng.phi(t); }, [](double p) { require(std::isfinite(p), "phi", p); });
  std::optional<rcubic::SO3<double>> x;
  attitude_like(
      "x", [&] { return ng.x(t); },
      [&](const rcubic::SO3<double>& r) {
        rcubic::fuzz::require_rotation(r.matrix(), 1e-12, "x(t) is not a rotation");
        x = r;
      });
  const auto tx = ng.try_x(t);
  require(tx.has_value() == x.has_value(), "try_x(t) and x(t) disagree about failure", t);
  if (tx) require(tx->matrix().m == x->matrix().m, "try_x(t) != x(t)", t);
  attitude_like(
      "x_angular_velocity", [&] { return ng.x_angular_velocity(t); },
      [](const V3& w) { require(finite(w), "x_angular_velocity"); });

  // error_estimate costs about 5 (1 + |t - t0| max(d, |V(t0)|)) evaluations: bounded here so
  // that one input stays fast. Its velocity part is Y2_jet, fuzzed above for every t; velocity2
  // and attitude share its quadrature.
  const double span = std::abs(t - ng.t0()) * std::max(ng.d(), v0_norm);
  if (std::isfinite(t) && span <= 64) {
    attitude_like(
        "error_estimate", [&] { return ng.error_estimate(t); },
        [](const rcubic::ApproximationError<double>& e) {
          require(std::isfinite(e.velocity) && e.velocity >= 0, "error_estimate velocity",
                  e.velocity);
          require(std::isfinite(e.attitude) && e.attitude >= 0, "error_estimate attitude",
                  e.attitude);
          require(std::isfinite(e.velocity2) && e.velocity2 >= 0, "error_estimate velocity2",
                  e.velocity2);
        });
  }
}

void check_parameters(const NG& ng) {
  require(finite(ng.A0()) && finite(ng.A1()) && finite(ng.B()), "A0, A1, B");
  require(std::isfinite(ng.beta()) && ng.beta() >= 0, "beta", ng.beta());
  require(std::isfinite(ng.d()) && ng.d() > 0, "d", ng.d());
  try {
    const double g = ng.gamma();
    require(g >= 0 && g < 2 * 3.1415926535897932, "gamma not in [0, 2 pi)", g);
  } catch (const rcubic::degenerate_input&) {
    require(!(ng.beta() > 0), "gamma threw degenerate_input with beta > 0", ng.beta());
  } catch (const std::exception& e) {
    undocumented("gamma", e);
  }
  try {
    const double r = ng.rho();
    require(std::isfinite(r), "rho", r);
  } catch (const rcubic::degenerate_input&) {
    // Documented for beta = 0, and for rho = -2 c2 / (d^2 beta) beyond the range of double
    // (judged in long double, with a factor 2 of margin for the rounding of the double form).
    const long double exact = 2.0L * std::abs(static_cast<long double>(ng.c2())) /
                              (static_cast<long double>(ng.d()) * ng.d() * ng.beta());
    require(!(ng.beta() > 0) || exact > std::numeric_limits<double>::max() / 2.0L,
            "rho threw degenerate_input with a representable rho", ng.beta());
  } catch (const std::exception& e) {
    undocumented("rho", e);
  }
}

/// x_batch and V2_batch (main's vectorised kernels, approx/detail/batch_impl.hpp) on all the
/// times at once: rotations and finite vectors, or the documented exceptions of x and V2; a batch
/// succeeds exactly when every single evaluation does.
void check_batch(const NG& ng, const std::vector<double>& times) {
  bool all_x = true, all_v = true;
  for (double t : times) {
    all_x = all_x && ng.try_x(t).has_value();
    try {
      (void)ng.V2(t);
    } catch (const rcubic::invalid_argument&) {
      all_v = false;
    }
  }
  std::vector<rcubic::SO3<double>> xs(times.size());
  const bool x_ok = attitude_like(
      "x_batch",
      [&] {
        ng.x_batch(times, xs);
        return 0;
      },
      [](int) {});
  require(x_ok == all_x, "x_batch and x disagree about failure");
  if (x_ok) {
    for (const auto& r : xs)
      rcubic::fuzz::require_rotation(r.matrix(), 1e-12, "x_batch is not a rotation");
  }
  std::vector<V3> vs(times.size());
  bool v_ok = false;
  velocity_like(
      "V2_batch",
      [&] {
        ng.V2_batch(times, vs);
        return 0;
      },
      [&](int) { v_ok = true; });
  require(v_ok == all_v, "V2_batch and V2 disagree about failure");
  if (v_ok) {
    for (const auto& v : vs)
      require(finite(v), "V2_batch");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rcubic::fuzz::ByteReader in(data, size);
  const std::uint8_t mode = in.byte();
  const double t0 = in.any_double();
  const V3 V = in.any_vec3(), dV = in.any_vec3(), ddV = in.any_vec3();
  const V3 D = (mode & 1) != 0 ? in.any_vec3() : V;
  const auto x0 = rcubic::SO3<double>::exp(V3{in.finite_double(), in.finite_double(), 0.5});

  std::optional<NG> ng;
  try {
    const rcubic::LieQuadratic<double> lq(t0, V, dV, ddV);
    ng.emplace((mode & 1) != 0 ? NG(lq, x0, D) : NG(lq, x0));
  } catch (const rcubic::invalid_argument&) {
    return 0;
  } catch (const rcubic::degenerate_input&) {
    return 0;
  } catch (const std::exception& e) {
    undocumented("NearlyGeodesic constructor", e);
  }
  check_parameters(*ng);
  evaluate(*ng, rcubic::norm(V), t0);
  std::vector<double> times{t0};
  for (int i = 0; i < 8 && in.remaining() > 0; ++i) {
    // Half the times are offsets from t0 (the regime that matters), half arbitrary.
    const std::uint8_t how = in.byte();
    const double v = in.any_double();
    times.push_back((how & 1) != 0 ? t0 + v : v);
    evaluate(*ng, rcubic::norm(V), times.back());
  }
  check_batch(*ng, times);
  return 0;
}
