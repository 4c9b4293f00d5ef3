#pragma once
// The logic of rcubic-spline (tools/rcubic_spline.cpp), in a header so that the fuzzer
// tests/fuzz/fuzz_rcubic_spline.cpp runs exactly the code the tool runs. run() takes the
// arguments, the stream that "--keys -" reads, and the streams for stdout and stderr, and
// returns the exit status: 0 with the table on `out` and one summary line on `err`, or 2 with
// one line "rcubic-spline: ..." on `err` and nothing on `out` (the table is built in memory and
// written only when complete). Exceptions other than rcubic::cli::usage_error and
// rcubic::error propagate (main() still reports them with exit status 2; the fuzzer treats
// them as failures).
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <fstream>
#include <istream>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/spline.hpp>

#include "cli_args.hpp"

namespace rcubic::spline_tool {

/// Work bounds. The defaults are the tool's (and the library's) own; the fuzzer lowers them so
/// that one input cannot take seconds. Exceeding one is reported like any other bad input.
struct Limits {
  std::size_t max_times = rcubic::cli::kMaxTimes;              ///< output times
  int max_newton_iterations = SplineOptions{}.max_iterations;  ///< of the spline solve
};

using rcubic::cli::usage_error;

inline constexpr const char* kUsage =
    "usage: rcubic-spline --keys FILE --bc natural|clamped|natural-clamped|clamped-natural\n"
    "                     [--w0 a,b,c] [--w1 a,b,c] (--samples N | --times LIST) [--tol R]\n"
    "       rcubic-spline --help | --version\n"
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
    "  --bc KIND     end conditions at t_0 and t_n: natural (V' = 0) or clamped (V given)\n"
    "  --w0 a,b,c    V at t_0, required for a clamped start and only then\n"
    "  --w1 a,b,c    V at t_n, required for a clamped end and only then\n"
    "  --samples N   N >= 2 uniform times over [t_0, t_n], both ends included\n"
    "  --times LIST  t1,t2,... strictly increasing, or start:step:stop; inside [t_0, t_n]\n"
    "  --tol R       Newton tolerance on the scaled residual (default 1e-10), > 0\n"
    "\n"
    "Exit status: 0 on success, 2 on bad input or non-convergence (one line on stderr).\n";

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

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// Reads "t,qw,qx,qy,qz" rows; blank lines are skipped, anything else malformed is an error
/// naming the line.
inline std::vector<rcubic::Keyframe> read_keys(std::istream& in, const std::string& name) {
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  std::vector<double> times;
  std::vector<std::array<double, 4>> quats;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string row = trim(line);
    if (row.empty()) continue;
    if (!header) {
      std::string compact;
      for (char c : row) {
        if (c != ' ' && c != '\t') compact += c;
      }
      if (compact != "t,qw,qx,qy,qz") {
        throw usage_error(name + ": line " + std::to_string(line_no) +
                          ": expected the header t,qw,qx,qy,qz, got '" + row + "'");
      }
      header = true;
      continue;
    }
    std::vector<double> v;
    std::size_t start = 0;
    const std::string where = name + " line " + std::to_string(line_no);
    while (true) {
      const std::size_t comma = row.find(',', start);
      v.push_back(rcubic::cli::parse_number(
          trim(row.substr(start, comma == std::string::npos ? std::string::npos : comma - start)),
          where));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (v.size() != 5) {
      throw usage_error(where + ": expected 5 fields t,qw,qx,qy,qz, got " +
                        std::to_string(v.size()));
    }
    times.push_back(v[0]);
    quats.push_back({v[1], v[2], v[3], v[4]});
  }
  if (in.bad()) throw usage_error(name + ": read error");
  if (!header) throw usage_error(name + ": empty (expected the header t,qw,qx,qy,qz)");
  return rcubic::keyframes_from_quaternions(times, quats);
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

inline void put(std::string& out, double v, bool first = false) {
  char buf[32];
  if (!first) out += ',';
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
}

/// Writes all of `text`; a failed write is reported as the tool always has.
inline void write_all(std::ostream& out, std::string_view text) {
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) throw usage_error("cannot write to stdout");
}

/// The tool without its error handling: returns 0 with the table in `out` and the summary line
/// in `err`, or throws (usage_error, rcubic::error, or anything else that escapes).
inline int run_or_throw(int argc, const char* const* argv, std::istream& in, std::ostream& out,
                        std::ostream& err, const Limits& limits) {
  const auto opts = rcubic::cli::parse_options(
      argc, argv, {"--keys", "--bc", "--w0", "--w1", "--samples", "--times", "--tol"});
  if (opts.count("--help") != 0) {
    out << kUsage;  // as before: a failed write of the usage is not an error
    return 0;
  }
  const std::string& bc = required(opts, "--bc");
  bool clamped0 = false, clamped1 = false;
  if (bc == "natural") {
  } else if (bc == "clamped") {
    clamped0 = clamped1 = true;
  } else if (bc == "natural-clamped") {
    clamped1 = true;
  } else if (bc == "clamped-natural") {
    clamped0 = true;
  } else {
    throw usage_error("--bc: expected natural, clamped, natural-clamped or clamped-natural, got '" +
                      bc + "'");
  }
  auto end_condition = [&](bool clamped, const char* option, const char* which) {
    if (!clamped) {
      if (opts.count(option) != 0) {
        throw usage_error(std::string(option) + " is only valid with a clamped " + which +
                          " (--bc " + bc + ")");
      }
      return rcubic::EndCondition::natural();
    }
    if (opts.count(option) == 0) {
      throw usage_error(std::string("--bc ") + bc + " needs " + option + " (V at the " + which +
                        ")");
    }
    return rcubic::EndCondition::clamped(vec3(opts.at(option), option));
  };
  const rcubic::EndCondition start = end_condition(clamped0, "--w0", "start");
  const rcubic::EndCondition end = end_condition(clamped1, "--w1", "end");
  if ((opts.count("--samples") != 0) == (opts.count("--times") != 0)) {
    throw usage_error("give exactly one of --samples N and --times LIST");
  }
  rcubic::SplineOptions options;
  options.max_iterations = limits.max_newton_iterations;
  if (opts.count("--tol") != 0) {
    options.tolerance = rcubic::cli::parse_number(opts.at("--tol"), "--tol");
    if (!(options.tolerance > 0)) throw usage_error("--tol must be > 0");
  }

  const std::string& file = required(opts, "--keys");
  std::vector<rcubic::Keyframe> keys;
  if (file == "-") {
    keys = read_keys(in, "stdin");
  } else {
    std::ifstream file_in(file);
    if (!file_in) throw usage_error("--keys: cannot open '" + file + "'");
    keys = read_keys(file_in, file);
  }
  // Sizes and times are checked by CubicSpline; --samples needs t_0 and t_n first.
  if (keys.size() < 2) {
    throw usage_error("--keys: need at least 2 keyframes, got " + std::to_string(keys.size()));
  }
  std::vector<double> times;
  const double ta = keys.front().t, tb = keys.back().t;
  if (opts.count("--samples") != 0) {
    const std::size_t n = parse_samples(opts.at("--samples"), limits.max_times);
    times.reserve(n);
    for (std::size_t i = 0; i + 1 < n; ++i)
      times.push_back(ta + (tb - ta) * (static_cast<double>(i) / static_cast<double>(n - 1)));
    times.push_back(tb);  // exactly t_n, whatever the rounding above
  } else {
    times = rcubic::cli::parse_times(opts.at("--times"));
    if (times.size() > limits.max_times) {
      throw usage_error("--times: more than " + std::to_string(limits.max_times) + " output times");
    }
  }

  if (times.front() < ta || times.back() > tb) {
    std::ostringstream os;
    os.precision(17);
    os << "--times: outside the keyframe range [" << ta << ", " << tb << "]";
    throw usage_error(os.str());
  }
  const rcubic::CubicSpline spline(keys, start, end, options);

  std::string table = "t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3\n";
  table.reserve(table.size() + times.size() * 14 * 25);
  std::array<double, 4> prev{1, 0, 0, 0};
  for (double t : times) {
    const rcubic::SplineSample s = spline.evaluate(t);
    std::array<double, 4> q = s.x.quaternion();  // w >= 0
    const double d = q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3];
    if (d < 0) {
      for (double& c : q)
        c = -c;
    }
    prev = q;
    put(table, t, true);
    for (double c : q)
      put(table, c);
    for (const auto* v : {&s.V, &s.dV, &s.ddV}) {
      for (std::size_t i = 0; i < 3; ++i)
        put(table, (*v)[i]);
    }
    table += '\n';
  }
  write_all(out, table);
  char summary[128];
  std::snprintf(summary, sizeof summary, "energy=%.17g iterations=%d residual=%.3g\n",
                spline.energy(), spline.iterations(), spline.residual());
  err << summary << std::flush;
  return 0;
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
