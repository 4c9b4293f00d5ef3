// rcubic-eval: evaluate a Riemannian cubic in SO(3) from initial data, as CSV on stdout.
//
//   rcubic-eval --method numeric --V a,b,c --dV a,b,c --ddV a,b,c [--t0 T]
//               [--x0 r11,r12,r13,r21,...,r33] --times LIST [--rtol R] [--atol A]
//   rcubic-eval --method approx [--order 1|2] [--D a,b,c] (same data options)
//   rcubic-eval --method geometric [--steps N] (same data options)
//   rcubic-eval --version   prints "rcubic-eval <version>" (rcubic::version), exit status 0
//
// On any bad input or failure: exit status 2, one line on stderr starting "rcubic-eval:",
// nothing on stdout (the table is built in memory and printed only when complete).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include <rcubic/version.hpp>

#include "cli_args.hpp"
#include "rcubic_eval_main.hpp"

int main(int argc, char** argv) {
  try {
    std::string out;
    int status = 0;
    if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
      out = std::string("rcubic-eval ") + rcubic::version + "\n";
    } else {
      status = rcubic::eval_tool::run(argc, argv, out);
    }
    if (std::fwrite(out.data(), 1, out.size(), stdout) != out.size() || std::fflush(stdout) != 0) {
      throw rcubic::cli::usage_error("cannot write to stdout");
    }
    return status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rcubic-eval: %s\n", rcubic::cli::one_line(e.what()).c_str());
  } catch (...) {
    std::fprintf(stderr, "rcubic-eval: unknown error\n");
  }
  return 2;
}
