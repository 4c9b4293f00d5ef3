# ctest python_install: cmake --install --component python into PREFIX (emptied first), then
# imports rcubic from PREFIX/PACKAGE_DIR and checks that the module came from there; then checks
# that INSTALL_PREFIX/PACKAGE_DIR (where a plain cmake --install puts it) is on PYTHON's sys.path
# without any PYTHONPATH, for Debian's two prefixes /usr/local (the default) and /usr; other
# prefixes need PYTHONPATH, as the README says.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --component python
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
set(ENV{PYTHONPATH} ${PREFIX}/${PACKAGE_DIR})
execute_process(COMMAND ${PYTHON} -c
  "import rcubic, sys; p = rcubic.__file__; assert p.startswith(sys.argv[1]), p; print(p); s = rcubic.RotationSpline([0.0, 1.0], [[[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]] * 2); print(s.energy)"
  ${PREFIX}/${PACKAGE_DIR}
  WORKING_DIRECTORY ${PREFIX}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import rcubic from ${PREFIX}/${PACKAGE_DIR} failed (${rc})")
endif()

if(NOT INSTALL_PREFIX STREQUAL "/usr/local" AND NOT INSTALL_PREFIX STREQUAL "/usr")
  message(STATUS "CMAKE_INSTALL_PREFIX ${INSTALL_PREFIX}: the installed module needs PYTHONPATH")
  return()
endif()
unset(ENV{PYTHONPATH})
execute_process(COMMAND ${PYTHON} -c
  "import sys; assert sys.argv[1] in sys.path, (sys.argv[1], sys.path)"
  ${INSTALL_PREFIX}/${PACKAGE_DIR}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${INSTALL_PREFIX}/${PACKAGE_DIR} is not on the sys.path of ${PYTHON}: "
    "set RCUBIC_PYTHON_INSTALL_DIR")
endif()
