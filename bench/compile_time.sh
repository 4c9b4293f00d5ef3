#!/usr/bin/env bash
# Front-end cost of including rcubic, against Eigen/Dense (issue 10, part 3).
#
# Times `$CXX -std=c++20 -fsyntax-only` of one-line translation units, alternating them in
# each round so that machine load affects all alike, and prints the median of the rounds and
# the ratio of medians. Peak memory (GNU time's %M) is printed for the last round.
#
#   bench/compile_time.sh [rounds]     (default 5; CXX=clang++ to change; RCUBIC_INCLUDE=<dir>
#                                       to time another checkout's headers)
#
# Eigen's include directory is taken from EIGEN3_INCLUDE_DIR, or /usr/include/eigen3.
set -euo pipefail
rounds=${1:-5}
cxx=${CXX:-g++}
here=$(cd "$(dirname "$0")" && pwd)
include=${RCUBIC_INCLUDE:-$here/../include}
eigen=${EIGEN3_INCLUDE_DIR:-/usr/include/eigen3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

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

median() { tr ' ' '\n' <<<"$1" | grep -v '^$' | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
base=$(median "${times[eigen_dense]}")
printf '%-12s %-22s %10s %8s %10s\n' tu header 'median s' ratio 'peak MB'
for tu in "${order[@]}"; do
  m=$(median "${times[$tu]}")
  printf '%-12s %-22s %10.2f %8.2f %10.0f\n' "$tu" "${header[$tu]}" "$m" \
    "$(awk -v a="$m" -v b="$base" 'BEGIN {print a / b}')" "$(awk -v k="${mem[$tu]}" 'BEGIN {print k / 1024}')"
done
echo "($cxx, $rounds rounds; each round compiles the three in turn)"
