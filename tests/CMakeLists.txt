find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch2's runner is compiled once and linked into every test executable.
add_library(rcubic_test_main OBJECT main.cpp)
target_link_libraries(rcubic_test_main PUBLIC Catch2::Catch2)
target_compile_features(rcubic_test_main PUBLIC cxx_std_20)

# rcubic_add_test(<name> SOURCES ... [CVODE] [HEADER_ONLY]): a test links rcubic::precompiled,
# as a user's planner would, unless HEADER_ONLY (the tests that keep that mode covered: a
# planning test, the vectorised batch build, and, below, the header self-containment and the
# static-analysis unit; the README examples are header-only too, examples/CMakeLists.txt).
function(rcubic_add_test name)
  cmake_parse_arguments(ARG "CVODE;HEADER_ONLY" "" "SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rcubic_test_main rcubic::rcubic rcubic_warnings)
  if(ARG_CVODE)
    target_link_libraries(${name} PRIVATE rcubic::cvode)
  endif()
  if(NOT ARG_HEADER_ONLY)
    rcubic_use_precompiled(${name})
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
rcubic_add_test(test_spline_rotvec_start SOURCES test_spline_rotvec_start.cpp)
rcubic_add_test(test_flat_model SOURCES test_flat_model.cpp)
rcubic_add_test(test_energy_descent SOURCES test_energy_descent.cpp)
rcubic_add_test(test_approx_batch SOURCES test_approx_batch.cpp)
# The same checks on the vectorised build of the batch kernels (as rcubic-bench-batch builds them;
# header-only, so that the kernels are compiled with these flags and not taken from the library).
rcubic_add_test(test_approx_batch_native SOURCES test_approx_batch.cpp HEADER_ONLY)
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
  rcubic_add_test(test_spline_ends SOURCES test_spline_ends.cpp CVODE)
  # Batch evaluation, batch fitting (fit_splines) and the knot data round trip.
  rcubic_add_test(test_spline_batch SOURCES test_spline_batch.cpp test_fit_splines.cpp
                  test_spline_knot_data.cpp)
  rcubic_add_test(test_spline_warm_start SOURCES test_spline_warm_start.cpp)
  rcubic_add_test(test_spline_threads SOURCES test_spline_threads.cpp CVODE)
  rcubic_add_test(test_planning SOURCES test_planning.cpp CVODE HEADER_ONLY)
  rcubic_add_test(test_pose SOURCES test_pose.cpp)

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
    rcubic_use_precompiled(${name})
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
  # Its planning options (retiming, knot times, --knots-out, --frame, --normalize).
  add_test(NAME rcubic_spline_planning_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rcubic_spline_planning.sh
            $<TARGET_FILE:rcubic-spline>)
  set_tests_properties(rcubic_spline_planning_cli PROPERTIES LABELS cli)
  # Keys with positions: the pose spline (issue 22).
  add_test(NAME rcubic_spline_pose_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_rcubic_spline_pose.sh
            $<TARGET_FILE:rcubic-spline>)
  set_tests_properties(rcubic_spline_pose_cli PROPERTIES LABELS cli)
  # The argument checks of the solver's diagnosis program.
  add_test(NAME rcubic_fold_diagnosis_cli
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fold_diagnosis.sh
            $<TARGET_FILE:rcubic-fold-diagnosis>)
  set_tests_properties(rcubic_fold_diagnosis_cli PROPERTIES LABELS cli)
endif()

# Install the package into the build tree and build a tiny consumer against it with
# find_package(rcubic CONFIG REQUIRED COMPONENTS cvode precompiled) (so this test and the .deb's
# below need the library in this build: -DRCUBIC_BUILD_PRECOMPILED=OFF skips them).
if(RCUBIC_INSTALL AND RCUBIC_WITH_CVODE AND TARGET rcubic_precompiled)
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

# --- Packaging (issue 13): --version, subproject, README install, .deb and pkg-config consumers.
# Each passes ${PROJECT_VERSION} (read from include/rcubic/version.hpp), so the chain
# version.hpp -> CMake -> .pc -> .deb -> --version is checked against the one source.
set(_rcubic_pkg_env "CMAKE=${CMAKE_COMMAND};CPACK=${CMAKE_CPACK_COMMAND}")
if(RCUBIC_BUILD_TOOLS)
  set(_rcubic_version_tools rcubic-spline)
  if(RCUBIC_WITH_CVODE)
    list(APPEND _rcubic_version_tools rcubic-eval)
  endif()
  foreach(_tool IN LISTS _rcubic_version_tools)
    string(REPLACE "-" "_" _test ${_tool}_version)
    add_test(NAME ${_test}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_version.sh $<TARGET_FILE:${_tool}> ${_tool}
              ${PROJECT_VERSION})
    set_tests_properties(${_test} PROPERTIES LABELS cli)
  endforeach()
endif()
if(RCUBIC_WITH_CVODE)
  # rcubic built from this source tree inside a parent project (tests/consumer/subproject).
  foreach(_via IN ITEMS add_subdirectory FetchContent)
    string(TOLOWER consumer_${_via} _test)
    add_test(NAME ${_test}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_subproject.sh ${_via}
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${_test} ${CMAKE_CXX_COMPILER})
    set_tests_properties(${_test} PROPERTIES LABELS consumer TIMEOUT 600
                                             ENVIRONMENT "${_rcubic_pkg_env}")
  endforeach()
  # The README's Install section, run as written into a scratch build dir and prefix.
  add_test(NAME readme_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_readme_install.sh ${PROJECT_SOURCE_DIR}
            ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/readme_install ${CMAKE_CXX_COMPILER})
  set_tests_properties(readme_install PROPERTIES LABELS consumer TIMEOUT 900
                                                 ENVIRONMENT "${_rcubic_pkg_env}")
endif()
# The .deb (cpack from this build tree, then only the unpacked package), and pkg-config on it.
if(RCUBIC_INSTALL AND PROJECT_IS_TOP_LEVEL AND RCUBIC_WITH_CVODE AND RCUBIC_BUILD_TOOLS AND
   TARGET rcubic_precompiled)
  find_program(RCUBIC_DPKG_DEB dpkg-deb)
  find_program(RCUBIC_PKG_CONFIG NAMES pkg-config pkgconf)
  if(RCUBIC_DPKG_DEB)
    add_test(NAME consumer_deb
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_deb.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/deb
              ${CMAKE_CXX_COMPILER})
    # cpack and consumer_find_package's cmake --install both install from this build tree.
    set_tests_properties(consumer_deb consumer_find_package PROPERTIES
                         RESOURCE_LOCK rcubic_build_tree_install)
    set_tests_properties(consumer_deb PROPERTIES LABELS consumer TIMEOUT 900
                         ENVIRONMENT "${_rcubic_pkg_env}" FIXTURES_SETUP rcubic_deb)
    if(RCUBIC_PKG_CONFIG)
      add_test(NAME consumer_pkg_config
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packaging/test_pkg_config.sh
                ${CMAKE_CURRENT_BINARY_DIR}/deb ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION}
                ${CMAKE_CXX_COMPILER})
      set_tests_properties(consumer_pkg_config PROPERTIES LABELS consumer
                           FIXTURES_REQUIRED rcubic_deb)
    else()
      message(STATUS "rcubic: pkg-config not found, consumer_pkg_config is skipped")
    endif()
  else()
    message(STATUS "rcubic: dpkg-deb not found, consumer_deb and consumer_pkg_config are skipped")
  endif()
