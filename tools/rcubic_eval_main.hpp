#pragma once
// The logic of rcubic-eval (tools/rcubic_eval.cpp), in a header so that the fuzzer
// tests/fuzz/fuzz_rcubic_eval.cpp runs exactly the code the tool runs. run() builds the whole
// output in memory and returns it; main() prints it, or the one-line error (exit status 2).
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include <rcubic/approx.hpp>
#include <rcubic/integrators/cvode.hpp>
#include <rcubic/integrators/geometric.hpp>

#include "cli_args.hpp"

namespace rcubic::eval_tool {

/// Work bounds. The defaults are the tool's (and the library's) own; the fuzzer lowers them so
/// that one input cannot take seconds. Exceeding one is reported like any other bad input.
struct Limits {
  std::size_t max_times = rcubic::cli::kMaxTimes;  ///< output times
  long max_geometric_steps =
      GeometricFixedOptions<double>{}.max_steps_between_outputs;    ///< per interval
  long max_cvode_steps = CvodeOptions{}.max_steps_between_outputs;  ///< per output time
};

inline constexpr const char* kUsage =
    "usage: rcubic-eval --method numeric|approx|geometric --V a,b,c --dV a,b,c --ddV a,b,c\n"
    "                   [--t0 T] [--x0 r11,r12,r13,r21,r22,r23,r31,r32,r33] --times LIST\n"
    "                   [--rtol R] [--atol A]          (numeric)\n"
    "                   [--order 1|2] [--D a,b,c] [--error-estimate]  (approx)\n"
    "                   [--steps N]                    (geometric)\n"
    "       rcubic-eval --help | --version\n"
    "\n"
    "Evaluates the Riemannian cubic x(t) in SO(3) with x(t0) = x0 whose body angular velocity\n"
    "V (x' = x hat(V)) has V(t0), V'(t0), V''(t0) as given, and prints CSV with the columns\n"
    "t,V1,V2,V3,dV1,dV2,dV3,ddV1,ddV2,ddV3,x11,x12,x13,x21,x22,x23,x31,x32,x33 (x row-major),\n"
    "one row per time, 17 significant digits.\n"
    "\n"
    "  --method numeric   SUNDIALS CVODE (Adams) on V''' = V'' x V and x' = x hat(V)\n"
    "  --method approx    closed forms of Noakes' Theorems 2-4: V = V^order (Theorem 2 or 3)\n"
    "                     with its derivatives, x = x^ (Theorem 4); accurate near t0 for a\n"
    "                     nearly geodesic cubic (|V'|, |V''| small against |D|)\n"
    "  --order 1|2        approximant order for --method approx (default 2)\n"
    "  --D a,b,c          the nearby constant Lie quadratic (default V(t0)); |D| > 0\n"
    "  --error-estimate   approx: append the columns eV,ex, the error indicators of V and x\n"
    "                     at each time (|V - V^order| and ||x - x^||_F estimated from the\n"
    "                     next term of the expansion and the linearised attitude error)\n"
    "  --method geometric Runge-Kutta-Munthe-Kaas of order 4 on V''' = V'' x V and\n"
    "                     x' = x hat(V), fixed steps; x stays on SO(3) to rounding (error\n"
    "                     ~1e-10 on the paper's Examples 9 and 10 at the default N)\n"
    "  --steps N          geometric: steps per unit time, a positive integer (default 100;\n"
    "                     each interval between output times gets ceil(N length) equal steps)\n"
    "  --t0 T             initial time (default 0)\n"
    "  --x0 ...           initial rotation, row-major (default identity); must be orthonormal\n"
    "                     with determinant +1 to 1e-6\n"
    "  --times LIST       t1,t2,... strictly increasing, or start:step:stop; all >= t0\n"
    "  --rtol R, --atol A CVODE tolerances (defaults 1e-10 and 1e-14), > 0\n"
    "\n"
    "Exit status: 0 on success, 2 on bad input or solver failure (one line on stderr).\n";

inline rcubic::Vec3<double> vec3(const std::vector<double>& v) {
  return rcubic::Vec3<double>{v[0], v[1], v[2]};
}

inline const std::string& required(const std::map<std::string, std::string>& opts,
                                   const std::string& k) {
  const auto it = opts.find(k);
  if (it == opts.end()) throw rcubic::cli::usage_error("missing required option " + k);
  return it->second;
}

inline void append_row(std::string& out, double t, const rcubic::Vec3<double>& V,
                       const rcubic::Vec3<double>& dV, const rcubic::Vec3<double>& ddV,
                       const rcubic::Mat3<double>& x) {
  char buf[32];
  auto put = [&](double v, bool first) {
    if (!first) out += ',';
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += buf;
  };
  put(t, true);
  for (const auto* v : {&V, &dV, &ddV}) {
    for (std::size_t i = 0; i < 3; ++i)
      put((*v)[i], false);
  }
  for (double xi : x.m)
    put(xi, false);
  out += '\n';
}

/// ",v1,v2,...\n" in the row format (17 significant digits).
inline void append_values(std::string& out, std::initializer_list<double> values) {
  char buf[32];
  for (double v : values) {
    std::snprintf(buf, sizeof buf, ",%.17g", v);
    out += buf;
  }
  out += '\n';
}

inline rcubic::CvodeOptions cvode_options(const std::map<std::string, std::string>& opts,
                                          long max_steps) {
  rcubic::CvodeOptions copts;
  copts.max_steps_between_outputs = max_steps;
  if (opts.count("--rtol") != 0) {
    copts.rtol = rcubic::cli::parse_number(opts.at("--rtol"), "--rtol");
  }
  if (opts.count("--atol") != 0) {
    copts.atol = rcubic::cli::parse_number(opts.at("--atol"), "--atol");
  }
  if (!(copts.rtol > 0)) throw rcubic::cli::usage_error("--rtol must be > 0");
  if (!(copts.atol > 0)) throw rcubic::cli::usage_error("--atol must be > 0");
  return copts;
}

inline int approx_order(const std::map<std::string, std::string>& opts) {
  const auto it = opts.find("--order");
  if (it == opts.end()) return 2;
  if (it->second != "1" && it->second != "2") {
    throw rcubic::cli::usage_error("--order must be 1 or 2, got '" + it->second + "'");
  }
  return it->second == "1" ? 1 : 2;
}

/// --steps: a positive integer in decimal digits (no sign, no exponent, no fraction).
inline long parse_steps(const std::string& text) {
  long n = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || n <= 0) {
    throw rcubic::cli::usage_error("--steps: expected a positive integer, got '" + text + "'");
  }
  return n;
}

