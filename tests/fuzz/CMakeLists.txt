# libFuzzer targets (issue 6). Built by the `fuzz` preset (clang++, -fsanitize=address,undefined
# from the preset, -fsanitize=fuzzer here); scripts/fuzz runs each for a bounded time.
#   fuzz_so3          SO3::from_matrix / from_quaternion on arbitrary doubles
#   fuzz_approx       NearlyGeodesic construction and every evaluation
#   fuzz_geometric    solve_geometric_fixed / solve_geometric_adaptive
#   fuzz_rcubic_eval  rcubic-eval's argument parsing and evaluation (its own run())
#   fuzz_rcubic_spline rcubic-spline's arguments, its --keys CSV (t,qw,qx,qy,qz) and the fit
#                     (its own run(), tools/rcubic_spline_main.hpp)
# Each target also gets a ctest case that replays its committed corpus (corpus/<target>/),
# so `cmake --workflow --preset fuzz` checks every seed and every past finding.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RCUBIC_BUILD_FUZZERS needs clang++ (libFuzzer); use the fuzz preset")
endif()

# rcubic_add_fuzzer(<name> SOURCE <file> [CVODE] [EXAMPLES])
# CVODE links rcubic::cvode and implies EXAMPLES; EXAMPLES adds tools/ (the tools' logic).
function(rcubic_add_fuzzer name)
  cmake_parse_arguments(ARG "CVODE;EXAMPLES" "SOURCE" "" ${ARGN})
  add_executable(${name} ${ARG_SOURCE})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE rcubic::rcubic rcubic_warnings)
  if(ARG_CVODE)
    target_link_libraries(${name} PRIVATE rcubic::cvode)
  endif()
  if(ARG_CVODE OR ARG_EXAMPLES)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ${name}_corpus
    COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(${name}_corpus PROPERTIES LABELS fuzz)
endfunction()

rcubic_add_fuzzer(fuzz_so3 SOURCE fuzz_so3.cpp)
rcubic_add_fuzzer(fuzz_approx SOURCE fuzz_approx.cpp)
rcubic_add_fuzzer(fuzz_geometric SOURCE fuzz_geometric.cpp)
if(RCUBIC_WITH_CVODE)
  rcubic_add_fuzzer(fuzz_rcubic_eval SOURCE fuzz_rcubic_eval.cpp CVODE)
endif()
# rcubic-spline needs no CVODE (the spline is the library's own shooting method).
rcubic_add_fuzzer(fuzz_rcubic_spline SOURCE fuzz_rcubic_spline.cpp EXAMPLES)
