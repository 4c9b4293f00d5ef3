# A downstream project, as a user would write it. Built by the consumer_find_package test and,
# against the unpacked .deb, by consumer_deb.
cmake_minimum_required(VERSION 3.25)
project(rcubic_consumer LANGUAGES CXX)
find_package(rcubic 0.1 CONFIG REQUIRED COMPONENTS cvode precompiled)
message(STATUS "rcubic ${rcubic_VERSION} from ${rcubic_DIR}")
# The tests pass the version CMake read from include/rcubic/version.hpp.
if(DEFINED RCUBIC_EXPECTED_VERSION AND NOT rcubic_VERSION VERSION_EQUAL RCUBIC_EXPECTED_VERSION)
  message(FATAL_ERROR "found rcubic ${rcubic_VERSION}, expected ${RCUBIC_EXPECTED_VERSION}")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rcubic::rcubic rcubic::cvode)
# The planner against the precompiled instantiations.
add_executable(consumer_precompiled planner.cpp)
target_link_libraries(consumer_precompiled PRIVATE rcubic::precompiled)
