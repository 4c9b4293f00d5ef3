// libFuzzer target: rcubic-spline's argument parsing, its --keys CSV (t,qw,qx,qy,qz) and the
// spline fit, through the very run() the tool calls (tools/rcubic_spline_main.hpp).
//
// Input: the arguments after argv[0], separated by NUL bytes, then two NUL bytes, then the
// CSV body that "--keys -" reads (so a corpus file is the command line with spaces replaced
// by '\0', "\0\0", and the keyframe file). Without "\0\0" the body is empty. (An empty
// argument cannot be given before the body, which costs nothing: the tool rejects it anyway.)
// Properties:
//  - run() returns 0 or 2, never throws (the tool must turn every error into exit status 2),
//    no crash, no sanitizer report;
//  - status 2: nothing on stdout, exactly one stderr line starting "rcubic-spline:";
//  - no arguments: status 2, the synopsis on stderr, nothing on stdout;
//  - status 0: the usage (--help) and an empty stderr, or the CSV header followed by at least
//    one row of 14 finite numbers with a unit quaternion (to 1e-6) on stdout and exactly one
//    stderr line "energy=<J> iterations=<k> residual=<r> duration=<T> max_rate=<W>
//    max_accel=<A> opt_iterations=<m> retime_iterations=<s>", all finite, T, W and A >= 0.
// The work per input is bounded so that libFuzzer's timeout cannot fire: inputs with more
// than 16 lines in the CSV body (an upper bound on the keyframes) or whose --keys is not "-"
// (a file: the fuzzer must not read the filesystem, e.g. /dev/zero) are skipped before the
// call; every --knots-out FILE is replaced by /dev/null (the fuzzer must not write files, but
// the formatting and writing still run); and Limits caps the output times at 256, the Newton
// iterations of every spline solve at 8, the iterations of --retime segments and of
// --optimise-times at 8 (a larger --samples or --times, or a solve or optimisation that needs
// more iterations, is a rejection, exit status 2, like every other bad input). Without the
// iteration cap, 5 keyframes with one long interval took 5 s under ASan (50 iterations, each with
// up to 40 line-search trials); valid keyframes converge in 2 to 5 (past the cap a solve goes on
// only while its residual contracts by 10 over 3 steps, SplineOptions::max_iterations). Limits
// also leaves out the solver's globalisers (SplineOptions::globalise = false: the continuation
// in the angles and the energy descent): while they ran after a direct solve that failed early,
// 3 keyframes with a 424 s interval took 12 s here, and an --optimise-times input over the 20 s
// timeout.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "rcubic_spline_main.hpp"

