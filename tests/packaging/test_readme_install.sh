#!/usr/bin/env bash
# Runs the command block of README.md's "Install" section as written, from the source
# directory, with two substitutions (and nothing else): build/release -> <work>/build and
# "$HOME/.local" -> "<work>/prefix". Then checks the installed tree:
#  - the headers, the CMake and pkg-config package files and the library rcubic_precompiled are
#    there;
#  - both tools print "<tool> <version>" for --version;
#  - no tests, examples or benchmarks were configured in the build tree, and no Python module
#    was installed (the block switches it off);
#  - the tests/consumer find_package project finds rcubic in <work>/prefix, builds and runs
#    (consumer and consumer_precompiled).
# usage: test_readme_install.sh <rcubic source> <version> <work dir> <c++>
set -euo pipefail
src=$1 version=$2 work=$3 cxx=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"

# The first ```sh block after "## Install", up to the next "## " heading.
awk '/^## Install$/ {in_section = 1; next}
     in_section && /^## / {exit}
     in_section && /^```sh$/ {in_block = 1; next}
     in_block && /^```$/ {exit}
     in_block {print}' "$src/README.md" >"$work/readme_block.sh"
[ -s "$work/readme_block.sh" ] || fail "README.md has no \`\`\`sh block in its Install section"
grep -qF 'build/release' "$work/readme_block.sh" || fail "the Install block has no build/release"
grep -qF '"$HOME/.local"' "$work/readme_block.sh" || fail "the Install block has no \"\$HOME/.local\""
sed -e "s|build/release|$work/build|g" -e "s|\"\$HOME/.local\"|\"$work/prefix\"|g" \
  "$work/readme_block.sh" >"$work/install.sh"
echo "--- running (from $src):"
cat "$work/install.sh"
(cd "$src" && CXX=$cxx bash -euo pipefail "$work/install.sh")

prefix=$work/prefix
for f in include/rcubic/rcubic.hpp include/rcubic/version.hpp share/cmake/rcubic/rcubicConfig.cmake \
         share/cmake/rcubic/rcubicCvodeTargets.cmake share/pkgconfig/rcubic.pc \
         share/pkgconfig/rcubic-cvode.pc share/pkgconfig/rcubic-precompiled.pc \
         share/cmake/rcubic/rcubicPrecompiledTargets.cmake lib/librcubic_precompiled.a; do
  [ -f "$prefix/$f" ] || fail "not installed: $f"
done
for tool in rcubic-eval rcubic-spline; do
  out=$("$prefix/bin/$tool" --version)
  [ "$out" = "$tool $version" ] || fail "$tool --version printed '$out', expected '$tool $version'"
done
for dir in tests bench examples; do
  [ ! -e "$work/build/$dir" ] || fail "the Install recipe configured $dir/"
done
if compgen -G "$prefix/lib/python3*" >/dev/null; then
  fail "the Install recipe installed the Python module: $(ls -d "$prefix"/lib/python3*)"
fi

"${CMAKE:-cmake}" -S "$src/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DRCUBIC_EXPECTED_VERSION="$version" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release
grep -qxF "rcubic_DIR:PATH=$prefix/share/cmake/rcubic" "$work/consumer/CMakeCache.txt" ||
  fail "the consumer did not find rcubic in $prefix"
"${CMAKE:-cmake}" --build "$work/consumer"
"$work/consumer/consumer"
"$work/consumer/consumer_precompiled"
echo "PASS: README Install section"
