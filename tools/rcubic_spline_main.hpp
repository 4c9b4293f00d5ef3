#pragma once
// The logic of rcubic-spline (tools/rcubic_spline.cpp), in a header so that the fuzzer
// tests/fuzz/fuzz_rcubic_spline.cpp runs exactly the code the tool runs. run() takes the
// arguments, the stream that "--keys -" reads, and the streams for stdout and stderr, and
// returns the exit status: 0 with the table on `out` and one summary line on `err`, or 2 with
// one line "rcubic-spline: ..." on `err` and nothing on `out` (the table is built in memory and
// written only when complete; a --knots-out file is written just before it, and removed if it
// cannot be written completely). Without arguments: the synopsis on `err` and status 2. Exceptions
// other than rcubic::cli::usage_error and rcubic::error propagate (main() still reports them with
// exit status 2; the fuzzer treats them as failures).
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <istream>
#include <map>
#include <optional>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/planning/extrema.hpp>
#include <rcubic/planning/knot_times.hpp>
#include <rcubic/planning/retiming.hpp>
#include <rcubic/planning/world_rates.hpp>
#include <rcubic/pose.hpp>
#include <rcubic/spline.hpp>

#include "cli_args.hpp"
#include "keys_csv.hpp"

namespace rcubic::spline_tool {

/// Work bounds. The defaults are the tool's (and the library's) own; the fuzzer lowers them so
/// that one input cannot take seconds. Exceeding one is reported like any other bad input.
struct Limits {
  std::size_t max_times = rcubic::cli::kMaxTimes;                      ///< output times
  int max_newton_iterations = SplineOptions{}.max_iterations;          ///< of every spline solve
  bool globalise = SplineOptions{}.globalise;                          ///< of every spline solve
  int max_retime_iterations = RetimeOptions{}.max_iterations;          ///< of --retime segments
  int max_time_iterations = TimeOptimisationOptions{}.max_iterations;  ///< of --optimise-times
};

using rcubic::cli::usage_error;

inline constexpr const char* kSynopsis =
    "usage: rcubic-spline --keys FILE\n"
    "                     --bc natural|clamped|natural-clamped|clamped-natural|periodic\n"
    "                     [--w0 a,b,c] [--w1 a,b,c] (--samples N | --times LIST) [--tol R]\n"
    "                     [--normalise] [--optimise-times] [--max-rate W] [--max-accel A]\n"
    "                     [--retime uniform|segments] [--frame body|world] [--knots-out FILE]\n"
    "                     [--v0 a,b,c] [--v1 a,b,c] [--max-speed S] [--max-linear-accel L]\n"
    "                     [--length-scale RHO]\n"
    "       rcubic-spline --help | --version\n";

inline constexpr const char* kDetails =
    "\n"
    "Fits the C^2 Riemannian cubic spline in SO(3) through the keyframes (critical for\n"
    "J = int |V'|^2 dt, V the body angular velocity, x' = x hat(V)) and prints it as CSV with\n"
    "the columns t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3: the attitude as a scalar-first unit\n"
    "quaternion (signs kept continuous from row to row, the first row with qw >= 0), w = V,\n"
    "a = V', j = V'' (V'' jumps at knots; a knot row gives the segment starting there), one row\n"
    "per time, 17 significant digits.\n"
    "\n"
    "  --keys FILE   CSV with the header t,qw,qx,qy,qz and at least 2 rows; '-' reads stdin.\n"
    "                Times strictly increasing; quaternions of norm 1 to 1e-6 (q and -q are\n"
    "                the same keyframe). Between keys the spline turns by the principal angle\n"
    "                (<= pi) of R_i^T R_{i+1}.\n"
    "  --bc KIND     end conditions at t_0 and t_n: natural (V' = 0) or clamped (V given);\n"
    "                periodic closes a loop (first and last keyframes the same rotation to\n"
    "                1e-6 rad; x, V, V' continuous across the wrap)\n"
    "  --w0 a,b,c    V at t_0, required for a clamped start and only then\n"
    "  --w1 a,b,c    V at t_n, required for a clamped end and only then\n"
    "  --samples N   N >= 2 uniform times over [t_0, t_n], both ends included\n"
    "  --times LIST  t1,t2,... strictly increasing, or start:step:stop; inside [t_0, t_n]\n"
    "                (a time within 4 eps max(|t_0|, |t_n|) of an end is taken as that end)\n"
    "  --tol R       Newton tolerance on the scaled residual (default 1e-10), > 0\n"
    "  --normalise   accept quaternions whose norm is off 1 by more than 1e-6, as q / |q|\n"
    "  --optimise-times  keep t_0 and t_n and move the interior knot times to minimise J\n"
    "                (exact gradient, quasi-Newton in the log intervals; its solves use the\n"
    "                tighter of --tol and 1e-12); not converging is an error\n"
    "  --max-rate W  retime so that |V| <= W everywhere (W > 0, rad per time unit)\n"
    "  --max-accel A retime so that |V'| <= A everywhere (A > 0, rad per time unit^2)\n"
    "  --retime M    how to retime to the limits: uniform (one factor on every interval, one\n"
    "                limit attained) or segments (default: a factor per interval, never\n"
    "                longer than uniform, iterated until every segment is at a limit; not\n"
    "                converging is an error); needs --max-rate or --max-accel. t_0 is kept; a\n"
    "                clamped end velocity is divided by its interval's factor. Runs after\n"
    "                --optimise-times. --samples and --times refer to the new times.\n"
    "  --frame F     body (default): w, a, j are V, V', V''; world: omega = x V,\n"
    "                omega' = x V', omega'' = x (V'' + V x V')\n"
    "  --knots-out FILE  also write the keyframes used (times after optimisation and\n"
    "                retiming) as t,qw,qx,qy,qz, 17 significant digits; --keys reads it back\n"
    "Options are spelt -ise; --normalize and --optimize-times are accepted as aliases.\n"
    "\n"
    "Poses: keys with the header t,qw,qx,qy,qz,px,py,pz give a pose spline: the attitude as\n"
    "above and the position p the Euclidean cubic spline through the same knots (critical for\n"
    "J = int |V'|^2 + |p''|^2 / rho^2 dt). The rows gain px,py,pz,dpx,dpy,dpz,ddpx,ddpy,ddpz\n"
    "(p, p', p'', world frame whatever --frame says), --knots-out writes the positions, and\n"
    "  --v0 a,b,c    p' at t_0 (world frame) for a clamped start; a clamped end takes --w0,\n"
    "  --v1 a,b,c    --v0 or both (resp. --w1, --v1), a part without one is natural there\n"
    "  --max-speed S         retime so that |p'| <= S everywhere (S > 0, length per time unit)\n"
    "  --max-linear-accel L  retime so that |p''| <= L everywhere (one time law for both parts)\n"
    "  --length-scale RHO    rho > 0 in J (default 1): the J of energy= and the J that\n"
    "                        --optimise-times minimises, moving both parts' knots together\n"
    "and the summary line ends with max_speed=<max |p'|> max_linear_accel=<max |p''|>\n"
    "(energy= is then J_att + J_pos / rho^2, rho = 1 unless --length-scale).\n"
    "\n"
    "On success stderr gets one line: energy=<J> iterations=<k> residual=<r> duration=<t_n - t_0>\n"
    "max_rate=<max |V|> max_accel=<max |V'|> opt_iterations=<m> retime_iterations=<s>, the\n"
    "maxima exact over [t_0, t_n] (not sampled), m the --optimise-times iterations and s the\n"
    "--retime segments solves (0 when not asked for).\n"
    "Exit status: 0 on success, 2 on bad input or non-convergence (one line on stderr);\n"
    "without arguments the usage goes to stderr with exit status 2.\n";

/// What --help prints.
inline const std::string kUsage = std::string(kSynopsis) + kDetails;

/// One end of a --bc value: whether it takes a velocity (--w0 at t_0, --w1 at t_n) and how
/// the end condition is made from it (the velocity is zero when none is taken).
struct EndChoice {
  bool takes_velocity;
  rcubic::EndCondition (*make)(const rcubic::Vec3<double>&);
};
inline constexpr EndChoice kNaturalEnd{
    false, [](const rcubic::Vec3<double>&) { return rcubic::EndCondition::natural(); }};
inline constexpr EndChoice kClampedEnd{
    true, [](const rcubic::Vec3<double>& V) { return rcubic::EndCondition::clamped(V); }};
/// Both ends of a closed loop (the library checks that the first and last keyframes agree).
inline constexpr EndChoice kPeriodicEnd{
    false, [](const rcubic::Vec3<double>&) { return rcubic::EndCondition::periodic(); }};

/// The --bc values, the ends at t_0 and at t_n: a new value is a new row.
struct BoundaryChoice {
  const char* name;
  EndChoice start;
  EndChoice end;
};
inline constexpr BoundaryChoice kBoundaryChoices[] = {
    {"natural", kNaturalEnd, kNaturalEnd},         {"clamped", kClampedEnd, kClampedEnd},
    {"natural-clamped", kNaturalEnd, kClampedEnd}, {"clamped-natural", kClampedEnd, kNaturalEnd},
    {"periodic", kPeriodicEnd, kPeriodicEnd},
};

inline const BoundaryChoice& parse_boundary(const std::string& bc) {
  std::string names;
  for (const auto& c : kBoundaryChoices) {
    if (bc == c.name) return c;
    names += names.empty() ? "" : ", ";
    names += c.name;
  }
  throw usage_error("--bc: expected one of " + names + ", got '" + bc + "'");
}

inline rcubic::Vec3<double> vec3(const std::string& text, const char* what) {
  const auto v = rcubic::cli::parse_list(text, what, 3);
  return rcubic::Vec3<double>{v[0], v[1], v[2]};
}

inline const std::string& required(const std::map<std::string, std::string>& opts,
                                   const std::string& k) {
  const auto it = opts.find(k);
  if (it == opts.end()) throw usage_error("missing required option " + k);
  return it->second;
}

/// --samples: an integer >= 2 in decimal digits.
inline std::size_t parse_samples(const std::string& text, std::size_t max_times) {
  unsigned long long n = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || n < 2 ||
      n > max_times) {
    throw usage_error("--samples: expected an integer from 2 to " + std::to_string(max_times) +
                      ", got '" + text + "'");
  }
  return static_cast<std::size_t>(n);
}

