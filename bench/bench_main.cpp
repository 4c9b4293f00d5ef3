// rcubic-bench: numerical against closed-form cost per evaluation (issue 4). The benchmarks
// live in bench_*.cpp; every row reports its error against CVODE at rtol 1e-13 as a counter,
// so every row is a (cost, error) point of the work-precision diagram
// (bench/work_precision.py).
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
