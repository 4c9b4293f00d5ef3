cmake_minimum_required(VERSION 3.25)
# The version has one source, include/rcubic/version.hpp.
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/include/rcubic/version.hpp _rcubic_version_lines
  REGEX "^#define RCUBIC_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_line IN LISTS _rcubic_version_lines)
  string(REGEX MATCH "RCUBIC_VERSION_([A-Z]+) ([0-9]+)" _ "${_line}")
  set(_rcubic_version_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(rcubic
  VERSION ${_rcubic_version_MAJOR}.${_rcubic_version_MINOR}.${_rcubic_version_PATCH}
  DESCRIPTION "Riemannian cubics in SO(3): Lie quadratics, CVODE integration and the closed-form approximants of nearly geodesic cubics"
  LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(RCUBIC_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
option(RCUBIC_BUILD_EXAMPLES "Build the demo, the paper's figures and the spline example" ${PROJECT_IS_TOP_LEVEL})
option(RCUBIC_BUILD_TOOLS "Build the command-line tools rcubic-spline and rcubic-eval" ${PROJECT_IS_TOP_LEVEL})
option(RCUBIC_BUILD_BENCHMARKS "Build rcubic-bench (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(RCUBIC_WITH_CVODE "Provide rcubic::cvode (needs SUNDIALS CVODE 6.4)" ON)
option(RCUBIC_WARNINGS_AS_ERRORS "Compile rcubic's own targets with -Werror" OFF)
option(RCUBIC_INSTALL "Generate the install rules" ${PROJECT_IS_TOP_LEVEL})
option(RCUBIC_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang++ only)" OFF)
option(RCUBIC_BUILD_PRECOMPILED "Build (and install) rcubic::precompiled, the static library of the double instantiations" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# std::jthread, for SplineOptions::threads (parallel/detail/segment_ranges.hpp).
find_package(Threads REQUIRED)

# --- rcubic::rcubic: header-only core; Eigen is used by rcubic/eigen.hpp (interop) and by the
# spline solver (rcubic/spline.hpp, spline/detail/), threads by the spline solver's opt-in
# SplineOptions::threads ----------------------------------------------------------------------
add_library(rcubic INTERFACE)
add_library(rcubic::rcubic ALIAS rcubic)
target_include_directories(rcubic INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(rcubic INTERFACE cxx_std_20)
target_link_libraries(rcubic INTERFACE Eigen3::Eigen Threads::Threads)

# --- rcubic::cvode: the numerical integrator, the only part that needs SUNDIALS -----------
if(RCUBIC_WITH_CVODE)
  find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial)
  add_library(rcubic_cvode INTERFACE)
  add_library(rcubic::cvode ALIAS rcubic_cvode)
  set_target_properties(rcubic_cvode PROPERTIES EXPORT_NAME cvode)
  target_link_libraries(rcubic_cvode INTERFACE rcubic SUNDIALS::cvode SUNDIALS::nvecserial)
  target_compile_definitions(rcubic_cvode INTERFACE RCUBIC_WITH_CVODE=1)
endif()

# --- rcubic::precompiled: optional; the explicit instantiations for double listed in
# include/rcubic/precompiled/instantiations.hpp (src/precompiled.cpp). A unit linking it gets
# RCUBIC_PRECOMPILED, under which the area headers declare those instantiations extern, so it
# compiles only its own code. Position-independent, so that shared libraries (the Python
# module) can link it. In a parent project it is built only when something links it.
if(RCUBIC_BUILD_PRECOMPILED)
  add_library(rcubic_precompiled STATIC src/precompiled.cpp)
  add_library(rcubic::precompiled ALIAS rcubic_precompiled)
  set_target_properties(rcubic_precompiled PROPERTIES EXPORT_NAME precompiled
                        POSITION_INDEPENDENT_CODE ON)
  if(NOT PROJECT_IS_TOP_LEVEL)
    set_target_properties(rcubic_precompiled PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
  target_link_libraries(rcubic_precompiled PUBLIC rcubic)
  target_compile_definitions(rcubic_precompiled INTERFACE RCUBIC_PRECOMPILED=1)
endif()

# Warning flags for rcubic's own executables (tests, tools, examples, bench), never for consumers.
add_library(rcubic_warnings INTERFACE)
target_compile_options(rcubic_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${RCUBIC_WARNINGS_AS_ERRORS}>:-Werror>)

if(TARGET rcubic_precompiled)
  target_link_libraries(rcubic_precompiled PRIVATE $<BUILD_INTERFACE:rcubic_warnings>)
endif()
# rcubic_use_precompiled(<target>...): the targets link rcubic::precompiled, as a user's would,
# when it is built (header-only otherwise).
function(rcubic_use_precompiled)
  if(TARGET rcubic_precompiled)
    foreach(_target IN LISTS ARGN)
      target_link_libraries(${_target} PRIVATE rcubic::precompiled)
    endforeach()
  endif()
endfunction()

if(RCUBIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RCUBIC_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
# Python bindings (python/): built by default when pybind11 and Python's headers are found. The
# interpreter is Debian's /usr/bin/python3 when it exists (it has numpy, scipy and pytest; the
# python3 first on PATH may not): override with -DPython3_EXECUTABLE=...
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the rcubic module and its tests")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.10 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND)
  set(_rcubic_python_default ${PROJECT_IS_TOP_LEVEL})
else()
  set(_rcubic_python_default OFF)
endif()
option(RCUBIC_BUILD_PYTHON "Build the Python module rcubic (needs pybind11 and Python 3 headers)"
  ${_rcubic_python_default})
if(RCUBIC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(RCUBIC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RCUBIC_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(RCUBIC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# --- install and export (only for the top-level project) ------------------------------------
if(RCUBIC_INSTALL)
  set(RCUBIC_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/rcubic)
  install(DIRECTORY include/rcubic DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS rcubic EXPORT rcubicTargets)
  install(EXPORT rcubicTargets NAMESPACE rcubic:: DESTINATION ${RCUBIC_CMAKE_DIR})
  if(RCUBIC_WITH_CVODE)
    install(TARGETS rcubic_cvode EXPORT rcubicCvodeTargets)
    install(EXPORT rcubicCvodeTargets NAMESPACE rcubic:: DESTINATION ${RCUBIC_CMAKE_DIR})
  endif()
  if(TARGET rcubic_precompiled)
    install(TARGETS rcubic_precompiled EXPORT rcubicPrecompiledTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT rcubicPrecompiledTargets NAMESPACE rcubic:: DESTINATION ${RCUBIC_CMAKE_DIR})
  endif()
  configure_package_config_file(cmake/rcubicConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/rcubicConfig.cmake
    INSTALL_DESTINATION ${RCUBIC_CMAKE_DIR})
  # Headers alone fit any architecture; the static library only its own.
  if(TARGET rcubic_precompiled)
    set(_rcubic_arch)
  else()
    set(_rcubic_arch ARCH_INDEPENDENT)
  endif()
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rcubicConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ${_rcubic_arch})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rcubicConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/rcubicConfigVersion.cmake
          DESTINATION ${RCUBIC_CMAKE_DIR})
  include(cmake/rcubicPkgConfig.cmake)
  if(PROJECT_IS_TOP_LEVEL)  # CPack describes the top-level project: not a parent's package
    include(cmake/rcubicPackaging.cmake)
  endif()
endif()
