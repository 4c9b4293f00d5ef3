find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch2's runner is compiled once and linked into every test executable.
add_library(rcubic_test_main OBJECT main.cpp)
target_link_libraries(rcubic_test_main PUBLIC Catch2::Catch2)
target_compile_features(rcubic_test_main PUBLIC cxx_std_20)

# rcubic_add_test(<name> SOURCES ... [CVODE])
function(rcubic_add_test name)
  cmake_parse_arguments(ARG "CVODE" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rcubic_test_main rcubic::rcubic rcubic_warnings)
  if(ARG_CVODE)
    target_link_libraries(${name} PRIVATE rcubic::cvode)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE RCUBIC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS unit)
endfunction()

rcubic_add_test(test_cmath SOURCES test_cmath.cpp)
rcubic_add_test(test_so3 SOURCES test_so3.cpp)
rcubic_add_test(test_lie_quadratic SOURCES test_lie_quadratic.cpp)
rcubic_add_test(test_phi_functions SOURCES test_phi_functions.cpp)
rcubic_add_test(test_approx SOURCES test_approx.cpp)
rcubic_add_test(test_approx_constexpr SOURCES test_approx_constexpr.cpp)
rcubic_add_test(test_approx_batch SOURCES test_approx_batch.cpp)
# The same checks on the vectorised build of the batch kernels (as rcubic-bench-batch builds them).
rcubic_add_test(test_approx_batch_native SOURCES test_approx_batch.cpp)
target_compile_options(test_approx_batch_native PRIVATE -O3 -march=native -fno-math-errno)
# Shared read-only objects evaluated from 8 threads (also run under ThreadSanitizer, preset tsan).
find_package(Threads REQUIRED)
if(RCUBIC_WITH_CVODE)
  rcubic_add_test(test_concurrency SOURCES test_concurrency.cpp CVODE)
else()
  rcubic_add_test(test_concurrency SOURCES test_concurrency.cpp)
endif()
target_link_libraries(test_concurrency PRIVATE Threads::Threads)
# Regression tests of the fuzzing / sanitizer / static-analysis findings (issue 6).
add_subdirectory(regression)
# The geometric integrator needs no SUNDIALS; with rcubic::cvode it is also compared to CVODE.
if(RCUBIC_WITH_CVODE)
  rcubic_add_test(test_geometric SOURCES test_geometric.cpp CVODE)
else()
  rcubic_add_test(test_geometric SOURCES test_geometric.cpp)
endif()
if(RCUBIC_WITH_CVODE)
  rcubic_add_test(test_cvode SOURCES test_cvode.cpp CVODE)
  rcubic_add_test(test_theorem4 SOURCES test_theorem4.cpp CVODE)
  rcubic_add_test(test_convergence SOURCES test_convergence.cpp CVODE)
  rcubic_add_test(test_hybrid SOURCES test_hybrid.cpp CVODE)
  rcubic_add_test(test_segment_flow SOURCES test_segment_flow.cpp CVODE)
  rcubic_add_test(test_spline SOURCES test_spline.cpp CVODE)
  rcubic_add_test(test_planning SOURCES test_planning.cpp CVODE)

  # valgrind memcheck: no leaks, no errors (exit status 3 otherwise).
  find_program(RCUBIC_VALGRIND valgrind)
  if(NOT RCUBIC_VALGRIND)
    message(STATUS "rcubic: valgrind not found, the memcheck tests are skipped")
  endif()
  # rcubic_add_memcheck(<name> <source>): the program <source>, and the ctest case
  # <name>_memcheck that runs it under memcheck (label valgrind; the asan preset skips it).
  function(rcubic_add_memcheck name source)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE rcubic::cvode rcubic_warnings)
    if(RCUBIC_VALGRIND)
      add_test(NAME ${name}_memcheck
        COMMAND ${RCUBIC_VALGRIND} --tool=memcheck --leak-check=full --show-leak-kinds=all
                --errors-for-leak-kinds=all --error-exitcode=3 $<TARGET_FILE:${name}>)
      set_tests_properties(${name}_memcheck PROPERTIES LABELS valgrind)
    endif()
  endfunction()
  # One CVODE integration (Adams and BDF) and one failure path.
  rcubic_add_memcheck(valgrind_cvode valgrind_cvode.cpp)
  # Two spline solves (natural, clamped) with evaluation, and one failure path.
  rcubic_add_memcheck(valgrind_spline valgrind_spline.cpp)
endif()

# The command-line contract of rcubic-eval (exit status 2, one stderr line, nothing on stdout).
if(RCUBIC_BUILD_TOOLS AND RCUBIC_WITH_CVODE)
  add_test(NAME rcubic_eval_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rcubic_eval.sh $<TARGET_FILE:rcubic-eval>
            ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(rcubic_eval_cli PROPERTIES LABELS cli)
endif()
# The command-line contract of rcubic-spline (needs only rcubic::rcubic).
if(RCUBIC_BUILD_TOOLS)
  add_test(NAME rcubic_spline_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rcubic_spline.sh $<TARGET_FILE:rcubic-spline>)
  set_tests_properties(rcubic_spline_cli PROPERTIES LABELS cli)
endif()

# Install the package into the build tree and build a tiny consumer against it with
# find_package(rcubic CONFIG REQUIRED COMPONENTS cvode).
if(RCUBIC_INSTALL AND RCUBIC_WITH_CVODE)
  add_test(NAME consumer_find_package
    COMMAND ${CMAKE_COMMAND}
      -DRCUBIC_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_find_package PROPERTIES LABELS consumer TIMEOUT 600)
endif()

# The translation unit clang-tidy and cppcheck analyse (.ci/run): compiled here too, so that it
# keeps compiling with every header and warning flag.
add_library(rcubic_all_headers OBJECT static/all_headers.cpp)
target_link_libraries(rcubic_all_headers PRIVATE rcubic::rcubic rcubic_warnings)
if(RCUBIC_WITH_CVODE)
  target_link_libraries(rcubic_all_headers PRIVATE rcubic::cvode)
endif()
