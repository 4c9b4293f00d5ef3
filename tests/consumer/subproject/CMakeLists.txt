# A parent project that builds rcubic from source as a subproject, the way a user would:
#   -DRCUBIC_VIA=add_subdirectory   add_subdirectory(<rcubic source> rcubic)
#   -DRCUBIC_VIA=FetchContent       FetchContent_Declare(rcubic SOURCE_DIR <rcubic source>)
# (SOURCE_DIR: no download). Built by the consumer_add_subdirectory and consumer_fetchcontent
# tests, which also check that rcubic installed nothing (cmake --install of this project) and
# that none of rcubic's warning flags reached consumer's compile line (compile_commands.json).
cmake_minimum_required(VERSION 3.25)
project(rcubic_subproject_consumer LANGUAGES CXX)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(_flags_before "${CMAKE_CXX_FLAGS}")
if(RCUBIC_VIA STREQUAL "add_subdirectory")
  add_subdirectory(${RCUBIC_SOURCE_DIR} rcubic)
elseif(RCUBIC_VIA STREQUAL "FetchContent")
  include(FetchContent)
  FetchContent_Declare(rcubic SOURCE_DIR ${RCUBIC_SOURCE_DIR})
  FetchContent_MakeAvailable(rcubic)
else()
  message(FATAL_ERROR "RCUBIC_VIA must be add_subdirectory or FetchContent, got '${RCUBIC_VIA}'")
endif()

# The same alias targets as the installed package.
foreach(_target IN ITEMS rcubic::rcubic rcubic::cvode rcubic::precompiled)
  if(NOT TARGET ${_target})
    message(FATAL_ERROR "${_target} is not defined")
  endif()
  get_target_property(_aliased ${_target} ALIASED_TARGET)
  if(NOT _aliased)
    message(FATAL_ERROR "${_target} is not an alias target")
  endif()
  # Nothing rcubic passes to its consumers is a warning flag (or any other option).
  get_target_property(_options ${_aliased} INTERFACE_COMPILE_OPTIONS)
  if(_options)
    message(FATAL_ERROR "${_target} has INTERFACE_COMPILE_OPTIONS '${_options}'")
  endif()
endforeach()
# The parent's flags are untouched.
if(NOT CMAKE_CXX_FLAGS STREQUAL _flags_before)
  message(FATAL_ERROR "CMAKE_CXX_FLAGS changed from '${_flags_before}' to '${CMAKE_CXX_FLAGS}'")
endif()
# Tests, benchmarks, examples and tools are off by default in a subproject.
foreach(_target IN ITEMS rcubic_test_main test_so3 readme_example_1 user_guide_example_1 demo_example10 rcubic-bench
                         rcubic-eval rcubic-spline)
  if(TARGET ${_target})
    message(FATAL_ERROR "rcubic defined ${_target} as a subproject")
  endif()
endforeach()

add_executable(consumer ../main.cpp)
target_link_libraries(consumer PRIVATE rcubic::rcubic rcubic::cvode)
install(TARGETS consumer)
add_executable(consumer_precompiled ../planner.cpp)
target_link_libraries(consumer_precompiled PRIVATE rcubic::precompiled)