/// A limit: finite and > 0.
inline double parse_limit(const std::string& text, const char* what) {
  const double v = rcubic::cli::parse_number(text, what);
  if (!(v > 0)) {
    throw usage_error(std::string(what) + ": must be > 0, got '" + text + "'");
  }
  return v;
}

/// Writes all of `text`; a failed write is reported as the tool always has.
inline void write_all(std::ostream& out, std::string_view text) {
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) throw usage_error("cannot write to stdout");
}

/// Writes `text` to the file `path`; if it cannot be written completely, the file is removed
/// (no partial --knots-out) and the error is a usage_error naming it.
inline void write_file(const std::string& path, std::string_view text) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw usage_error("--knots-out: cannot open '" + path + "' for writing");
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) {
    std::remove(path.c_str());
    throw usage_error("--knots-out: cannot write '" + path + "'");
  }
}

/// Everything the command line asks for, validated before any file is read or solve is run.
struct Request {
  std::string keys;
  const BoundaryChoice* bc = nullptr;
  rcubic::SplineEnds ends;
  rcubic::SplineOptions options;
  std::optional<std::size_t> samples;
  std::vector<double> times;  ///< --times (when no --samples)
  bool normalize = false;
  bool optimise_times = false;
  std::optional<rcubic::Limits> limits;
  bool retime_uniform = false;
  bool world_frame = false;
  std::optional<std::string> knots_out;
  std::optional<rcubic::Vec3<double>> v0, v1;  ///< --v0, --v1 (keys with positions only)
  std::optional<double> length_scale;          ///< --length-scale (keys with positions only)
};

