#!/usr/bin/env bash
# rcubic-spline with positions in the keys (a pose spline), from outside:
#  - the position columns against scipy's CubicSpline of the same keys (natural, clamped with
#    --v0/--v1, periodic) when /usr/bin/python3 has scipy, and the attitude columns equal to
#    the same keys without positions;
#  - --max-speed / --max-linear-accel (with --max-rate) against the maxima of the printed
#    samples and the exact maxima of the summary line, uniform and per segment;
#  - --knots-out with positions read back (the same table);
#  - --optimise-times with --length-scale: J (energy=, with the same rho) lower than at the given
#    times, t_0, t_n and the keyframes kept, an optimum the tool reproduces from its own
#    --knots-out, and rho moving the times (the times against PoseSpline.optimise_times:
#    python/tests/test_pose.py);
#  - the new options' bad values and keys without positions: exit 2, one stderr line, nothing
#    on stdout.
# usage: test_rcubic_spline_pose.sh <rcubic-spline>
set -u
tool=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }

cat >"$tmp/keys.csv" <<'EOF2'
t,qw,qx,qy,qz,px,py,pz
2,1,0,0,0,0,0,0
3,0.8775825618903728,0.479425538604203,0,0,1,0.5,0
4,0.5,0.5,0.5,0.5,2,2,0.5
5,0,0,1,0,2.5,3,1.5
6.5,-0.5,0.5,0.5,-0.5,4,3,1
EOF2
cut -d, -f1-5 "$tmp/keys.csv" >"$tmp/att.csv"
cat >"$tmp/loop.csv" <<'EOF2'
t,qw,qx,qy,qz,px,py,pz
0,1,0,0,0,0,0,0
1,0.8775825618903728,0.479425538604203,0,0,1,0.5,0
2.5,0.5,0.5,0.5,0.5,2,2,0.5
3,0,0,1,0,2.5,3,1.5
4,1,0,0,0,0,0,0
EOF2

