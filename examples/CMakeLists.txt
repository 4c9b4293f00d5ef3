# The demo, the paper's figures and the spline example. The installed command-line tools are
# in tools/.
if(NOT RCUBIC_WITH_CVODE)
  message(STATUS "rcubic: the examples need RCUBIC_WITH_CVODE=ON; skipped")
  return()
endif()

add_executable(demo_example10 demo_example10.cpp)
target_link_libraries(demo_example10 PRIVATE rcubic::cvode rcubic_warnings)

add_executable(spline_tumbling spline_tumbling.cpp)
target_link_libraries(spline_tumbling PRIVATE rcubic::rcubic rcubic_warnings)

add_executable(pose_trajectory pose_trajectory.cpp)
target_link_libraries(pose_trajectory PRIVATE rcubic::rcubic rcubic_warnings)

add_executable(paper_figures paper_figures.cpp)
target_link_libraries(paper_figures PRIVATE rcubic::cvode rcubic_warnings)
# The programs link rcubic::precompiled as a user's would; the README examples below stay
# header-only.
rcubic_use_precompiled(demo_example10 spline_tumbling pose_trajectory paper_figures)

# `cmake --build --target run-demo` (the `demo` workflow preset): run the demo, then plot.
set(RCUBIC_DEMO_DIR ${PROJECT_BINARY_DIR}/demo)
find_program(RCUBIC_GNUPLOT gnuplot)
set(_plot_cmd)
if(RCUBIC_GNUPLOT)
  set(_plot_cmd COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_example10_sphere.gp
    ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/example10_sphere.png
    COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_figure1.gp ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/figure1.png
    COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_figure2.gp ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/figure2.png
    COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_figure3.gp ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/figure3.png
    COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_spline_tumbling.gp ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/spline_tumbling.png
    COMMAND ${RCUBIC_GNUPLOT} -c ${CMAKE_CURRENT_SOURCE_DIR}/plot_pose_trajectory.gp ${RCUBIC_DEMO_DIR} ${RCUBIC_DEMO_DIR}/pose_trajectory.png
    COMMAND ${CMAKE_COMMAND} -E echo "wrote ${RCUBIC_DEMO_DIR}/example10_sphere.png, figure1-3.png, spline_tumbling.png and pose_trajectory.png")
else()
  set(_plot_cmd COMMAND ${CMAKE_COMMAND} -E echo "gnuplot not found: no PNG (run scripts/install-deps)")
endif()
add_custom_target(run-demo
  COMMAND ${CMAKE_COMMAND} -E make_directory ${RCUBIC_DEMO_DIR}
  COMMAND demo_example10 ${RCUBIC_DEMO_DIR}
  COMMAND paper_figures ${RCUBIC_DEMO_DIR}
  COMMAND spline_tumbling ${RCUBIC_DEMO_DIR}
  COMMAND pose_trajectory ${RCUBIC_DEMO_DIR}
  ${_plot_cmd}
  DEPENDS demo_example10 paper_figures spline_tumbling pose_trajectory
  USES_TERMINAL
  VERBATIM
  COMMENT "Example 10 demo, the paper's Figures 1-3, the tumbling-body spline and the pose trajectory")

# Every C++ block (```cpp and ```c++) of the README and of docs/user_guide.md is a complete
# program; each is compiled as <prefix>_<n> (readme_example_<n>, user_guide_example_<n>, n counts
# from 1 in page order) and run by ctest, and check_readme_example.py compares what it prints
# with independent values (the reference CSVs in tests/data, exact cases), so that the examples
# cannot rot.
function(rcubic_page_examples page prefix)
  file(READ ${PROJECT_SOURCE_DIR}/${page} _text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${page})
  # Semicolons would split the CMake list of blocks: hidden while matching, restored below.
  string(REPLACE ";" "@RCUBIC_SEMICOLON@" _text "${_text}")
  string(REGEX MATCHALL "```(cpp|c\\+\\+)\n[^`]*```" _blocks "${_text}")
  list(LENGTH _blocks _block_count)
  if(_block_count EQUAL 0)
    message(FATAL_ERROR "${page} has no ```cpp or ```c++ block")
  endif()
  set(_n 0)
  foreach(_block IN LISTS _blocks)
    math(EXPR _n "${_n} + 1")
    string(REGEX REPLACE "^```(cpp|c\\+\\+)\n" "" _code "${_block}")
    string(REGEX REPLACE "```$" "" _code "${_code}")
    string(REPLACE "@RCUBIC_SEMICOLON@" ";" _code "${_code}")
    if(NOT _code MATCHES "int main\\(")
      message(FATAL_ERROR "${page}: C++ block ${_n} is not a complete program (no main)")
    endif()
    set(_target ${prefix}_${_n})
    file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${_target}.cpp CONTENT "${_code}" @ONLY)
    add_executable(${_target} ${CMAKE_CURRENT_BINARY_DIR}/${_target}.cpp)
    target_link_libraries(${_target} PRIVATE rcubic::rcubic rcubic::cvode rcubic_warnings)
    if(RCUBIC_BUILD_TESTS)
      find_package(Python3 REQUIRED COMPONENTS Interpreter)
      add_test(NAME ${_target}
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_example.py
                $<TARGET_FILE:${_target}> ${PROJECT_SOURCE_DIR}/tests/data)
      set_tests_properties(${_target} PROPERTIES LABELS example)
    endif()
  endforeach()
endfunction()
rcubic_page_examples(README.md readme_example)
rcubic_page_examples(docs/user_guide.md user_guide_example)