inline Request parse_request(const std::map<std::string, std::string>& opts, const Limits& limits) {
  Request r;
  const std::string& bc = required(opts, "--bc");
  r.bc = &parse_boundary(bc);
  // A clamped end takes V (--w0 / --w1), and with positions p' (--v0 / --v1) instead or too.
  auto end_condition = [&](const EndChoice& end, const char* option, const char* linear,
                           const char* which, std::optional<rcubic::Vec3<double>>& v) {
    const bool given = opts.count(option) != 0;
    const bool linear_given = opts.count(linear) != 0;
    if (!end.takes_velocity && (given || linear_given)) {
      throw usage_error(std::string(given ? option : linear) + " is only valid with a clamped " +
                        which + " (--bc " + bc + ")");
    }
    if (end.takes_velocity && !given && !linear_given) {
      throw usage_error(std::string("--bc ") + bc + " needs " + option + " (V at the " + which +
                        ")");
    }
    if (linear_given) v = vec3(opts.at(linear), linear);
    if (end.takes_velocity && !given) return rcubic::EndCondition::natural();
    return end.make(given ? vec3(opts.at(option), option) : rcubic::Vec3<double>{});
  };
  r.ends.start = end_condition(r.bc->start, "--w0", "--v0", "start", r.v0);
  r.ends.end = end_condition(r.bc->end, "--w1", "--v1", "end", r.v1);
  if ((opts.count("--samples") != 0) == (opts.count("--times") != 0)) {
    throw usage_error("give exactly one of --samples N and --times LIST");
  }
  if (opts.count("--samples") != 0) {
    r.samples = parse_samples(opts.at("--samples"), limits.max_times);
  } else {
    r.times = rcubic::cli::parse_times(opts.at("--times"));
    if (r.times.size() > limits.max_times) {
      throw usage_error("--times: more than " + std::to_string(limits.max_times) + " output times");
    }
  }
  r.options.max_iterations = limits.max_newton_iterations;
  r.options.globalise = limits.globalise;
  if (opts.count("--tol") != 0) {
    r.options.residual_tolerance = rcubic::cli::parse_number(opts.at("--tol"), "--tol");
    if (!(r.options.residual_tolerance > 0)) throw usage_error("--tol must be > 0");
  }
  r.normalize = opts.count("--normalise") != 0;
  r.optimise_times = opts.count("--optimise-times") != 0;
  rcubic::Limits l;
  if (opts.count("--max-rate") != 0) l.max_rate = parse_limit(opts.at("--max-rate"), "--max-rate");
  if (opts.count("--max-accel") != 0) {
    l.max_acceleration = parse_limit(opts.at("--max-accel"), "--max-accel");
  }
  if (opts.count("--max-speed") != 0) {
    l.max_speed = parse_limit(opts.at("--max-speed"), "--max-speed");
  }
  if (opts.count("--max-linear-accel") != 0) {
    l.max_linear_acceleration = parse_limit(opts.at("--max-linear-accel"), "--max-linear-accel");
  }
  if (l.max_rate || l.max_acceleration || l.max_speed || l.max_linear_acceleration) r.limits = l;
  if (opts.count("--length-scale") != 0) {
    r.length_scale = parse_limit(opts.at("--length-scale"), "--length-scale");
  }
  if (opts.count("--retime") != 0) {
    const std::string& m = opts.at("--retime");
    if (m != "uniform" && m != "segments") {
      throw usage_error("--retime: expected uniform or segments, got '" + m + "'");
    }
    if (!r.limits) {
      throw usage_error("--retime " + m +
                        " needs --max-rate W or --max-accel A (or, for poses, --max-speed S or "
                        "--max-linear-accel L)");
    }
    r.retime_uniform = m == "uniform";
  }
  if (opts.count("--frame") != 0) {
    const std::string& f = opts.at("--frame");
    if (f != "body" && f != "world") {
      throw usage_error("--frame: expected body or world, got '" + f + "'");
    }
    r.world_frame = f == "world";
  }
  if (opts.count("--knots-out") != 0) {
    r.knots_out = opts.at("--knots-out");
    if (r.knots_out->empty()) throw usage_error("--knots-out: empty file name");
  }
  r.keys = required(opts, "--keys");
  return r;
}

