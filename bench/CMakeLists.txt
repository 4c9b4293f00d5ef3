find_package(benchmark QUIET)
if(NOT benchmark_FOUND OR NOT RCUBIC_WITH_CVODE)
  message(STATUS "rcubic: Google Benchmark or CVODE missing, rcubic-bench is not built")
  return()
endif()
add_executable(rcubic-bench bench_main.cpp bench_memory.cpp bench_approx.cpp bench_floor.cpp bench_cvode.cpp bench_geometric.cpp)
target_link_libraries(rcubic-bench PRIVATE rcubic::cvode benchmark::benchmark rcubic_warnings)
rcubic_use_precompiled(rcubic-bench)
target_include_directories(rcubic-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
# Riemannian cubic splines (issue 5) and the rotation-vector baseline.
target_sources(rcubic-bench PRIVATE bench_spline.cpp)
# Planning on splines (issue 11): extrema, retiming, optimal knot times, sampling.
target_sources(rcubic-bench PRIVATE bench_planning.cpp)
# Pose splines (issue 22): build and evaluation against the attitude spline alone.
target_sources(rcubic-bench PRIVATE bench_pose.cpp)

# The batch evaluators are meant for -O3 -march=native (vectorised across t): a separate
# binary, so that these flags cannot leak into rcubic-bench's -O2 code through inline functions
# (header-only: the kernels are compiled with these flags, not taken from rcubic::precompiled).
add_executable(rcubic-bench-batch bench_batch.cpp)
target_link_libraries(rcubic-bench-batch PRIVATE rcubic::cvode benchmark::benchmark rcubic_warnings)
target_include_directories(rcubic-bench-batch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(rcubic-bench-batch PRIVATE -O3 -march=native -fno-math-errno)

if(RCUBIC_BUILD_TESTS)
  # Smoke test: every benchmark runs once, briefly (not a timing test), but the spline builds
  # of 10^4 keyframes and more (bench_spline.cpp's long_spline_args; seconds each), which the
  # rows of 10 to 1000 keyframes exercise.
  add_test(NAME rcubic_bench_smoke
    COMMAND rcubic-bench --benchmark_min_time=0.001
            "--benchmark_filter=-^BM_(spline_build|spline_build_threads|rotvec_baseline_build)/[0-9]{5,}/"
            --benchmark_format=console)
  add_test(NAME rcubic_bench_batch_smoke COMMAND rcubic-bench-batch --benchmark_min_time=0.001)
  set_tests_properties(rcubic_bench_smoke rcubic_bench_batch_smoke PROPERTIES LABELS bench TIMEOUT 600)
endif()

# `cmake --workflow --preset bench`: run every benchmark (3 repetitions, medians), keep the
# JSON, and draw the work-precision diagram with bench/work_precision.py and gnuplot.
find_package(Python3 COMPONENTS Interpreter)
find_program(RCUBIC_GNUPLOT_BENCH gnuplot)
set(_bench_json ${CMAKE_CURRENT_BINARY_DIR}/bench.json)
set(_wp_cmd)
if(Python3_Interpreter_FOUND AND RCUBIC_GNUPLOT_BENCH)
  set(_wp_cmd COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/work_precision.py
    ${_bench_json} ${CMAKE_CURRENT_BINARY_DIR}/work_precision)
endif()
add_custom_target(run-bench
  COMMAND rcubic-bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
          --benchmark_out=${_bench_json} --benchmark_out_format=json
  COMMAND rcubic-bench-batch --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
          --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/bench_batch.json --benchmark_out_format=json
  ${_wp_cmd}
  DEPENDS rcubic-bench rcubic-bench-batch
  USES_TERMINAL
  VERBATIM
  COMMENT "rcubic-bench: all benchmarks, medians of 3 repetitions")

# `cmake --build --preset bench --target op-count`: executed instructions and flops per x^ and
# V^2 evaluation (callgrind + objdump), the operation count docs/benchmarks.md states.
add_executable(rcubic-op-count op_count/op_count.cpp)
target_link_libraries(rcubic-op-count PRIVATE rcubic::rcubic rcubic_warnings)
find_program(RCUBIC_VALGRIND_BENCH valgrind)
if(Python3_Interpreter_FOUND AND RCUBIC_VALGRIND_BENCH)
  add_custom_target(op-count
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/op_count/op_count.py
            $<TARGET_FILE:rcubic-op-count>
    DEPENDS rcubic-op-count
    USES_TERMINAL
    VERBATIM
    COMMENT "flops and instructions per closed-form evaluation (callgrind)")
endif()

# `cmake --build --preset bench --target rcubic-spline-passes`: the cost of one pass over all
# segments at each accuracy and the chord iteration's contraction (docs/benchmarks.md, "Where a
# build's time goes"). Usage: rcubic-spline-passes [n].
add_executable(rcubic-spline-passes spline_passes.cpp bench_memory.cpp)
target_link_libraries(rcubic-spline-passes PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic-spline-passes)

# `cmake --build --preset bench --target rcubic-knot-times`: optimise_times and retimed with
# their defaults on issue 20's mild walks and slew (docs/benchmarks.md, "Knot times: the defaults
# on the families").
add_executable(rcubic-knot-times knot_times_study.cpp)
target_link_libraries(rcubic-knot-times PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic-knot-times)
target_include_directories(rcubic-knot-times PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# bench/compile_time.sh's planner unit (`bench/compile_time.sh planner`), built here against
# rcubic::precompiled so that it keeps compiling; run it to see the plan it makes.
add_executable(rcubic-planner-unit planner_unit.cpp)
target_link_libraries(rcubic-planner-unit PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic-planner-unit)
