#!/usr/bin/env bash
# Two measurements of compile cost, each alternating its translation units in every round so that
# machine load affects all alike, printing medians and the ratio of medians:
#
#   bench/compile_time.sh [rounds]           front-end cost of including rcubic, against
#                                            Eigen/Dense (issue 10, part 3; below)
#   bench/compile_time.sh planner [rounds]   bench/planner_unit.cpp (a spline, its exact extrema,
#                                            retiming, knot-time optimisation, sampling) compiled
#                                            at -O2 header-only and with -DRCUBIC_PRECOMPILED
#                                            (rcubic::precompiled): wall and CPU seconds, peak
#                                            memory. With RCUBIC_PRECOMPILED_LIB=<path of
#                                            librcubic_precompiled.a> both objects are also linked
#                                            and run, and their outputs must agree.
#
# Front-end cost:
# Times `$CXX -std=c++20 -fsyntax-only` of one-line translation units, alternating them in
# each round so that machine load affects all alike, and prints the median of the rounds and
# the ratio of medians. Peak memory (GNU time's %M) is printed for the last round.
#
#   bench/compile_time.sh [rounds]     (default 5; CXX=clang++ to change; RCUBIC_INCLUDE=<dir>
#                                       to time another checkout's headers)
#
# Eigen's include directory is taken from EIGEN3_INCLUDE_DIR, or /usr/include/eigen3.
set -euo pipefail
mode=frontend
if [ "${1:-}" = planner ]; then
  mode=planner
  shift
fi
rounds=${1:-5}
cxx=${CXX:-g++}
here=$(cd "$(dirname "$0")" && pwd)
include=${RCUBIC_INCLUDE:-$here/../include}
eigen=${EIGEN3_INCLUDE_DIR:-/usr/include/eigen3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { tr ' ' '\n' <<<"$1" | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

if [ "$mode" = planner ]; then
  declare -A flags=([header_only]='' [precompiled]='-DRCUBIC_PRECOMPILED=1')
  order=(header_only precompiled)
  declare -A wall cpu mem
  for ((r = 0; r < rounds; ++r)); do
    for tu in "${order[@]}"; do
      # shellcheck disable=SC2086  # the flags are meant to be split
      out=$( { /usr/bin/time -f '%e %U %S %M' "$cxx" -std=c++20 -O2 -DNDEBUG ${flags[$tu]} \
               -I"$include" -I"$eigen" -c "$here/planner_unit.cpp" -o "$work/$tu.o"; } 2>&1 |
             tail -n 1)
      read -r e u s m <<<"$out"
      wall[$tu]+="$e "
      cpu[$tu]+="$(awk -v u="$u" -v s="$s" 'BEGIN {print u + s}') "
      mem[$tu]+="$(awk -v k="$m" 'BEGIN {print k / 1024}') "
    done
  done
  base_wall=$(median "${wall[header_only]}") base_cpu=$(median "${cpu[header_only]}")
  printf '%-12s %12s %8s %12s %8s %14s\n' unit 'median wall' ratio 'median cpu' ratio 'median peak MB'
  for tu in "${order[@]}"; do
    w=$(median "${wall[$tu]}") c=$(median "${cpu[$tu]}") m=$(median "${mem[$tu]}")
    printf '%-12s %10.2f s %8.3f %10.2f s %8.3f %14.0f\n' "$tu" "$w" \
      "$(awk -v a="$w" -v b="$base_wall" 'BEGIN {print a / b}')" "$c" \
      "$(awk -v a="$c" -v b="$base_cpu" 'BEGIN {print a / b}')" "$m"
  done
  echo "($cxx -std=c++20 -O2 -DNDEBUG -c bench/planner_unit.cpp, $rounds rounds; each round compiles the two in turn)"
  if [ -n "${RCUBIC_PRECOMPILED_LIB:-}" ]; then
    "$cxx" "$work/header_only.o" -o "$work/header_only" -pthread
    "$cxx" "$work/precompiled.o" "$RCUBIC_PRECOMPILED_LIB" -o "$work/precompiled" -pthread
    "$work/header_only" >"$work/header_only.txt"
    "$work/precompiled" >"$work/precompiled.txt"
    cmp -s "$work/header_only.txt" "$work/precompiled.txt" ||
      { echo "FAIL: the two planners printed different results"; diff "$work/header_only.txt" "$work/precompiled.txt"; exit 1; }
    echo "linked and ran both (with $RCUBIC_PRECOMPILED_LIB): the same output"
  fi
  exit 0
fi

declare -A header=(
  [eigen_dense]='<Eigen/Dense>'
  [rcubic]='<rcubic/rcubic.hpp>'
  [spline]='<rcubic/spline.hpp>'
)
order=(eigen_dense rcubic spline)
for tu in "${order[@]}"; do
  echo "#include ${header[$tu]}" > "$work/$tu.cpp"
done

declare -A times mem
for ((r = 0; r < rounds; ++r)); do
  for tu in "${order[@]}"; do
    out=$( { /usr/bin/time -f '%e %M' "$cxx" -std=c++20 -fsyntax-only -I"$include" -I"$eigen" \
             "$work/$tu.cpp"; } 2>&1 | tail -n 1)
    times[$tu]+="${out%% *} "
    mem[$tu]=${out##* }
  done
done

base=$(median "${times[eigen_dense]}")
printf '%-12s %-22s %10s %8s %10s\n' tu header 'median s' ratio 'peak MB'
for tu in "${order[@]}"; do
  m=$(median "${times[$tu]}")
  printf '%-12s %-22s %10.2f %8.2f %10.0f\n' "$tu" "${header[$tu]}" "$m" \
    "$(awk -v a="$m" -v b="$base" 'BEGIN {print a / b}')" "$(awk -v k="${mem[$tu]}" 'BEGIN {print k / 1024}')"
done
echo "($cxx, $rounds rounds; each round compiles the three in turn)"