/// A spline the request asks for, and the planning iterations that made it.
template <class Spline>
struct Fitted {
  Spline spline;
  int opt_iterations = 0;     ///< optimise_times' quasi-Newton iterations (0 without it)
  int retime_iterations = 0;  ///< retimed's solves (0 without --retime segments)
};

/// Retimes `f.spline` to the request's limits (uniform, or per segment: not converging is an
/// error). `ends` are the ones it was built with, or std::nullopt for a spline that keeps its
/// own (a pose spline).
template <class Spline, class Ends>
void retime(Fitted<Spline>& f, const Request& r, const Ends& ends, const Limits& limits) {
  // The retimed spline's end velocities are the clamped ones divided by the end intervals'
  // factors (planning/retiming.hpp); `ends` stays the one the fitted spline was built with.
  if (r.retime_uniform) {
    f.spline = rcubic::retimed_uniform(f.spline, *r.limits, ends, r.options).spline;
    return;
  }
  rcubic::RetimeOptions o;
  o.max_iterations = limits.max_retime_iterations;
  o.spline = r.options;
  auto result = rcubic::retimed(f.spline, *r.limits, ends, o);
  if (!result.converged) {
    throw usage_error("--retime segments: did not converge in " +
                      std::to_string(result.iterations) +
                      " iterations (a segment has slack above " +
                      rcubic::detail::describe("slack_tolerance", o.slack_tolerance) + ")");
  }
  f.spline = std::move(result.spline);
  f.retime_iterations = result.iterations;
}