num='[0-9.e+-]+'
line="^energy=$num iterations=[0-9]+ residual=$num duration=$num max_rate=$num max_accel=$num opt_iterations=[0-9]+ retime_iterations=[0-9]+ max_speed=$num max_linear_accel=$num\$"
run_ok() {  # label, output file, arguments...
  local label=$1 out=$2
  shift 2
  if "$tool" "$@" >"$out" 2>"$out.err"; then
    [ "$(wc -l <"$out.err")" -eq 1 ] || fail "$label: stderr has $(wc -l <"$out.err") lines"
    grep -Eq "$line" "$out.err" || fail "$label: stderr line '$(cat "$out.err")'"
    return 0
  fi
  fail "$label: exit status $?: $(cat "$out.err")"
  return 1
}
run_bad() {  # label, expected message part, arguments...
  local label=$1 msg=$2
  shift 2
  "$tool" "$@" >"$tmp/bad" 2>"$tmp/bad.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$label: exit status $rc, expected 2"
  [ ! -s "$tmp/bad" ] || fail "$label: output on stdout"
  [ "$(wc -l <"$tmp/bad.err")" -eq 1 ] || fail "$label: stderr has $(wc -l <"$tmp/bad.err") lines"
  grep -q -- "$msg" "$tmp/bad.err" || fail "$label: message '$(cat "$tmp/bad.err")' lacks '$msg'"
}
field() { tr ' ' '\n' <"$1.err" | sed -n "s/^$2=//p"; }
max_norm() { awk -F, -v c="$2" 'NR > 1 { n = sqrt($c ^ 2 + $(c + 1) ^ 2 + $(c + 2) ^ 2); if (n > m) m = n }
  END { printf "%.17g", m }' "$1"; }
times="2:0.005:6.5"

"$tool" --help >"$tmp/help" 2>&1 || fail "--help: exit status $?"
for opt in --v0 --v1 --max-speed --max-linear-accel --length-scale px,py,pz max_speed= max_linear_accel=; do
  grep -q -- "$opt" "$tmp/help" || fail "--help does not mention $opt"
done

# --- the table: header, attitude columns as without positions ------------------------------
run_ok "natural" "$tmp/nat" --keys "$tmp/keys.csv" --bc natural --times "$times" || exit 1
head -1 "$tmp/nat" | grep -qx 't,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3,j1,j2,j3,px,py,pz,dpx,dpy,dpz,ddpx,ddpy,ddpz' ||
  fail "header: $(head -1 "$tmp/nat")"
"$tool" --keys "$tmp/att.csv" --bc natural --times "$times" >"$tmp/att" 2>/dev/null || fail "attitude alone"
cmp -s <(cut -d, -f1-14 "$tmp/nat") "$tmp/att" || fail "the attitude columns differ from the keys without positions"

# --- the positions against scipy's CubicSpline ----------------------------------------------
if /usr/bin/python3 -c 'import scipy' 2>/dev/null; then
  run_ok "clamped" "$tmp/cl" --keys "$tmp/keys.csv" --bc clamped --w0 0.1,0,0 --v0 1,0,0 \
    --v1 0,0.5,-0.5 --times "$times"
  run_ok "linear clamp only" "$tmp/cv" --keys "$tmp/keys.csv" --bc clamped-natural --v0 1,0,0 \
    --times "$times"
  run_ok "periodic" "$tmp/per" --keys "$tmp/loop.csv" --bc periodic --times 0:0.005:4
  for spec in "nat keys natural" "cl keys clamped" "cv keys cv" "per loop periodic"; do
    set -- $spec
    /usr/bin/python3 - "$tmp/$1" "$tmp/$2.csv" "$3" <<'PY' || fail "$1: positions differ from scipy's CubicSpline"
import sys
import numpy as np
from scipy.interpolate import CubicSpline
table = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
keys = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
bc = {"natural": "natural", "periodic": "periodic",
      "clamped": ((1, [1.0, 0.0, 0.0]), (1, [0.0, 0.5, -0.5])),
      "cv": ((1, [1.0, 0.0, 0.0]), (2, [0.0, 0.0, 0.0]))}[sys.argv[3]]
s = CubicSpline(keys[:, 0], keys[:, 5:8], bc_type=bc)
t = table[:, 0]
err = max(np.abs(table[:, 14 + 3 * k:17 + 3 * k] - s(t, k)).max() for k in range(3))
print(f"{sys.argv[3]}: positions within {err:.2g} of scipy")
sys.exit(0 if err <= 1e-13 else 1)  # measured: at most 5.3e-15 (periodic)
PY
  done
  # the clamped attitude is the attitude spline clamped alone
  "$tool" --keys "$tmp/att.csv" --bc clamped-natural --w0 0.1,0,0 --times "$times" >"$tmp/att_cl" 2>/dev/null ||
    fail "attitude alone, clamped"
  cmp -s <(cut -d, -f1-14 "$tmp/cl") "$tmp/att_cl" || fail "clamped: attitude columns differ"
else
  echo "scipy not found: the scipy comparison is skipped"
fi

# --- retiming to linear and angular limits --------------------------------------------------
S=1.2 L=0.8 W=1.0
for method in uniform segments; do
  run_ok "retime $method" "$tmp/r_$method" --keys "$tmp/keys.csv" --bc natural --samples 9001 \
    --max-speed $S --max-linear-accel $L --max-rate $W --retime $method || continue
  for spec in "18 max_speed $S" "21 max_linear_accel $L" "6 max_rate $W"; do
    set -- $spec
    sampled=$(max_norm "$tmp/r_$method" "$1")
    exact=$(field "$tmp/r_$method" "$2")
    le "$exact" "$(awk -v l="$3" 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" ||
      fail "$method: $2=$exact above the limit $3"
    le "$sampled" "$(awk -v e="$exact" 'BEGIN { printf "%.17g", e * (1 + 1e-9) }')" ||
      fail "$method: sampled $2 $sampled above the exact $exact"
  done
  awk -F, 'NR == 2 && $1 != 2 { exit 1 }' "$tmp/r_$method" || fail "$method: t_0 not kept"
  echo "retime $method: $(cat "$tmp/r_$method.err")"
done
Tu=$(field "$tmp/r_uniform" duration) Ts=$(field "$tmp/r_segments" duration)
le "$Ts" "$(awk -v u="$Tu" 'BEGIN { printf "%.17g", u * (1 + 1e-12) }')" || fail "segments ($Ts) longer than uniform ($Tu)"

# --- --knots-out with positions, read back --------------------------------------------------
run_ok "knots-out" "$tmp/k1" --keys "$tmp/keys.csv" --bc natural --samples 50 --max-speed $S \
  --retime uniform --knots-out "$tmp/knots.csv"
head -1 "$tmp/knots.csv" | grep -qx 't,qw,qx,qy,qz,px,py,pz' || fail "--knots-out header"
run_ok "knots read back" "$tmp/k2" --keys "$tmp/knots.csv" --bc natural --samples 50
# the same keyframes solved again from a cold start: the same table to the solve's tolerance,
# the positions (an exact linear solve) to rounding
d=$(paste -d, "$tmp/k1" "$tmp/k2" | awk -F, 'NR > 1 { for (i = 1; i <= 23; i++) { d = $i - $(i + 23);
  if (d < 0) d = -d; if (i >= 15 && d > p) p = d; if (d > m) m = d } } END { printf "%.3g %.3g", m + 0, p + 0 }')
set -- $d
le "$1" 1e-9 || fail "--knots-out read back: tables differ by $1"
le "$2" 1e-12 || fail "--knots-out read back: positions differ by $2"

