# The installed command-line tools. Each is built whenever its dependencies are there:
# rcubic-spline needs only rcubic::rcubic, rcubic-eval also needs rcubic::cvode. Below them,
# rcubic-fold-diagnosis, a diagnosis program of the spline solver (not installed).
# The tools' logic is in <tool>_main.hpp (a run() function), so that tests/fuzz can call it.
add_executable(rcubic-spline rcubic_spline.cpp)
target_link_libraries(rcubic-spline PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic-spline)
set(_rcubic_tools rcubic-spline)

if(RCUBIC_WITH_CVODE)
  add_executable(rcubic-eval rcubic_eval.cpp)
  target_link_libraries(rcubic-eval PRIVATE rcubic::cvode rcubic_warnings)
  rcubic_use_precompiled(rcubic-eval)
  list(APPEND _rcubic_tools rcubic-eval)
else()
  message(STATUS "rcubic: rcubic-eval needs RCUBIC_WITH_CVODE=ON; skipped")
endif()

# Not installed: `cmake --build build/default --target rcubic-fold-diagnosis`: is there a fold
# where the spline continuation stops? (dense finite-difference Jacobians;
# include/rcubic/spline/README.md, "Globalisation"). Usage: rcubic-fold-diagnosis <amax> <ratio>
# <seed> [arclength steps].
add_executable(rcubic-fold-diagnosis fold_diagnosis.cpp)
target_link_libraries(rcubic-fold-diagnosis PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic-fold-diagnosis)
target_include_directories(rcubic-fold-diagnosis PRIVATE ${PROJECT_SOURCE_DIR}/tests)

if(RCUBIC_INSTALL)
  install(TARGETS ${_rcubic_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