/// Moves `f.spline`'s interior knot times to minimise its J: `optimise(spline, options)` runs
/// the optimise_times that J needs. Not converging is an error.
template <class Spline, class Optimise>
void optimise_knot_times(Fitted<Spline>& f, const Request& r, const Limits& limits,
                         const Optimise& optimise) {
  rcubic::TimeOptimisationOptions o;
  o.max_iterations = limits.max_time_iterations;
  o.spline.max_iterations = limits.max_newton_iterations;
  o.spline.globalise = limits.globalise;
  if (r.options.residual_tolerance < o.spline.residual_tolerance)
    o.spline.residual_tolerance = r.options.residual_tolerance;
  auto result = optimise(f.spline, o);
  if (!result.converged) {
    throw usage_error(
        "--optimise-times: did not converge in " + std::to_string(result.iterations) +
        " iterations (" +
        rcubic::detail::describe("relative gradient", result.relative_energy_gradient) + " above " +
        rcubic::detail::describe("tolerance", o.gradient_tolerance) + ")");
  }
  f.spline = std::move(result.spline);
  f.opt_iterations = result.iterations;
}

/// The spline the request asks for: fitted, then with optimised knot times, then retimed.
/// Either planning iteration not converging is an error.
inline Fitted<rcubic::CubicSpline<>> fit(const Request& r,
                                         const std::vector<rcubic::Keyframe>& keys,
                                         const Limits& limits) {
  Fitted<rcubic::CubicSpline<>> f{rcubic::CubicSpline<>(keys, r.ends.start, r.ends.end, r.options)};
  if (r.optimise_times) {
    optimise_knot_times(f, r, limits, [&](const auto& s, const auto& o) {
      return rcubic::optimise_times(s, r.ends, o);
    });
  }
  if (r.limits) retime(f, r, r.ends, limits);
  return f;
}

/// The pose spline the request asks for (keys with positions): fitted, then with optimised knot
/// times (J = J_att + J_pos / rho^2, rho = --length-scale or 1), then retimed with one time law
/// for attitude and position.
inline Fitted<rcubic::PoseSpline<>> fit_pose(const Request& r, const KeysFile& file,
                                             const Limits& limits) {
  const bool periodic = r.ends.start.is_periodic();
  auto end = [&](const rcubic::EndCondition& e, const std::optional<rcubic::Vec3<double>>& v) {
    if (periodic) return rcubic::PoseEndCondition::periodic();
    return rcubic::PoseEndCondition{
        e, v ? rcubic::LinearEndCondition::clamped(*v) : rcubic::LinearEndCondition::natural()};
  };
  Fitted<rcubic::PoseSpline<>> f{rcubic::PoseSpline<>(
      file.keys, file.positions, end(r.ends.start, r.v0), end(r.ends.end, r.v1), r.options)};
  if (r.optimise_times) {
    optimise_knot_times(f, r, limits, [&](const auto& s, const auto& o) {
      return rcubic::optimise_times(s, r.length_scale.value_or(1.0), o);
    });
  }
  if (r.limits) retime(f, r, std::nullopt, limits);
  return f;
}

