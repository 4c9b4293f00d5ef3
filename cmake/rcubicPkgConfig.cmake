# pkg-config files (included by the top-level CMakeLists.txt when RCUBIC_INSTALL is on):
#   rcubic.pc        -I<includedir> -std=c++20, and eigen3 through Requires
#   rcubic-cvode.pc  rcubic.pc plus -DRCUBIC_WITH_CVODE=1 and the SUNDIALS libraries
#   rcubic-precompiled.pc  rcubic.pc plus -DRCUBIC_PRECOMPILED=1 and -lrcubic_precompiled
# Installed to <datadir>/pkgconfig, all three in one directory, so that one PKG_CONFIG_PATH
# finds them (rcubic-precompiled.pc names the library's <libdir>). The version is
# PROJECT_VERSION, i.e. include/rcubic/version.hpp.
set(RCUBIC_PKGCONFIG_DIR ${CMAKE_INSTALL_DATADIR}/pkgconfig)

# prefix is written relative to ${pcfiledir} (pkg-config's directory of the .pc file), so that an
# unpacked or moved tree (dpkg-deb -x, a copied prefix) still points at its own headers.
if(IS_ABSOLUTE "${RCUBIC_PKGCONFIG_DIR}")
  set(RCUBIC_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _rcubic_pc_up "/prefix/${RCUBIC_PKGCONFIG_DIR}" "/prefix")
  string(REGEX REPLACE "/$" "" _rcubic_pc_up "${_rcubic_pc_up}")
  set(RCUBIC_PC_PREFIX "\${pcfiledir}/${_rcubic_pc_up}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(RCUBIC_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(RCUBIC_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/rcubic.pc.in ${PROJECT_BINARY_DIR}/rcubic.pc @ONLY)
set(_rcubic_pc_files ${PROJECT_BINARY_DIR}/rcubic.pc)

if(RCUBIC_WITH_CVODE)
  # The libraries behind SUNDIALS::cvode and SUNDIALS::nvecserial, as -L/-l flags (no -L for a
  # directory the compiler searches anyway).
  set(RCUBIC_PC_SUNDIALS_LIBS "")
  foreach(_lib IN ITEMS cvode nvecserial)
    find_library(RCUBIC_SUNDIALS_${_lib}_LIBRARY sundials_${_lib} HINTS "${SUNDIALS_DIR}/../..")
    if(NOT RCUBIC_SUNDIALS_${_lib}_LIBRARY)
      message(FATAL_ERROR "rcubic: rcubic-cvode.pc needs libsundials_${_lib}, not found")
    endif()
    get_filename_component(_dir "${RCUBIC_SUNDIALS_${_lib}_LIBRARY}" DIRECTORY)
    if(NOT _dir IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES AND NOT "-L${_dir}" IN_LIST
       RCUBIC_PC_SUNDIALS_LIBS)
      list(APPEND RCUBIC_PC_SUNDIALS_LIBS "-L${_dir}")
    endif()
    list(APPEND RCUBIC_PC_SUNDIALS_LIBS "-lsundials_${_lib}")
  endforeach()
  list(JOIN RCUBIC_PC_SUNDIALS_LIBS " " RCUBIC_PC_SUNDIALS_LIBS)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/rcubic-cvode.pc.in ${PROJECT_BINARY_DIR}/rcubic-cvode.pc
    @ONLY)
  list(APPEND _rcubic_pc_files ${PROJECT_BINARY_DIR}/rcubic-cvode.pc)
endif()

if(TARGET rcubic_precompiled)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(RCUBIC_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
  else()
    set(RCUBIC_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  endif()
  configure_file(${CMAKE_CURRENT_LIST_DIR}/rcubic-precompiled.pc.in
    ${PROJECT_BINARY_DIR}/rcubic-precompiled.pc @ONLY)
  list(APPEND _rcubic_pc_files ${PROJECT_BINARY_DIR}/rcubic-precompiled.pc)
endif()

install(FILES ${_rcubic_pc_files} DESTINATION ${RCUBIC_PKGCONFIG_DIR})