endif()

# Every header under include/ compiles on its own: one generated translation unit per header
# (found by GLOB, so a new header is covered without editing this list), all in one OBJECT
# library that is part of the default build. The CVODE headers need rcubic::cvode. The asan
# preset turns RCUBIC_CHECK_HEADERS off: a sanitizer changes nothing a header's parse can catch,
# the g++ and clang stages compile these units, and rcubic_all_headers still parses every header
# in that stage's Debug configuration.
option(RCUBIC_CHECK_HEADERS "Compile every header of include/ alone (the self-containment check)" ON)
# Writes <dir>/<header as an identifier>.cpp, a unit that includes only <header>, into this
# build directory and appends it to the list named by <sources>.
function(rcubic_add_header_unit header dir sources)
  string(MAKE_C_IDENTIFIER "${header}" _id)
  set(_source ${CMAKE_CURRENT_BINARY_DIR}/${dir}/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_source} CONTENT "#include <${header}>\n")
  set(${sources} ${${sources}} ${_source} PARENT_SCOPE)
endfunction()
if(RCUBIC_CHECK_HEADERS)
  file(GLOB_RECURSE _rcubic_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
       ${PROJECT_SOURCE_DIR}/include/rcubic/*.hpp)
  # Exclusions, each naming a header that does not compile alone yet (none today; remove an
  # entry together with its fix):
  set(_rcubic_not_self_contained)
  set(_self_contained_sources)
  foreach(_header IN LISTS _rcubic_headers)
    if(_header IN_LIST _rcubic_not_self_contained)
      message(STATUS "rcubic: ${_header} is excluded from the self-containment test (temporary)")
      continue()
    endif()
    if(NOT RCUBIC_WITH_CVODE AND _header MATCHES "cvode\\.hpp$|sundials_handles\\.hpp$")
      continue()
    endif()
    rcubic_add_header_unit(${_header} self_contained _self_contained_sources)
  endforeach()
  add_library(rcubic_header_self_containment OBJECT ${_self_contained_sources})
  target_link_libraries(rcubic_header_self_containment PRIVATE rcubic::rcubic rcubic_warnings)
  if(RCUBIC_WITH_CVODE)
    target_link_libraries(rcubic_header_self_containment PRIVATE rcubic::cvode)
  endif()
  # With RCUBIC_PRECOMPILED, each header that reads rcubic/precompiled/instantiations.hpp (its area's
  # extern declarations) compiles on its own too (the sub-headers read none of it).
  if(TARGET rcubic_precompiled)
    set(_precompiled_sources)
    foreach(_header IN LISTS _rcubic_headers)
      file(STRINGS ${PROJECT_SOURCE_DIR}/include/${_header} _reads REGEX "^#include \"(\\.\\./)?precompiled/instantiations\\.hpp\"$")
      if(NOT _reads)
        continue()
      endif()
      rcubic_add_header_unit(${_header} self_contained_precompiled _precompiled_sources)
    endforeach()
    add_library(rcubic_header_self_containment_precompiled OBJECT ${_precompiled_sources})
    target_link_libraries(rcubic_header_self_containment_precompiled PRIVATE rcubic::precompiled
                          rcubic_warnings)
  endif()
endif()

# The includes obey the layers table of docs/architecture.md (and Eigen and SUNDIALS appear
# only where that table says); no header has a [[deprecated]] alias or a comment quoting a
# timing or a percentage (static/check_comments.py, run by check_layering.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME header_layering
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/static/check_layering.py
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(header_layering PROPERTIES LABELS static)
else()
  message(STATUS "rcubic: no Python 3 interpreter, the header_layering test is skipped")
endif()