namespace {

using rcubic::fuzz::require;

constexpr const char* kHeader = "t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3";
constexpr std::size_t kMaxBodyLines = 16;
constexpr std::size_t kMaxTimes = 256;
constexpr int kMaxNewtonIterations = 8;
constexpr int kMaxPlanningIterations = 8;

/// Parses a double at p (as printed with %.17g or %.3g), requiring it to be finite.
double finite_number(const char*& p, const char* what) {
  char* stop = nullptr;
  const double v = std::strtod(p, &stop);
  require(stop != p, what);
  require(std::isfinite(v), what, v);
  p = stop;
  return v;
}

void check_table(const std::string& out) {
  const std::size_t first_newline = out.find('\n');
  require(first_newline != std::string::npos, "no header line");
  require(out.compare(0, first_newline, kHeader) == 0, "wrong header");
  require(out.back() == '\n', "output does not end with a newline");
  std::size_t pos = first_newline + 1, rows = 0;
  while (pos < out.size()) {
    const std::size_t end = out.find('\n', pos);
    const std::string line = out.substr(pos, end - pos);
    std::vector<double> fields;
    const char* p = line.c_str();
    while (true) {
      fields.push_back(finite_number(p, "non-finite or missing number in the table"));
      if (*p == '\0') break;
      require(*p == ',', "fields not separated by commas");
      ++p;
    }
    require(fields.size() == 14, "row does not have 14 fields", static_cast<double>(fields.size()));
    const double norm = std::sqrt(fields[1] * fields[1] + fields[2] * fields[2] +
                                  fields[3] * fields[3] + fields[4] * fields[4]);
    require(std::abs(norm - 1) <= 1e-6, "printed quaternion is not unit", norm);
    ++rows;
    pos = end + 1;
  }
  require(rows >= 1, "table has no rows");
}

/// " <name>=<finite number>" at p, advancing p past it.
double field(const char*& p, const std::string& name, const char* what) {
  const std::string key = " " + name + "=";
  require(std::string(p).rfind(key, 0) == 0, what);
  p += key.size();
  return finite_number(p, what);
}

/// "energy=<J> iterations=<k> residual=<r> duration=<T> max_rate=<W> max_accel=<A>
/// opt_iterations=<m> retime_iterations=<s>\n" (with " max_speed=<S> max_linear_accel=<L>"
/// before the newline for keys with positions) and nothing else.
void check_summary(const std::string& err) {
  require(!err.empty() && err.back() == '\n' && err.find('\n') == err.size() - 1,
          "success: stderr is not exactly one line");
  const char* p = err.c_str();
  require(err.rfind("energy=", 0) == 0, "success: stderr does not start with energy=");
  p += 7;
  finite_number(p, "success: energy is not a finite number");
  const std::string iterations = " iterations=";
  require(std::string(p).rfind(iterations, 0) == 0, "success: no iterations=");
  p += iterations.size();
  char* stop = nullptr;
  const long k = std::strtol(p, &stop, 10);
  require(stop != p && k >= 0, "success: iterations is not a count", static_cast<double>(k));
  p = stop;
  field(p, "residual", "success: no finite residual=");
  const double T = field(p, "duration", "success: no finite duration=");
  require(T > 0, "success: duration is not > 0", T);
  const double W = field(p, "max_rate", "success: no finite max_rate=");
  const double A = field(p, "max_accel", "success: no finite max_accel=");
  require(W >= 0 && A >= 0, "success: a negative maximum", W < 0 ? W : A);
  for (const char* name : {"opt_iterations", "retime_iterations"}) {
    const std::string key = std::string(" ") + name + "=";
    require(std::string(p).rfind(key, 0) == 0, "success: no opt_iterations= or retime_iterations=");
    p += key.size();
    const long m = std::strtol(p, &stop, 10);
    require(stop != p && m >= 0, "success: a planning iteration count is not a count",
            static_cast<double>(m));
    p = stop;
  }
  if (*p != '\n') {  // keys with positions: the linear maxima follow
    const double S = field(p, "max_speed", "success: no finite max_speed=");
    const double L = field(p, "max_linear_accel", "success: no finite max_linear_accel=");
    require(S >= 0 && L >= 0, "success: a negative maximum", S < 0 ? S : L);
  }
  require(*p == '\n', "success: trailing characters on the stderr line");
}

/// Whether any --keys names a file rather than "-" (conservative: a "--keys" that is really
/// the value of another option also counts).
bool keys_from_file(const std::vector<std::string>& args) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--keys" && i + 1 < args.size() && args[i + 1] != "-") return true;
    if (args[i].rfind("--keys=", 0) == 0 && args[i] != "--keys=-") return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find(std::string("\0\0", 2));
  const std::string arg_bytes = input.substr(0, split);
  const std::string body = split == std::string::npos ? std::string() : input.substr(split + 2);

  std::vector<std::string> args{"rcubic-spline"};
  std::string current;
  for (char c : arg_bytes) {
    if (c == '\0') {
      args.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!arg_bytes.empty()) args.push_back(current);
  if (args.size() > 64) return 0;  // not interesting, and keeps one input cheap
  if (keys_from_file(args)) return 0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--knots-out" && i + 1 < args.size()) args[i + 1] = "/dev/null";
    if (args[i].rfind("--knots-out=", 0) == 0) args[i] = "--knots-out=/dev/null";
  }
  std::size_t lines = 0;
  for (char c : body)
    lines += c == '\n' ? 1 : 0;
  if (lines > kMaxBodyLines) return 0;
  std::vector<const char*> argv;
  for (const auto& a : args)
    argv.push_back(a.c_str());
  argv.push_back(nullptr);

  rcubic::spline_tool::Limits limits;
  limits.max_times = kMaxTimes;
  limits.max_newton_iterations = kMaxNewtonIterations;
  limits.globalise = false;
  limits.max_retime_iterations = kMaxPlanningIterations;
  limits.max_time_iterations = kMaxPlanningIterations;
  std::istringstream in(body);
  std::ostringstream out, err;
  int status = -1;
  try {
    status =
        rcubic::spline_tool::run(static_cast<int>(args.size()), argv.data(), in, out, err, limits);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rcubic-spline run() let an exception escape: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "rcubic-spline run() let a non-std exception escape\n");
    std::abort();
  }
  const std::string o = out.str(), e = err.str();
  if (args.size() == 1) {
    require(status == 2, "no arguments: exit status is not 2", status);
    require(o.empty(), "no arguments: stdout is not empty");
    require(e == rcubic::spline_tool::kSynopsis, "no arguments: stderr is not the synopsis");
    return 0;
  }
  if (status == 2) {
    require(o.empty(), "rejection: stdout is not empty");
    require(e.rfind("rcubic-spline:", 0) == 0, "rejection: stderr does not start rcubic-spline:");
    require(e.back() == '\n' && e.find('\n') == e.size() - 1,
            "rejection: stderr is not exactly one line");
    return 0;
  }
  require(status == 0, "exit status is neither 0 nor 2", status);
  if (o == rcubic::spline_tool::kUsage) {
    require(e.empty(), "--help: stderr is not empty");
    return 0;
  }
  check_table(o);
  check_summary(e);
  return 0;
}