/// The CSV table at `times`, sampled by the spline's batch evaluate (sorted times cost O(1)
/// each; a time a few ulps past an end is clamped to it, and the row gives the end's time).
/// @throws rcubic::invalid_argument for a time outside the spline's range.
/// A pose spline's rows end with px,py,pz,dpx,dpy,dpz,ddpx,ddpy,ddpz (world frame).
template <class Spline>
std::string format_table(const Spline& spline, const std::vector<double>& times, bool world_frame) {
  using Sample = decltype(spline.evaluate(0.0));
  constexpr bool poses = requires(const Sample& s) {
    s.ddp;
  };
  std::vector<Sample> samples(times.size());
  spline.evaluate(std::span<const double>(times), std::span<Sample>(samples));
  std::string table = poses ? "t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3,px,py,pz,dpx,dpy,dpz,ddpx,"
                              "ddpy,ddpz\n"
                            : "t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3\n";
  table.reserve(table.size() + times.size() * 14 * 25);
  std::array<double, 4> prev{1, 0, 0, 0};
  for (const Sample& s : samples) {
    std::array<double, 4> q = s.x.quaternion();  // w >= 0
    continue_sign(q, prev);
    prev = q;
    put(table, s.t, true);
    for (double c : q)
      put(table, c);
    std::array<rcubic::Vec3<double>, 3> rates{s.V, s.dV, s.ddV};
    if (world_frame) {
      const auto w = rcubic::world_rates(s);
      rates = {w.omega, w.domega, w.ddomega};
    }
    for (const auto& v : rates) {
      for (std::size_t i = 0; i < 3; ++i)
        put(table, v[i]);
    }
    if constexpr (poses) {
      for (const auto& v : {s.p, s.dp, s.ddp}) {
        for (std::size_t i = 0; i < 3; ++i)
          put(table, v[i]);
      }
    }
    table += '\n';
  }
  return table;
}

/// J of the spline: J_att + J_pos / rho^2 for a pose spline (rho = --length-scale, 1 unless
/// given).
template <class Spline>
double energy_of(const Spline& spline, const Request& r) {
  if constexpr (requires { spline.position_energy(); }) {
    return spline.energy(r.length_scale.value_or(1.0));
  } else {
    return spline.energy();
  }
}

/// " max_speed=<max |p'|> max_linear_accel=<max |p''|>" for a pose spline, "" otherwise.
template <class Spline>
std::string linear_summary(const Spline& spline) {
  if constexpr (requires { rcubic::max_speed(spline); }) {
    char text[128];
    std::snprintf(text, sizeof text, " max_speed=%.17g max_linear_accel=%.17g",
                  rcubic::max_speed(spline).value, rcubic::max_linear_acceleration(spline).value);
    return text;
  } else {
    return "";
  }
}

