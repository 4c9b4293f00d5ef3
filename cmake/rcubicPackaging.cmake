# The Debian package (CPack's DEB generator), included last by the top-level CMakeLists.txt when
# RCUBIC_INSTALL is on. `cpack -G DEB` in the build tree (or `cmake --workflow --preset package`)
# writes rcubic_<version>_<arch>.deb with everything `cmake --install` installs, under /usr:
# the headers, the CMake package (/usr/share/cmake/rcubic), rcubic.pc, rcubic-cvode.pc and
# rcubic-precompiled.pc (/usr/share/pkgconfig), the static library rcubic_precompiled
# (/usr/lib) and the tools (/usr/bin).
#
# Depends: libeigen3-dev always; libsundials-dev only when the cvode component is packaged
# (RCUBIC_WITH_CVODE=ON, the default). A package without SUNDIALS is the same build configured
# with -DRCUBIC_WITH_CVODE=OFF: no rcubic::cvode, no rcubic-cvode.pc, no rcubic-eval. With the
# tools or the static library (compiled code) the architecture is the build machine's and
# dpkg-shlibdeps adds the tools' run-time libraries to Depends; without both
# (-DRCUBIC_BUILD_TOOLS=OFF -DRCUBIC_BUILD_PRECOMPILED=OFF) the package is "all".
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rcubic)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})  # include/rcubic/version.hpp
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "rcubic maintainers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION libdevel)

set(_rcubic_deb_depends "libeigen3-dev (>= 3.4)")
if(RCUBIC_WITH_CVODE)
  string(APPEND _rcubic_deb_depends ", libsundials-dev (>= 6.4)")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${_rcubic_deb_depends}")
if(RCUBIC_BUILD_TOOLS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # libc6, libstdc++6, libsundials-cvode6, ...
elseif(NOT TARGET rcubic_precompiled)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE all)
endif()

include(CPack)
