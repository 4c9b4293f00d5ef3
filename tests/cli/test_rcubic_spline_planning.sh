#!/usr/bin/env bash
# rcubic-spline's planning options, from outside: --max-rate/--max-accel/--retime,
# --optimise-times, --knots-out, --frame and --normalize, and the summary line's duration,
# max_rate, max_accel, opt_iterations and retime_iterations. Every effect is checked against a value the tool does not print
# itself:
#  - the limits against the maxima of the printed samples (brute force), the exact maxima
#    against the same samples (never below them, and within the sampling error of them);
#  - uniform retiming against the time scaling it must be (x_new(t_0 + k s) = x(t_0 + s),
#    V_new = V / k, V'_new = V' / k^2, J_new = J / k^3, clamped end V / k) and one limit
#    attained;
#  - segment retiming never longer than uniform, the limits respected by the samples, clamped
#    end velocities divided by the end intervals' factors;
#  - --knots-out by feeding it back (same table, same J);
#  - --optimise-times by perturbing each optimised interior knot by +-1e-3 of its interval
#    (J rises) and by t_0, t_n and the keyframe rotations kept;
#  - --frame world against x V, x V', x (V'' + V x V') computed here from the body columns and
#    the quaternion, and against central differences of the world columns;
#  - --normalize on scaled quaternions against the unit ones;
# and each new option's bad values: exit 2, one stderr line, nothing on stdout, no --knots-out
# file left behind.
# usage: test_rcubic_spline_planning.sh <rcubic-spline>
set -u
tool=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }

# Five keyframes starting at t_0 = 2 (so that "t_0 is kept" means something).
cat >"$tmp/keys.csv" <<'EOF'
t,qw,qx,qy,qz
2,1,0,0,0
3,0.8775825618903728,0.479425538604203,0,0
4,0.5,0.5,0.5,0.5
5,0,0,1,0
6.5,-0.5,0.5,0.5,-0.5
EOF
k=(--keys "$tmp/keys.csv")

