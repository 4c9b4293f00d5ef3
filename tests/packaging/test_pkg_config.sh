#!/usr/bin/env bash
# pkg-config on the unpacked .deb (<deb work dir>/root, left by consumer_deb): the .pc files say
# prefix=${pcfiledir}/../.., so PKG_CONFIG_PATH alone points them at the unpacked tree (no
# --define-variable). Checks the versions and flags, then compiles the one-file program
# tests/consumer/main.cpp with
#   <c++> main.cpp $(pkg-config --cflags --libs rcubic-cvode)
# and runs it, and tests/consumer/planner.cpp with $(pkg-config --cflags --libs rcubic-precompiled).
# usage: test_pkg_config.sh <deb work dir> <rcubic source> <version> <c++>
set -euo pipefail
work=$1 src=$2 version=$3 cxx=$4
fail() { echo "FAIL: $*"; exit 1; }
root=$work/root
[ -f "$root/usr/share/pkgconfig/rcubic.pc" ] || fail "no unpacked package in $root (consumer_deb)"
export PKG_CONFIG_PATH=$root/usr/share/pkgconfig

for pc in rcubic rcubic-cvode rcubic-precompiled; do
  v=$(pkg-config --modversion "$pc")
  [ "$v" = "$version" ] || fail "$pc.pc has version '$v', expected '$version'"
done
prefix=$(pkg-config --variable=prefix rcubic)
[ "$(cd "$prefix" && pwd -P)" = "$(cd "$root/usr" && pwd -P)" ] ||
  fail "rcubic.pc prefix '$prefix' is not the unpacked $root/usr"

cflags=$(pkg-config --cflags rcubic)
echo "pkg-config --cflags rcubic: $cflags"
grep -q -- "-std=c++20" <<<"$cflags" || fail "no -std=c++20"
grep -q -- "-I$(pkg-config --variable=includedir eigen3)" <<<"$cflags" || fail "no Eigen include"
grep -q -- "-I$prefix/include" <<<"$cflags" || fail "no -I of the unpacked headers"
[ -z "$(pkg-config --libs rcubic)" ] || fail "the header-only core has libraries: $(pkg-config --libs rcubic)"
flags=$(pkg-config --cflags --libs rcubic-cvode)
echo "pkg-config --cflags --libs rcubic-cvode: $flags"

# shellcheck disable=SC2086  # the flags are meant to be split
"$cxx" -O2 "$src/tests/consumer/main.cpp" $flags -o "$work/pkg_config_consumer"
"$work/pkg_config_consumer"
echo "PASS: g++ main.cpp \$(pkg-config --cflags --libs rcubic-cvode)"

flags=$(pkg-config --cflags --libs rcubic-precompiled)
echo "pkg-config --cflags --libs rcubic-precompiled: $flags"
grep -q -- "-DRCUBIC_PRECOMPILED=1" <<<"$flags" || fail "no -DRCUBIC_PRECOMPILED=1"
grep -q -- "-L$prefix/lib" <<<"$flags" || fail "no -L of the unpacked library directory"
# shellcheck disable=SC2086  # the flags are meant to be split
"$cxx" -O2 "$src/tests/consumer/planner.cpp" $flags -o "$work/pkg_config_planner"
"$work/pkg_config_planner"
echo "PASS: g++ planner.cpp \$(pkg-config --cflags --libs rcubic-precompiled)"