/// The whole tool: parses argv, evaluates, and on success returns 0 with the complete output
/// (the CSV table, or the usage for --help) in `out`. Writes nothing itself.
/// @throws rcubic::cli::usage_error for bad arguments, a type derived from rcubic::error for
///         bad data or a solver failure (main() prints either as one line, exit status 2).
inline int run(int argc, const char* const* argv, std::string& out, const Limits& limits = {}) {
  out.clear();
  // --error-estimate is the one flag besides --help: taken out before the "--name value" parser.
  std::vector<const char*> args;
  bool error_estimate = false;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string(argv[i]) == "--error-estimate") {
      if (error_estimate) throw rcubic::cli::usage_error("option --error-estimate given twice");
      error_estimate = true;
      continue;
    }
    args.push_back(argv[i]);
  }
  const auto opts =
      rcubic::cli::parse_options(static_cast<int>(args.size()), args.data(),
                                 {"--method", "--V", "--dV", "--ddV", "--t0", "--x0", "--times",
                                  "--rtol", "--atol", "--order", "--D", "--steps"});
  if (opts.count("--help") != 0) {
    out = kUsage;
    return 0;
  }
  const std::string& method = required(opts, "--method");
  if (method != "numeric" && method != "approx" && method != "geometric") {
    throw rcubic::cli::usage_error("unknown --method '" + method + "'");
  }
  const auto only_for = [&](const char* option, const char* m) {
    if (opts.count(option) != 0 && method != m) {
      throw rcubic::cli::usage_error(std::string(option) + " is only valid with --method " + m);
    }
  };
  only_for("--rtol", "numeric");
  only_for("--atol", "numeric");
  only_for("--order", "approx");
  only_for("--D", "approx");
  only_for("--steps", "geometric");
  if (error_estimate && method != "approx") {
    throw rcubic::cli::usage_error("--error-estimate is only valid with --method approx");
  }

  const auto V = vec3(rcubic::cli::parse_list(required(opts, "--V"), "--V", 3));
  const auto dV = vec3(rcubic::cli::parse_list(required(opts, "--dV"), "--dV", 3));
  const auto ddV = vec3(rcubic::cli::parse_list(required(opts, "--ddV"), "--ddV", 3));
  const double t0 = opts.count("--t0") ? rcubic::cli::parse_number(opts.at("--t0"), "--t0") : 0.0;
  rcubic::SO3<double> x0;
  if (opts.count("--x0") != 0) {
    const auto x = rcubic::cli::parse_list(opts.at("--x0"), "--x0", 9);
    rcubic::Mat3<double> m;
    for (std::size_t i = 0; i < 9; ++i)
      m.m[i] = x[i];
    x0 = rcubic::SO3<double>::from_matrix(m);
  }
  const auto times = rcubic::cli::parse_times(required(opts, "--times"));
  if (times.size() > limits.max_times) {
    throw rcubic::cli::usage_error("--times: more than " + std::to_string(limits.max_times) +
                                   " output times");
  }
  if (times.front() < t0) {
    throw rcubic::cli::usage_error("--times: first time is before t0");
  }
  const rcubic::LieQuadratic<double> lq(t0, V, dV, ddV);

  out = "t,V1,V2,V3,dV1,dV2,dV3,ddV1,ddV2,ddV3,x11,x12,x13,x21,x22,x23,x31,x32,x33";
  out += error_estimate ? ",eV,ex\n" : "\n";
  out.reserve(out.size() + times.size() * (error_estimate ? 21 : 19) * 25);
  if (method == "numeric") {
    const auto sol =
        rcubic::solve_cvode(lq, x0, times, cvode_options(opts, limits.max_cvode_steps));
    for (const auto& s : sol.samples)
      append_row(out, s.t, s.V, s.dV, s.ddV, s.x.matrix());
  } else if (method == "geometric") {
    rcubic::GeometricFixedOptions<double> options;
    options.max_steps_between_outputs = limits.max_geometric_steps;
    if (opts.count("--steps") != 0) {
      options.steps_per_unit = static_cast<double>(parse_steps(opts.at("--steps")));
    }
    for (const auto& s : rcubic::solve_geometric_fixed(lq, x0, times, options).samples)
      append_row(out, s.t, s.V, s.dV, s.ddV, s.x.matrix());
  } else {
    const int order = approx_order(opts);
    const rcubic::Vec3<double> D =
        opts.count("--D") != 0 ? vec3(rcubic::cli::parse_list(opts.at("--D"), "--D", 3)) : V;
    const rcubic::NearlyGeodesic<double> approx(lq, x0, D);
    for (double t : times) {
      const auto v = order == 1 ? approx.V1_jet(t) : approx.V2_jet(t);
      append_row(out, t, v[0], v[1], v[2], approx.x(t).matrix());
      if (error_estimate) {
        // eV estimates the error of the printed V (V^1: |Y2|/2, V^2: |Y3|/6), ex that of x^.
        const auto e = approx.error_estimate(t);
        out.pop_back();  // the row's newline
        append_values(out, {order == 1 ? e.velocity : e.velocity2, e.attitude});
      }
    }
  }
  return 0;
}

}  // namespace rcubic::eval_tool
