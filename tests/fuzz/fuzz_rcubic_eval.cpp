// libFuzzer target: rcubic-eval's argument parsing and evaluation, through the very run() the
// tool calls (tools/rcubic_eval_main.hpp).
//
// Input: the arguments after argv[0], separated by NUL bytes (so a corpus file is the command
// line with spaces replaced by '\0'). Properties:
//  - run() either returns 0 with the complete output, or throws rcubic::cli::usage_error or a
//    type derived from rcubic::error (the two the tool turns into exit status 2 with a one-line
//    message); nothing else, no crash, no sanitizer report;
//  - on success the output is the usage (--help), or the CSV header followed by at least one
//    row of 19 fields, each a finite number, with t strictly increasing and every x a rotation
//    to 1e-6 (the tolerance the tool asks of its own --x0, so that its output is valid input).
// The work is bounded by Limits (64 output times, 2000 steps per interval) so that one input
// stays fast; exceeding a limit is a usage_error, like every other rejection.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "rcubic_eval_main.hpp"

namespace {

using rcubic::fuzz::require;

constexpr const char* kHeader =
    "t,V1,V2,V3,dV1,dV2,dV3,ddV1,ddV2,ddV3,x11,x12,x13,x21,x22,x23,x31,x32,x33";

void check_table(const std::string& out) {
  const std::size_t first_newline = out.find('\n');
  require(first_newline != std::string::npos, "no header line");
  require(out.compare(0, first_newline, kHeader) == 0, "wrong header");
  require(!out.empty() && out.back() == '\n', "output does not end with a newline");
  std::size_t pos = first_newline + 1, rows = 0;
  double last_t = -INFINITY;
  while (pos < out.size()) {
    const std::size_t end = out.find('\n', pos);
    const std::string line = out.substr(pos, end - pos);
    std::vector<double> fields;
    const char* p = line.c_str();
    while (true) {
      char* stop = nullptr;
      const double v = std::strtod(p, &stop);
      require(stop != p, "field is not a number");
      require(std::isfinite(v), "non-finite value in the table", v);
      fields.push_back(v);
      if (*stop == '\0') break;
      require(*stop == ',', "fields not separated by commas");
      p = stop + 1;
    }
    require(fields.size() == 19, "row does not have 19 fields", static_cast<double>(fields.size()));
    require(fields[0] > last_t, "times not strictly increasing", fields[0]);
    last_t = fields[0];
    rcubic::Mat3<double> x;
    for (std::size_t i = 0; i < 9; ++i)
      x.m[i] = fields[10 + i];
    rcubic::fuzz::require_rotation(x, 1e-6, "printed x is not a rotation");
    ++rows;
    pos = end + 1;
  }
  require(rows >= 1, "table has no rows");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"rcubic-eval"};
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(current);
      current.clear();
    } else {
      current += static_cast<char>(data[i]);
    }
  }
  if (size > 0) args.push_back(current);
  if (args.size() > 64) return 0;  // not interesting, and keeps one input cheap
  std::vector<const char*> argv;
  for (const auto& a : args)
    argv.push_back(a.c_str());
  argv.push_back(nullptr);

  rcubic::eval_tool::Limits limits;
  limits.max_times = 64;
  limits.max_geometric_steps = 2000;
  limits.max_cvode_steps = 2000;
  std::string out;
  try {
    const int status =
        rcubic::eval_tool::run(static_cast<int>(args.size()), argv.data(), out, limits);
    require(status == 0, "run() returned a non-zero status without throwing", status);
    if (out == rcubic::eval_tool::kUsage) return 0;
    check_table(out);
  } catch (const rcubic::cli::usage_error&) {
  } catch (const rcubic::error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rcubic-eval run() threw an undocumented exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
