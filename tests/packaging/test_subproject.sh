#!/usr/bin/env bash
# rcubic as a subproject of tests/consumer/subproject (add_subdirectory or FetchContent from
# the local source tree): configure (which checks the targets and flags, see its
# CMakeLists.txt), build, run the consumer and the rcubic::precompiled one, then check that
#  - their compile lines carry none of rcubic's warning flags;
#  - cmake --install of the parent installs only the parent's own program (rcubic's install
#    rules are off in a subproject).
# usage: test_subproject.sh <add_subdirectory|FetchContent> <rcubic source> <work dir> <c++>
set -euo pipefail
via=$1 src=$2 work=$3 cxx=$4
rm -rf "$work"
"${CMAKE:-cmake}" -S "$src/tests/consumer/subproject" -B "$work/build" -DRCUBIC_VIA="$via" \
  -DRCUBIC_SOURCE_DIR="$src" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release
"${CMAKE:-cmake}" --build "$work/build"
"$work/build/consumer"
"$work/build/consumer_precompiled"

compile_line=$(grep '"command"' "$work/build/compile_commands.json" | grep -E '(main|planner)\.cpp')
for flag in -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror; do
  if grep -q -- "$flag" <<<"$compile_line"; then
    echo "FAIL: rcubic's $flag leaked into the parent's compile line: $compile_line"
    exit 1
  fi
done

"${CMAKE:-cmake}" --install "$work/build" --prefix "$work/prefix"
installed=$(cd "$work/prefix" && find . -type f | sort)
if [ "$installed" != "./bin/consumer" ]; then
  echo "FAIL: the parent's install also installed rcubic files:"
  echo "$installed"
  exit 1
fi
echo "PASS: rcubic via $via"