# --- --optimise-times with positions ---------------------------------------------------------
# The knots of the two parts move together to minimise J = J_att + J_pos / rho^2; energy= is that
# J with the same rho, so a run at the given times is the "before".
for rho in 1 0.3; do
  run_ok "J at the given times, rho=$rho" "$tmp/g_$rho" --keys "$tmp/keys.csv" --bc natural \
    --samples 5 --length-scale $rho || continue
  run_ok "optimise-times rho=$rho" "$tmp/o_$rho" --keys "$tmp/keys.csv" --bc natural --samples 5 \
    --length-scale $rho --optimise-times --knots-out "$tmp/ko_$rho.csv" || continue
  J0=$(field "$tmp/g_$rho" energy) J1=$(field "$tmp/o_$rho" energy)
  awk -v a="$J1" -v b="$J0" 'BEGIN { exit !(a < b) }' || fail "rho=$rho: J $J1 not below $J0"
  [ "$(field "$tmp/o_$rho" opt_iterations)" -ge 1 ] || fail "rho=$rho: no optimisation iteration"
  # t_0 and t_n exact; rotations (to the 17 digits written) and positions kept
  d=$(paste -d, "$tmp/keys.csv" "$tmp/ko_$rho.csv" | awk -F, 'NR > 1 { for (i = 2; i <= 8; i++) {
    d = $i - $(i + 8); if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.3g", m + 0 }')
  le "$d" 1e-15 || fail "rho=$rho: keyframes changed by $d"
  awk -F, 'NR == 2 && $1 != 2 { exit 1 } NR == 6 && $1 != 6.5 { exit 1 }' "$tmp/ko_$rho.csv" ||
    fail "rho=$rho: t_0 or t_n changed"
  # an optimum: optimising again from the written knots moves no time by more than 1e-7
  run_ok "re-optimise rho=$rho" "$tmp/o2_$rho" --keys "$tmp/ko_$rho.csv" --bc natural --samples 5 \
    --length-scale $rho --optimise-times --knots-out "$tmp/ko2_$rho.csv" || continue
  d=$(paste -d, "$tmp/ko_$rho.csv" "$tmp/ko2_$rho.csv" | awk -F, 'NR > 1 { d = $1 - $9; if (d < 0) d = -d;
    if (d > m) m = d } END { printf "%.3g", m + 0 }')
  le "$d" 1e-7 || fail "rho=$rho: re-optimising moved a knot by $d"
  echo "optimise-times rho=$rho: J $J0 -> $J1, $(field "$tmp/o_$rho" opt_iterations) iterations"
done
d=$(paste -d, "$tmp/ko_1.csv" "$tmp/ko_0.3.csv" | awk -F, 'NR > 1 { d = $1 - $9; if (d < 0) d = -d;
  if (d > m) m = d } END { printf "%.3g", m + 0 }')
le 1e-2 "$d" || fail "rho 1 and 0.3 give knot times within $d (rho does not matter?)"

# --- bad input --------------------------------------------------------------------------------
run_bad "--v0 without positions" "needs positions" --keys "$tmp/att.csv" --bc clamped --w0 0,0,0 \
  --w1 0,0,0 --v0 1,0,0 --samples 5
run_bad "--max-speed without positions" "needs positions" --keys "$tmp/att.csv" --bc natural \
  --max-speed 1 --samples 5
run_bad "--v1 at a natural end" "only valid with a clamped end" --keys "$tmp/keys.csv" \
  --bc natural --v1 1,0,0 --samples 5
run_bad "bad --max-speed" "--max-speed" --keys "$tmp/keys.csv" --bc natural --max-speed -1 --samples 5
run_bad "bad --max-linear-accel" "--max-linear-accel" --keys "$tmp/keys.csv" --bc natural \
  --max-linear-accel nan --samples 5
run_bad "bad --v0" "--v0" --keys "$tmp/keys.csv" --bc clamped --v0 1,2 --v1 0,0,0 --samples 5
run_bad "--length-scale without positions" "needs positions" --keys "$tmp/att.csv" --bc natural \
  --length-scale 2 --optimise-times --samples 5
run_bad "bad --length-scale" "--length-scale" --keys "$tmp/keys.csv" --bc natural \
  --length-scale 0 --optimise-times --samples 5
sed '3s/,0.5,0$/,nan,0/' "$tmp/keys.csv" >"$tmp/nan.csv"
run_bad "non-finite position" "not a finite number" --keys "$tmp/nan.csv" --bc natural --samples 5
sed '6s/,0,0,0$/,0,0,1/' "$tmp/loop.csv" >"$tmp/open.csv"
run_bad "periodic, positions differ" "first and last positions" --keys "$tmp/open.csv" --bc periodic --samples 5
sed '3s/,0$//' "$tmp/keys.csv" >"$tmp/short.csv"
run_bad "a row without pz" "expected 8 fields" --keys "$tmp/short.csv" --bc natural --samples 5

if [ $failures -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "all rcubic-spline pose checks passed"
