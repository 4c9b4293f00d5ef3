#pragma once
// Argument parsing shared by the command-line tools (rcubic-eval and rcubic-spline).
//
// Every function either returns a fully validated value or throws rcubic::cli::usage_error with
// a one-line message; the tools turn that into "tool: message" on stderr and exit status 2.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <map>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <rcubic/error.hpp>
#include <rcubic/validate.hpp>

namespace rcubic::cli {

class usage_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Most output times a tool accepts (protects against "0:1e-300:1").
inline constexpr std::size_t kMaxTimes = 10'000'000;

/// Parses one finite double, rejecting empty strings, trailing characters, inf and nan.
inline double parse_number(std::string_view text, std::string_view what) {
  double value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;  // from_chars does not accept a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (text.empty() || ec == std::errc::invalid_argument || ptr != last) {
    throw usage_error(std::string(what) + ": not a number: '" + std::string(text) + "'");
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    throw usage_error(std::string(what) + ": not a finite number: '" + std::string(text) + "'");
  }
  return value;
}

/// Splits on ',' and parses every piece; `expected` = 0 accepts any non-zero count.
inline std::vector<double> parse_list(std::string_view text, std::string_view what,
                                      std::size_t expected = 0) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view piece = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    out.push_back(parse_number(piece, what));
    if (out.size() > kMaxTimes) throw usage_error(std::string(what) + ": too many values");
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (expected != 0 && out.size() != expected) {
    throw usage_error(std::string(what) + ": expected " + std::to_string(expected) +
                      " comma-separated numbers, got " + std::to_string(out.size()));
  }
  return out;
}

/// LIST is "t1,t2,..." (strictly increasing) or "start:step:stop" (step > 0, stop >= start;
/// stop is included when it lies on the grid up to rounding).
inline std::vector<double> parse_times(std::string_view text) {
  std::vector<double> times;
  if (text.find(':') != std::string_view::npos) {
    const std::size_t a = text.find(':');
    const std::size_t b = text.find(':', a + 1);
    if (b == std::string_view::npos || text.find(':', b + 1) != std::string_view::npos) {
      throw usage_error("--times: expected start:step:stop, got '" + std::string(text) + "'");
    }
    const double start = parse_number(text.substr(0, a), "--times start");
    const double step = parse_number(text.substr(a + 1, b - a - 1), "--times step");
    const double stop = parse_number(text.substr(b + 1), "--times stop");
    if (!(step > 0))
      throw usage_error("--times: step must be > 0, got " + rcubic::detail::describe("step", step));
    if (stop < start) throw usage_error("--times: stop is before start");
    const double count = std::floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1;
    if (!(count <= static_cast<double>(kMaxTimes))) {
      throw usage_error("--times: more than " + std::to_string(kMaxTimes) + " output times");
    }
    const auto n = static_cast<std::size_t>(count);
    times.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      times.push_back(start + static_cast<double>(i) * step);
    if (n >= 2 && !(times[n - 1] > times[n - 2])) {
      throw usage_error("--times: step is too small to separate the times");
    }
  } else {
    times = parse_list(text, "--times");
  }
  const std::size_t i = rcubic::detail::first_not_increasing(std::span<const double>(times));
  if (i != times.size()) {
    throw usage_error("--times: not strictly increasing at position " + std::to_string(i + 1));
  }
  return times;
}

/// The tools spell options the British way, as the library does (optimise_times): "-ise".
/// Each such option also accepts the "-ize" spelling, as an alias.
inline const std::map<std::string, std::string>& spelling_aliases() {
  static const std::map<std::string, std::string> aliases{{"--normalize", "--normalise"},
                                                          {"--optimize-times", "--optimise-times"}};
  return aliases;
}

/// "--name value" or "--name=value" pairs for the `known` options, and the `flags` (options
/// without a value, stored with the value ""); "--help" is always a flag. An alias of
/// spelling_aliases() is stored under its canonical name. Rejects unknown and repeated
/// options (an alias and its canonical name count as one), a missing value and a value given
/// to a flag.
inline std::map<std::string, std::string> parse_options(int argc, const char* const* argv,
                                                        const std::set<std::string>& known,
                                                        const std::set<std::string>& flags = {}) {
  std::map<std::string, std::string> opts;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      opts["--help"] = "";
      continue;
    }
    if (arg.rfind("--", 0) != 0) throw usage_error("unexpected argument '" + arg + "'");
    std::string value;
    const std::size_t eq = arg.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    const std::string given = arg;
    if (const auto alias = spelling_aliases().find(arg); alias != spelling_aliases().end()) {
      arg = alias->second;
    }
    if (known.count(arg) == 0 && flags.count(arg) == 0) {
      throw usage_error("unknown option " + given);
    }
    if (flags.count(arg) != 0) {
      if (inline_value) throw usage_error("option " + given + " takes no value");
    } else if (!inline_value) {
      if (i + 1 >= argc) throw usage_error("option " + given + " needs a value");
      value = argv[++i];
    }
    if (opts.count(arg) != 0) throw usage_error("option " + arg + " given twice");
    opts[arg] = value;
  }
  return opts;
}

/// One line for stderr: newlines in exception messages become spaces.
inline std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace rcubic::cli
