#!/usr/bin/env bash
# The Debian package: cpack -G DEB from the build tree, then, on the package alone,
#  - its control fields: Package rcubic, Version = the version CMake read from
#    include/rcubic/version.hpp, Depends naming libeigen3-dev and (cvode) libsundials-dev;
#  - its contents (dpkg-deb -c): headers, CMake package, rcubic.pc, rcubic-cvode.pc,
#    rcubic-precompiled.pc and the library rcubic_precompiled, tools;
#  - dpkg-deb -x into <work>/root, and the tests/consumer find_package project configured with
#    CMAKE_PREFIX_PATH=<work>/root/usr (package registry off; rcubic_DIR must be inside the
#    unpacked tree), built and run (consumer and consumer_precompiled);
#  - the unpacked tools print "<tool> <version>" for --version;
#  - the package without SUNDIALS, tools and precompiled library (see the end) is _all and
#    depends on Eigen alone.
# The unpacked tree is kept for consumer_pkg_config (ctest fixture rcubic_deb).
# usage: test_deb.sh <rcubic build dir> <rcubic source> <version> <work dir> <c++>
set -euo pipefail
build=$1 src=$2 version=$3 work=$4 cxx=$5
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
# In the build tree, as a user would run it (CPackConfig.cmake is found in the current dir).
(cd "$build" && "${CPACK:-cpack}" -G DEB -B "$work/pkg")
deb=$work/pkg/rcubic_${version}_$(dpkg --print-architecture).deb
[ -f "$deb" ] || fail "no $deb (found: $(ls "$work/pkg"))"

echo "--- dpkg-deb -f $(basename "$deb")"
dpkg-deb -f "$deb" Package Version Architecture Depends
[ "$(dpkg-deb -f "$deb" Package)" = rcubic ] || fail "Package is not rcubic"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "Version is not $version"
depends=$(dpkg-deb -f "$deb" Depends)
for dep in libeigen3-dev libsundials-dev; do
  grep -Eq "(^|, )$dep( |,|$)" <<<"$depends" || fail "Depends lacks $dep: $depends"
done

echo "--- dpkg-deb -c $(basename "$deb")"
contents=$(dpkg-deb -c "$deb" | awk '{print $NF}')
echo "$contents"
for f in ./usr/include/rcubic/rcubic.hpp ./usr/include/rcubic/version.hpp \
         ./usr/include/rcubic/spline/detail/damped_newton.hpp \
         ./usr/share/cmake/rcubic/rcubicConfig.cmake \
         ./usr/share/cmake/rcubic/rcubicConfigVersion.cmake \
         ./usr/share/cmake/rcubic/rcubicTargets.cmake \
         ./usr/share/cmake/rcubic/rcubicCvodeTargets.cmake \
         ./usr/share/cmake/rcubic/rcubicPrecompiledTargets.cmake \
         ./usr/include/rcubic/precompiled/instantiations.hpp \
         ./usr/share/pkgconfig/rcubic.pc ./usr/share/pkgconfig/rcubic-cvode.pc \
         ./usr/share/pkgconfig/rcubic-precompiled.pc ./usr/lib/librcubic_precompiled.a \
         ./usr/bin/rcubic-eval ./usr/bin/rcubic-spline; do
  grep -qxF "$f" <<<"$contents" || fail "the package lacks $f"
done

dpkg-deb -x "$deb" "$work/root"
for tool in rcubic-eval rcubic-spline; do
  out=$("$work/root/usr/bin/$tool" --version)
  [ "$out" = "$tool $version" ] || fail "$tool --version printed '$out', expected '$tool $version'"
done

"${CMAKE:-cmake}" -S "$src/tests/consumer" -B "$work/consumer" \
  -DCMAKE_PREFIX_PATH="$work/root/usr" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DRCUBIC_EXPECTED_VERSION="$version" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release
grep -qxF "rcubic_DIR:PATH=$work/root/usr/share/cmake/rcubic" "$work/consumer/CMakeCache.txt" ||
  fail "the consumer did not find rcubic in the unpacked package: $(grep rcubic_DIR "$work/consumer/CMakeCache.txt")"
"${CMAKE:-cmake}" --build "$work/consumer"
"$work/consumer/consumer"
"$work/consumer/consumer_precompiled"
echo "PASS: $(basename "$deb")"

# The package without SUNDIALS: the same source configured with -DRCUBIC_WITH_CVODE=OFF,
# -DRCUBIC_BUILD_TOOLS=OFF and -DRCUBIC_BUILD_PRECOMPILED=OFF (nothing to compile) is
# rcubic_<version>_all.deb and depends on libeigen3-dev alone.
"${CMAKE:-cmake}" -S "$src" -B "$work/core-build" -DCMAKE_CXX_COMPILER="$cxx" \
  -DRCUBIC_WITH_CVODE=OFF -DRCUBIC_BUILD_TOOLS=OFF -DRCUBIC_BUILD_PRECOMPILED=OFF -DRCUBIC_BUILD_TESTS=OFF \
  -DRCUBIC_BUILD_EXAMPLES=OFF -DRCUBIC_BUILD_BENCHMARKS=OFF >/dev/null
(cd "$work/core-build" && "${CPACK:-cpack}" -G DEB -B "$work/core-pkg")
core_deb=$work/core-pkg/rcubic_${version}_all.deb
[ -f "$core_deb" ] || fail "no $core_deb (found: $(ls "$work/core-pkg"))"
echo "--- dpkg-deb -f $(basename "$core_deb")"
dpkg-deb -f "$core_deb" Architecture Depends
[ "$(dpkg-deb -f "$core_deb" Depends)" = "libeigen3-dev (>= 3.4)" ] ||
  fail "the core package's Depends is '$(dpkg-deb -f "$core_deb" Depends)'"
core_contents=$(dpkg-deb -c "$core_deb" | awk '{print $NF}')
grep -qxF ./usr/share/pkgconfig/rcubic.pc <<<"$core_contents" || fail "the core package lacks rcubic.pc"
for f in ./usr/share/pkgconfig/rcubic-cvode.pc ./usr/share/cmake/rcubic/rcubicCvodeTargets.cmake \
         ./usr/share/pkgconfig/rcubic-precompiled.pc ./usr/lib/librcubic_precompiled.a \
         ./usr/bin/rcubic-eval ./usr/bin/rcubic-spline; do
  ! grep -qxF "$f" <<<"$core_contents" || fail "the core package has $f"
done
echo "PASS: $(basename "$core_deb")"