num='[0-9.e+-]+'
success_line="^energy=$num iterations=[0-9]+ residual=$num duration=$num max_rate=$num max_accel=$num opt_iterations=[0-9]+ retime_iterations=[0-9]+\$"
run_ok() {  # label, output file, arguments...: runs, checks exit 0 and the stderr line
  local label=$1 out=$2
  shift 2
  if "$tool" "$@" >"$out" 2>"$out.err"; then
    [ "$(wc -l <"$out.err")" -eq 1 ] || fail "$label: stderr has $(wc -l <"$out.err") lines"
    grep -Eq "$success_line" "$out.err" || fail "$label: stderr line '$(cat "$out.err")'"
    return 0
  fi
  fail "$label: exit status $?: $(cat "$out.err")"
  return 1
}
field() { tr ' ' '\n' <"$1.err" | sed -n "s/^$2=//p"; }  # output file, summary field name
# max over rows of the norm of columns c..c+2
max_norm() { awk -F, -v c="$2" 'NR > 1 { n = sqrt($c ^ 2 + $(c + 1) ^ 2 + $(c + 2) ^ 2); if (n > m) m = n }
  END { printf "%.17g", m }' "$1"; }
# max over rows and columns 1..14 of |a - b| between two tables of the same shape
max_diff() { paste -d, "$1" "$2" | awk -F, 'NR > 1 { for (i = 1; i <= 14; i++) { d = $i - $(i + 14);
  if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.3g", m + 0 }'; }
rel() { awk -v a="$1" -v b="$2" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; printf "%.3g", d }'; }

# --help documents every option.
"$tool" --help >"$tmp/help" 2>&1 || fail "--help: exit status $?"
for opt in --normalize --optimise-times --max-rate --max-accel --retime --frame --knots-out \
  duration= max_rate= max_accel=; do
  grep -q -- "$opt" "$tmp/help" || fail "--help does not mention $opt"
done

# The spline as fitted: the exact maxima are >= every sample's and within sampling error of
# the largest (4501 samples over 4.5 time units, so that the knots, where |V'| has corners,
# are samples).
run_ok "plain" "$tmp/plain" "${k[@]}" --bc natural --samples 4501 || exit 1
for c in "6 max_rate" "9 max_accel"; do
  set -- $c
  sampled=$(max_norm "$tmp/plain" "$1")
  exact=$(field "$tmp/plain" "$2")
  le "$sampled" "$(awk -v e="$exact" 'BEGIN { printf "%.17g", e * (1 + 1e-12) }')" &&
    le "$(rel "$sampled" "$exact")" 1e-4 || fail "plain: $2=$exact against sampled $sampled"
done
T0=$(field "$tmp/plain" duration)
[ "$T0" = 4.5 ] || fail "plain: duration=$T0, expected 4.5"
echo "fitted: $(cat "$tmp/plain.err")"

# --- uniform retiming ------------------------------------------------------------------------
W=0.8
A=0.5
for spec in "rate --max-rate $W 6 max_rate $W" "accel --max-accel $A 9 max_accel $A"; do
  set -- $spec
  name=$1 opt=$2 val=$3 col=$4 key=$5 limit=$6
  run_ok "uniform $name" "$tmp/u_$name" "${k[@]}" --bc natural --samples 4501 "$opt" "$val" \
    --retime uniform || continue
  got=$(field "$tmp/u_$name" "$key")
  le "$(rel "$got" "$limit")" 1e-9 || fail "uniform $name: $key=$got, the limit $limit not attained"
  sampled=$(max_norm "$tmp/u_$name" "$col")
  le "$sampled" "$(awk -v l="$limit" 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" ||
    fail "uniform $name: sampled max $sampled above the limit $limit"
  awk -F, 'NR == 2 && $1 != 2 { exit 1 }' "$tmp/u_$name" || fail "uniform $name: t_0 not kept"
  # The time scaling: row i of both tables is the same fraction of the interval.
  kf=$(awk -v a="$(field "$tmp/u_$name" duration)" -v b="$T0" 'BEGIN { printf "%.17g", a / b }')
  d=$(paste -d, "$tmp/plain" "$tmp/u_$name" | awk -F, -v k="$kf" 'NR > 1 {
      for (i = 2; i <= 5; i++) { d = $i - $(i + 14); if (d < 0) d = -d; if (d > m) m = d }
      for (i = 6; i <= 8; i++) { d = $i - k * $(i + 14); if (d < 0) d = -d; if (d > m) m = d }
      for (i = 9; i <= 11; i++) { d = $i - k * k * $(i + 14); if (d < 0) d = -d; if (d > m) m = d }
      t = 2 + k * ($1 - 2) - $15; if (t < 0) t = -t; if (t > m) m = t }
      END { printf "%.3g", m + 0 }')
  le "$d" 1e-8 || fail "uniform $name: not the time scaling by k = $kf of the fitted spline (off by $d)"
  # J = int |V'|^2 dt scales by k^-4 k = k^-3.
  Jk=$(awk -v j="$(field "$tmp/u_$name" energy)" -v k="$kf" 'BEGIN { printf "%.17g", j * k ^ 3 }')
  le "$(rel "$Jk" "$(field "$tmp/plain" energy)")" 1e-8 || fail "uniform $name: J k^3 = $Jk, not the fitted J"
  echo "uniform $name: k = $kf, $(cat "$tmp/u_$name.err")"
done
# Both limits: one attained, the other respected.
if run_ok "uniform both" "$tmp/u_both" "${k[@]}" --bc natural --samples 4501 --max-rate $W \
  --max-accel $A --retime uniform; then
  r=$(field "$tmp/u_both" max_rate) a=$(field "$tmp/u_both" max_accel)
  { le "$(rel "$r" $W)" 1e-9 || le "$(rel "$a" $A)" 1e-9; } || fail "uniform both: no limit attained: $r $a"
  le "$r" "$(awk -v l=$W 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" &&
    le "$a" "$(awk -v l=$A 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" ||
    fail "uniform both: a limit exceeded: $r $a"
fi
# A clamped start velocity is divided by the factor: V_new(t_0) = w0 / k.
if run_ok "uniform clamped" "$tmp/u_cl" "${k[@]}" --bc clamped --w0 0.4,-0.2,0.1 --w1 0,0,0.3 \
  --samples 11 --max-rate $W --retime uniform; then
  kf=$(awk -v a="$(field "$tmp/u_cl" duration)" -v b="$T0" 'BEGIN { printf "%.17g", a / b }')
  d=$(awk -F, -v k="$kf" 'NR == 2 { a = $6 - 0.4 / k; b = $7 + 0.2 / k; c = $8 - 0.1 / k;
      printf "%.3g", sqrt(a * a + b * b + c * c) }' "$tmp/u_cl")
  le "$d" 1e-9 || fail "uniform clamped: V(t_0) is not w0 / k (k = $kf, off by $d)"
fi

# --- segment retiming (the default) ----------------------------------------------------------
for spec in "rate --max-rate $W" "accel --max-accel $A" "both --max-rate $W --max-accel $A"; do
  set -- $spec
  name=$1
  shift
  run_ok "segments $name" "$tmp/s_$name" "${k[@]}" --bc natural --samples 4501 "$@" || continue
  r=$(max_norm "$tmp/s_$name" 6) a=$(max_norm "$tmp/s_$name" 9)
  case $name in
    rate | both) le "$r" "$(awk -v l=$W 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" ||
      fail "segments $name: sampled max |w| $r above $W" ;;
  esac
  case $name in
    accel | both) le "$a" "$(awk -v l=$A 'BEGIN { printf "%.17g", l * (1 + 1e-9) }')" ||
      fail "segments $name: sampled max |a| $a above $A" ;;
  esac
  Ts=$(field "$tmp/s_$name" duration)
  Tu=$(field "$tmp/u_$name" duration)
  le "$Ts" "$Tu" || fail "segments $name: duration $Ts longer than uniform's $Tu"
  awk -F, 'NR == 2 && $1 != 2 { exit 1 }' "$tmp/s_$name" || fail "segments $name: t_0 not kept"
  echo "segments $name: duration $Ts (uniform $Tu), $(cat "$tmp/s_$name.err")"