/// Samples `spline` at the requested times and writes the table, the --knots-out file and the
/// summary line; returns 0 or throws.
template <class Spline>
int finish(const Fitted<Spline>& fitted, const Request& r, std::ostream& out, std::ostream& err) {
  const Spline& spline = fitted.spline;
  // The output times, on the final spline's time axis.
  const double ta = spline.times().front(), tb = spline.times().back();
  std::vector<double> times = r.times;
  if (r.samples) {
    const std::size_t n = *r.samples;
    times.reserve(n);
    for (std::size_t i = 0; i + 1 < n; ++i)
      times.push_back(ta + (tb - ta) * (static_cast<double>(i) / static_cast<double>(n - 1)));
    times.push_back(tb);  // exactly t_n, whatever the rounding above
  }
  // The spline checks the times (a time within a few ulps of an end is clamped to it, the
  // rounding of start:step:stop; CubicSpline::evaluate), and nothing is written before.
  std::string table;
  try {
    table = format_table(spline, times, r.world_frame);
  } catch (const rcubic::invalid_argument&) {
    throw usage_error(std::string("--times: outside the ") + (r.limits ? "retimed " : "") +
                      "keyframe range [" + rcubic::detail::describe(ta) + ", " +
                      rcubic::detail::describe(tb) + "] (beyond the few ulps clamped to an end)");
  }
  const double rate = rcubic::max_rate(spline).value;
  const double accel = rcubic::max_acceleration(spline).value;
  if (r.knots_out) write_file(*r.knots_out, format_keys(spline));
  try {
    write_all(out, table);
  } catch (...) {  // no --knots-out file on any failure
    if (r.knots_out) std::remove(r.knots_out->c_str());
    throw;
  }
  char summary[320];
  std::snprintf(summary, sizeof summary,
                "energy=%.17g iterations=%d residual=%.3g duration=%.17g max_rate=%.17g "
                "max_accel=%.17g opt_iterations=%d retime_iterations=%d",
                energy_of(spline, r), spline.iterations(), spline.residual(), tb - ta, rate, accel,
                fitted.opt_iterations, fitted.retime_iterations);
  err << summary << linear_summary(spline) << '\n' << std::flush;
  return 0;
}

/// The tool without its error handling: returns 0 with the table in `out` and the summary line
/// in `err`, or throws (usage_error, rcubic::error, or anything else that escapes).
inline int run_or_throw(int argc, const char* const* argv, std::istream& in, std::ostream& out,
                        std::ostream& err, const Limits& limits) {
  if (argc <= 1) {
    err << kSynopsis << std::flush;
    return 2;
  }
  const auto opts = rcubic::cli::parse_options(
      argc, argv,
      {"--keys", "--bc", "--w0", "--w1", "--samples", "--times", "--tol", "--max-rate",
       "--max-accel", "--retime", "--frame", "--knots-out", "--v0", "--v1", "--max-speed",
       "--max-linear-accel", "--length-scale"},
      {"--normalise", "--optimise-times"});
  if (opts.count("--help") != 0) {
    out << kUsage;  // as before: a failed write of the usage is not an error
    return 0;
  }
  const Request r = parse_request(opts, limits);

  KeysFile file;
  if (r.keys == "-") {
    file = read_keys(in, "stdin", r.normalize);
  } else {
    std::ifstream file_in(r.keys);
    if (!file_in) throw usage_error("--keys: cannot open '" + r.keys + "'");
    file = read_keys(file_in, r.keys, r.normalize);
  }
  // Sizes and times are checked by CubicSpline; --samples needs t_0 and t_n first.
  if (file.keys.size() < 2) {
    throw usage_error("--keys: need at least 2 keyframes, got " + std::to_string(file.keys.size()));
  }
  if (!file.positions.empty()) return finish(fit_pose(r, file, limits), r, out, err);
  const char* linear = r.v0                                            ? "--v0"
                       : r.v1                                          ? "--v1"
                       : r.length_scale                                ? "--length-scale"
                       : r.limits && r.limits->max_speed               ? "--max-speed"
                       : r.limits && r.limits->max_linear_acceleration ? "--max-linear-accel"
                                                                       : nullptr;
  if (linear != nullptr) {
    throw usage_error(std::string(linear) +
                      " needs positions: keys with the header t,qw,qx,qy,qz,px,py,pz");
  }
  return finish(fit(r, file.keys, limits), r, out, err);
}

/// The tool: the exit status, with the output and the messages written to `out` and `err`.
inline int run(int argc, const char* const* argv, std::istream& in, std::ostream& out,
               std::ostream& err, const Limits& limits = {}) {
  std::string message;
  try {
    return run_or_throw(argc, argv, in, out, err, limits);
  } catch (const rcubic::cli::usage_error& e) {
    message = e.what();
  } catch (const rcubic::error& e) {
    message = e.what();
  }
  err << "rcubic-spline: " << rcubic::cli::one_line(message) << '\n' << std::flush;
  return 2;
}

}  // namespace rcubic::spline_tool
