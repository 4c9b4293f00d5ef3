// rcubic-spline: the Riemannian cubic spline through keyframes (the paper's Example 3), as CSV.
//
//   rcubic-spline --keys FILE --bc natural|clamped|natural-clamped|clamped-natural
//                 [--w0 a,b,c] [--w1 a,b,c] (--samples N | --times LIST) [--tol R]
//                 [--normalize] [--optimise-times] [--max-rate W] [--max-accel A]
//                 [--retime uniform|segments] [--frame body|world] [--knots-out FILE]
//   rcubic-spline --version   prints "rcubic-spline <version>" (rcubic::version), exit status 0
//
// On success: the table on stdout and exactly one line "energy=<J> iterations=<k>
// residual=<r> duration=<T> max_rate=<max |V|> max_accel=<max |V'|> opt_iterations=<m>
// retime_iterations=<s>" on stderr. On any bad
// input or failure: exit status 2, one line on stderr starting "rcubic-spline:", nothing on
// stdout (the table is built in memory and printed only when complete) and no --knots-out
// file; without arguments, the usage on stderr and exit status 2. The logic is in
// rcubic_spline_main.hpp (shared with the fuzzer), the keyframe CSV in keys_csv.hpp.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>

#include <rcubic/version.hpp>

#include "cli_args.hpp"
#include "rcubic_spline_main.hpp"

int main(int argc, char** argv) {
  try {
    if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
      std::cout << "rcubic-spline " << rcubic::version << '\n' << std::flush;
      if (!std::cout) throw rcubic::cli::usage_error("cannot write to stdout");
      return 0;
    }
    return rcubic::spline_tool::run(argc, argv, std::cin, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rcubic-spline: %s\n", rcubic::cli::one_line(e.what()).c_str());
  } catch (...) {
    std::fprintf(stderr, "rcubic-spline: unknown error\n");
  }
  return 2;
}