done
# Clamped ends under segment retiming: V(t_0) = w0 / f_0 and V(t_n) = w1 / f_{n-1}, f_i the
# interval factors read from --knots-out.
if run_ok "segments clamped" "$tmp/s_cl" "${k[@]}" --bc clamped --w0 0.4,-0.2,0.1 --w1 0,0,0.3 \
  --samples 11 --max-rate $W --knots-out "$tmp/knots_cl.csv"; then
  f=$(paste -d, "$tmp/keys.csv" "$tmp/knots_cl.csv" | awk -F, '{ t[NR] = $1; u[NR] = $6 }
    END { printf "%.17g %.17g", (u[3] - u[2]) / (t[3] - t[2]), (u[NR] - u[NR - 1]) / (t[NR] - t[NR - 1]) }')
  set -- $f
  d=$(awk -F, -v f0="$1" -v fn="$2" 'NR == 2 { a = $6 - 0.4 / f0; b = $7 + 0.2 / f0; c = $8 - 0.1 / f0;
      s = sqrt(a * a + b * b + c * c) } END { a = $6; b = $7; c = $8 - 0.3 / fn;
      e = sqrt(a * a + b * b + c * c); printf "%.3g", (s > e ? s : e) }' "$tmp/s_cl")
  le "$d" 1e-9 || fail "segments clamped: end velocities are not w / f (factors $f, off by $d)"
  echo "segments clamped: interval factors at the ends $f"
fi
# --retime segments is the default.
run_ok "segments explicit" "$tmp/s_explicit" "${k[@]}" --bc natural --samples 4501 --max-rate $W \
  --retime segments && { cmp -s "$tmp/s_explicit" "$tmp/s_rate" || fail "--retime segments is not the default"; }

# --samples and --times refer to the new time axis.
Tu=$(field "$tmp/u_rate" duration)
end=$(awk -v t="$Tu" 'BEGIN { printf "%.17g", 2 + t }')
run_ok "times on the new axis" "$tmp/t_new" "${k[@]}" --bc natural --max-rate $W --retime uniform \
  --times "2,6.5,$end"
after=$(awk -v t="$Tu" 'BEGIN { printf "%.17g", 2 + t * 1.001 }')  # rejected below

# --- --knots-out: the keyframes used, fed back --------------------------------------------------
for spec in "segments --max-rate $W --max-accel $A" "optimised --optimise-times" \
  "optimised-retimed --optimise-times --max-rate $W"; do
  set -- $spec
  name=$1
  shift
  rm -f "$tmp/knots.csv"
  run_ok "knots-out $name" "$tmp/ko" "${k[@]}" --bc natural --samples 201 "$@" \
    --knots-out "$tmp/knots.csv" || continue
  [ -s "$tmp/knots.csv" ] || { fail "knots-out $name: no file"; continue; }
  head -n 1 "$tmp/knots.csv" | grep -qx 't,qw,qx,qy,qz' || fail "knots-out $name: header"
  [ "$(wc -l <"$tmp/knots.csv")" -eq 6 ] || fail "knots-out $name: $(wc -l <"$tmp/knots.csv") lines"
  # the same rotations (q up to sign), t_0 kept, t_n - t_0 the reported duration
  worst=$(awk -F, 'NR == FNR { if (FNR > 1) for (i = 2; i <= 5; i++) k[FNR, i] = $i; next }
    FNR > 1 { d1 = 0; d2 = 0; for (i = 2; i <= 5; i++) { a = $i - k[FNR, i]; b = $i + k[FNR, i];
      d1 += a * a; d2 += b * b } d = (d1 < d2 ? d1 : d2); if (d > w) w = d }
    END { printf "%.3g", sqrt(w) }' "$tmp/keys.csv" "$tmp/knots.csv")
  le "$worst" 1e-12 || fail "knots-out $name: rotations changed by $worst"
  awk -F, 'NR == 2 && $1 != 2 { exit 1 }' "$tmp/knots.csv" || fail "knots-out $name: t_0 changed"
  span=$(awk -F, 'NR == 2 { a = $1 } END { printf "%.17g", $1 - a }' "$tmp/knots.csv")
  le "$(rel "$span" "$(field "$tmp/ko" duration)")" 1e-15 || fail "knots-out $name: t_n - t_0 = $span"
  run_ok "knots-out $name fed back" "$tmp/fb" --keys "$tmp/knots.csv" --bc natural --samples 201 &&
    { d=$(max_diff "$tmp/ko" "$tmp/fb")
      le "$d" 1e-9 || fail "knots-out $name fed back: tables differ by $d"
      le "$(rel "$(field "$tmp/fb" energy)" "$(field "$tmp/ko" energy)")" 1e-9 ||
        fail "knots-out $name fed back: J $(field "$tmp/fb" energy) against $(field "$tmp/ko" energy)"; }
  cp "$tmp/knots.csv" "$tmp/knots_$name.csv"
  cp "$tmp/ko.err" "$tmp/ko_$name.err"
done

# --- --optimise-times -------------------------------------------------------------------------
J0=$(field "$tmp/plain" energy)
Jopt=$(sed -n 's/^energy=\([^ ]*\).*/\1/p' "$tmp/ko_optimised.err")
le "$Jopt" "$J0" && [ "$Jopt" != "$J0" ] || fail "--optimise-times: J $Jopt not below $J0"
awk -F, 'END { exit !($1 == 6.5) }' "$tmp/knots_optimised.csv" || fail "--optimise-times: t_n changed"
echo "--optimise-times: J $J0 -> $Jopt"
# Moving any interior knot by +-1e-3 of its shorter neighbouring interval raises J.
for row in 3 4 5; do
  for sign in -1 1; do
    awk -F, -v OFS=, -v r="$row" -v s="$sign" '{ t[NR] = $1; line[NR] = $0 }
      END { h = t[r + 1] - t[r]; g = t[r] - t[r - 1]; if (g < h) h = g
        for (i = 1; i <= NR; i++) { if (i == r) { $0 = line[i]; $1 = sprintf("%.17g", t[i] + s * 1e-3 * h); print }
          else print line[i] } }' "$tmp/knots_optimised.csv" >"$tmp/moved.csv"
    run_ok "moved knot $row by $sign" "$tmp/mv" --keys "$tmp/moved.csv" --bc natural --samples 2 &&
      { Jm=$(sed -n 's/^energy=\([^ ]*\).*/\1/p' "$tmp/mv.err")
        le "$Jopt" "$Jm" && [ "$Jm" != "$Jopt" ] || fail "moving knot $((row - 1)) by $sign e-3 lowered J: $Jm < $Jopt"; }
  done
done

# --- opt_iterations= and retime_iterations= on the summary line ---------------------------------
# 0 for what was not asked for; --optimise-times converges in at most 40 iterations (its
# solves are counted by the library: at least one), --retime segments in at least one solve;
# uniform retiming is not iterated.
count_is() {  # output file, field, low, high
  local v
  v=$(field "$1" "$2")
  [ -n "$v" ] && [ "$v" -ge "$3" ] && [ "$v" -le "$4" ] || fail "$1: $2=$v not in [$3, $4]"
}
count_is "$tmp/plain" opt_iterations 0 0
count_is "$tmp/plain" retime_iterations 0 0
count_is "$tmp/ko_optimised" opt_iterations 1 40
count_is "$tmp/ko_optimised" retime_iterations 0 0
count_is "$tmp/ko_optimised-retimed" opt_iterations 1 40
count_is "$tmp/ko_optimised-retimed" retime_iterations 1 500
count_is "$tmp/ko_segments" opt_iterations 0 0
count_is "$tmp/ko_segments" retime_iterations 1 500
count_is "$tmp/u_rate" retime_iterations 0 0
echo "summary counts: opt_iterations=$(field "$tmp/ko_optimised" opt_iterations)," \
  "retime_iterations=$(field "$tmp/ko_segments" retime_iterations)"

# --- --frame world ----------------------------------------------------------------------------
times=2,2.3,2.9999,3.0001,3.7,4.4,5.2,6.1,6.5
if run_ok "body" "$tmp/body" "${k[@]}" --bc clamped --w0 0.4,-0.2,0.1 --w1 0,0,0.3 --times $times &&
  run_ok "world" "$tmp/world" "${k[@]}" --bc clamped --w0 0.4,-0.2,0.1 --w1 0,0,0.3 --times $times \
    --frame world; then
  # omega = R(q) V, omega' = R(q) V', omega'' = R(q) (V'' + V x V'), R(q) v = v + 2 w (u x v)
  # + 2 u x (u x v) for q = (w, u).
  d=$(paste -d, "$tmp/body" "$tmp/world" | awk -F, '
    function rot(v1, v2, v3, i) { c1 = y * v3 - z * v2; c2 = z * v1 - x * v3; c3 = x * v2 - y * v1
      r[1] = v1 + 2 * (w * c1 + y * c3 - z * c2); r[2] = v2 + 2 * (w * c2 + z * c1 - x * c3)
      r[3] = v3 + 2 * (w * c3 + x * c2 - y * c1)
      for (j = 1; j <= 3; j++) { e = r[j] - $(i + j - 1); if (e < 0) e = -e; if (e > m) m = e } }
    NR > 1 { w = $2; x = $3; y = $4; z = $5
      for (i = 1; i <= 5; i++) { e = $i - $(i + 14); if (e < 0) e = -e; if (e > m) m = e }
      rot($6, $7, $8, 20); rot($9, $10, $11, 23)
      rot($12 + $7 * $11 - $8 * $10, $13 + $8 * $9 - $6 * $11, $14 + $6 * $10 - $7 * $9, 26) }
    END { printf "%.3g", m + 0 }')
  le "$d" 1e-12 || fail "--frame world: columns differ from x V, x V', x (V'' + V x V') by $d"
  echo "--frame world: off x V, x V', x (V'' + V x V') by $d"
fi
# Central differences of the world columns (h = 1e-5, inside segments): omega' and omega''.
for t in 2.3 3.7 5.2 6.1; do
  run_ok "world fd $t" "$tmp/fd" "${k[@]}" --bc clamped --w0 0.4,-0.2,0.1 --w1 0,0,0.3 --frame world \
    --times "$(awk -v t="$t" 'BEGIN { printf "%.17g,%.17g,%.17g", t - 1e-5, t, t + 1e-5 }')" || continue
  d=$(awk -F, 'NR > 1 { for (i = 6; i <= 14; i++) v[NR, i] = $i; t[NR] = $1 }
    END { h = t[4] - t[2]; for (i = 6; i <= 11; i++) { e = (v[4, i] - v[2, i]) / h - v[3, i + 3];
      if (e < 0) e = -e; if (e > m) m = e } printf "%.3g", m }' "$tmp/fd")
  le "$d" 1e-7 || fail "--frame world at $t: omega', omega'' off the central differences by $d"
done

# --- --normalize ------------------------------------------------------------------------------
awk -F, 'NR == 1 { print; next } { s = (NR % 2 ? 3 : 0.25)
  printf "%s,%.17g,%.17g,%.17g,%.17g\n", $1, $2 * s, $3 * s, $4 * s, $5 * s }' \
  "$tmp/keys.csv" >"$tmp/scaled.csv"
run_ok "unit" "$tmp/unit" "${k[@]}" --bc natural --samples 101 &&
  run_ok "normalized" "$tmp/norm" --keys "$tmp/scaled.csv" --bc natural --samples 101 --normalize &&
  { d=$(max_diff "$tmp/unit" "$tmp/norm"); le "$d" 1e-12 || fail "--normalize: off the unit keys by $d"; }
run_ok "normalize on unit keys" "$tmp/norm_unit" "${k[@]}" --bc natural --samples 101 --normalize &&
  { cmp -s "$tmp/unit" "$tmp/norm_unit" || fail "--normalize changed unit keys"; }
# Quaternions so large that |q|^2 overflows (1e200) or so small that it underflows (1e-200).
awk -F, 'NR == 1 { print; next } { s = (NR % 2 ? 1e200 : 1e-200)
  printf "%s,%.17g,%.17g,%.17g,%.17g\n", $1, $2 * s, $3 * s, $4 * s, $5 * s }' \
  "$tmp/keys.csv" >"$tmp/huge.csv"
run_ok "normalized huge and tiny" "$tmp/norm_huge" --keys "$tmp/huge.csv" --bc natural --samples 101 \
  --normalize && { d=$(max_diff "$tmp/unit" "$tmp/norm_huge")
  le "$d" 1e-12 || fail "--normalize: huge and tiny keys off the unit ones by $d"; }

# --- bad input: exit 2, one line, no stdout, no --knots-out file -------------------------------
expect_error() {
  local label=$1
  shift
  rm -f "$tmp/k_out.csv"
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$label: exit status $rc, expected 2"
  [ -s "$tmp/out" ] && fail "$label: wrote to stdout"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$label: $(wc -l <"$tmp/err") stderr lines"
  grep -q '^rcubic-spline: ' "$tmp/err" || fail "$label: stderr does not start with 'rcubic-spline: '"
  [ -e "$tmp/k_out.csv" ] && fail "$label: left a --knots-out file"
  return 0
}
ok=("${k[@]}" --bc natural --samples 3 --knots-out "$tmp/k_out.csv")
for opt in --max-rate --max-accel; do
  for bad in 0 -1 abc nan inf 1e999 ''; do
    expect_error "$opt '$bad'" "${ok[@]}" "$opt" "$bad"
  done
done
expect_error "--retime without a limit" "${ok[@]}" --retime uniform
grep -q 'needs --max-rate' "$tmp/err" || fail "--retime without a limit: message $(cat "$tmp/err")"
expect_error "--retime segments without a limit" "${ok[@]}" --retime segments
expect_error "--retime bogus" "${ok[@]}" --max-rate 1 --retime fast
expect_error "--frame bogus" "${ok[@]}" --frame inertial
expect_error "--normalize with a value" "${ok[@]}" --normalize=yes
expect_error "--optimise-times with a value" "${ok[@]}" --optimise-times=1
expect_error "--optimise-times twice" "${ok[@]}" --optimise-times --optimise-times
expect_error "--knots-out empty" "${k[@]}" --bc natural --samples 3 --knots-out ''
expect_error "--knots-out unwritable" "${k[@]}" --bc natural --samples 3 --knots-out "$tmp/no/such/dir.csv"
expect_error "--knots-out a directory" "${k[@]}" --bc natural --samples 3 --knots-out "$tmp"
expect_error "--knots-out and bad --times" "${k[@]}" --bc natural --times 3,2.5 --max-rate 1 \
  --knots-out "$tmp/k_out.csv"
expect_error "a time after the retimed t_n" "${k[@]}" --bc natural --max-rate $W --retime uniform \
  --times "2,$after" --knots-out "$tmp/k_out.csv"
grep -q 'retimed keyframe range' "$tmp/err" || fail "a time after the retimed t_n: message $(cat "$tmp/err")"
expect_error "--knots-out and times outside" "${k[@]}" --bc natural --times 2,7 --knots-out "$tmp/k_out.csv"
awk -F, 'BEGIN { print "t,qw,qx,qy,qz" } NR > 1 { print $1 ",1,0,0,0" }' "$tmp/keys.csv" >"$tmp/rest.csv"
expect_error "--max-accel on a spline at rest" --keys "$tmp/rest.csv" --bc natural --samples 3 \
  --max-accel 1 --knots-out "$tmp/k_out.csv"
expect_error "scaled keys without --normalize" --keys "$tmp/scaled.csv" --bc natural --samples 3 \
  --knots-out "$tmp/k_out.csv"
grep -q -- '--normalise' "$tmp/err" || fail "scaled keys: the message does not suggest --normalise"
expect_error "non-convergence with --optimise-times" "${ok[@]}" --optimise-times --tol 1e-300
# stdout that cannot be written (a full device) after --knots-out was: exit 2, no file left.
if [ -w /dev/full ]; then
  rm -f "$tmp/k_full.csv"
  "$tool" "${k[@]}" --bc natural --samples 3 --knots-out "$tmp/k_full.csv" >/dev/full 2>"$tmp/err"
  rc=$?
  [ "$rc" -eq 2 ] || fail "stdout on a full device: exit status $rc, expected 2"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "stdout on a full device: $(wc -l <"$tmp/err") stderr lines"
  [ -e "$tmp/k_full.csv" ] && fail "stdout on a full device: left the --knots-out file"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "rcubic-spline planning options: all checks passed"
