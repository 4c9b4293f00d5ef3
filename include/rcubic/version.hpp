#pragma once
/// @file version.hpp
/// The library version: the one source of it. CMake's project(VERSION) reads these three lines
/// (CMakeLists.txt), so the CMake package version file, the pkg-config files and the tools'
/// --version all say the same.

#define RCUBIC_VERSION_MAJOR 0
#define RCUBIC_VERSION_MINOR 1
#define RCUBIC_VERSION_PATCH 0

#define RCUBIC_DETAIL_STRINGIFY2(x) #x
#define RCUBIC_DETAIL_STRINGIFY(x) RCUBIC_DETAIL_STRINGIFY2(x)
/// "MAJOR.MINOR.PATCH"
#define RCUBIC_VERSION_STRING                                                    \
  RCUBIC_DETAIL_STRINGIFY(RCUBIC_VERSION_MAJOR)                                  \
  "." RCUBIC_DETAIL_STRINGIFY(RCUBIC_VERSION_MINOR) "." RCUBIC_DETAIL_STRINGIFY( \
      RCUBIC_VERSION_PATCH)

namespace rcubic {
/// Library version, "MAJOR.MINOR.PATCH", as in the CMake package.
inline constexpr const char* version = RCUBIC_VERSION_STRING;
}  // namespace rcubic
