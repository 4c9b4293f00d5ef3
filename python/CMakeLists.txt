# The Python module rcubic: the package python/rcubic (pure Python: RotationSpline, solve,
# the numpy argument checks) around the extension rcubic._core (pybind11, python/src).
# The build tree's python/ directory is an importable package root:
#   PYTHONPATH=build/default/python /usr/bin/python3 -c "import rcubic"

# A sanitizer-instrumented extension cannot be loaded by an uninstrumented interpreter (the
# sanitizer runtime must come first), so the sanitizer presets build and test no Python.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  message(STATUS "rcubic: the Python module is not built with sanitizers (CMAKE_CXX_FLAGS)")
  return()
endif()
pybind11_add_module(rcubic_python_core MODULE src/module.cpp)
set_target_properties(rcubic_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/rcubic)
target_link_libraries(rcubic_python_core PRIVATE rcubic::rcubic rcubic_warnings)
rcubic_use_precompiled(rcubic_python_core)
if(RCUBIC_WITH_CVODE)
  target_link_libraries(rcubic_python_core PRIVATE rcubic::cvode)
endif()
add_custom_target(rcubic_python ALL DEPENDS rcubic_python_core)

# The pure-Python part is copied next to the extension (configure_file re-runs when it changes).
set(RCUBIC_PYTHON_SOURCES __init__.py _arrays.py _fit.py _pickle.py _pose.py _spline.py _solve.py)
foreach(_file IN LISTS RCUBIC_PYTHON_SOURCES)
  configure_file(rcubic/${_file} ${CMAKE_CURRENT_BINARY_DIR}/rcubic/${_file} COPYONLY)
endforeach()

# Install where the interpreter finds it: lib/python3.X/dist-packages under the prefix is on
# Debian's sys.path for both /usr/local and /usr.
set(RCUBIC_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the rcubic package, relative to the prefix")
if(RCUBIC_INSTALL)
  install(TARGETS rcubic_python_core LIBRARY DESTINATION ${RCUBIC_PYTHON_INSTALL_DIR}/rcubic
    COMPONENT python)
  list(TRANSFORM RCUBIC_PYTHON_SOURCES PREPEND rcubic/ OUTPUT_VARIABLE _python_files)
  install(FILES ${_python_files} DESTINATION ${RCUBIC_PYTHON_INSTALL_DIR}/rcubic
    COMPONENT python)
endif()

if(RCUBIC_BUILD_TESTS)
  # pytest's exit status 5 (no tests collected) is a failure like any other non-zero status.
  set(_pytest_env
    "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
    "RCUBIC_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data"
    "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET rcubic-spline)
    list(APPEND _pytest_env "RCUBIC_SPLINE_TOOL=$<TARGET_FILE:rcubic-spline>")
  endif()
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${_pytest_env}" LABELS python)
  # scipy's own RotationSpline tests, where Debian installs them, against rcubic's
  # (tests/scipy_rotation_spline.py; exit status 77 = skipped: the file is absent).
  add_test(NAME python_scipy_suite
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/scipy_rotation_spline.py)
  set_tests_properties(python_scipy_suite PROPERTIES ENVIRONMENT "${_pytest_env}" LABELS python
    SKIP_RETURN_CODE 77)
  if(RCUBIC_INSTALL)
    # cmake --install of the python component into a scratch prefix, then an import from there
    # with the build tree out of sys.path; and the same directory under CMAKE_INSTALL_PREFIX is
    # on the interpreter's own sys.path (so a real install needs no PYTHONPATH).
    add_test(NAME python_install
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
              -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
              -DPACKAGE_DIR=${RCUBIC_PYTHON_INSTALL_DIR}
              -DPYTHON=${Python3_EXECUTABLE}
              -DINSTALL_PREFIX=${CMAKE_INSTALL_PREFIX}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_and_import.cmake)
    set_tests_properties(python_install PROPERTIES LABELS python)
  endif()
endif()
