#!/usr/bin/env bash
# The command-line contract of rcubic-spline (see tools/rcubic_spline.cpp and docs/cli.md):
#  - success: CSV on stdout (header with at least t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3), exit 0 and
#    exactly one stderr line "energy=<J> iterations=<k> residual=<r> duration=<T>
#    max_rate=<W> max_accel=<A> opt_iterations=<m> retime_iterations=<s>";
#  - bad input or failure: exit 2, exactly one stderr line starting "rcubic-spline:", nothing
#    on stdout;
#  - no arguments: the usage on stderr, exit 2, nothing on stdout.
# The planning options (--max-rate, --optimise-times, --frame, ...) are tested by
# test_rcubic_spline_planning.sh.
# Expected values are independent of the library: keyframes, clamped velocities, natural
# ends (V' = 0), and a uniform rotation, whose spline is the geodesic itself.
# usage: test_rcubic_spline.sh <rcubic-spline>
set -u
tool=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

cat >"$tmp/keys.csv" <<'EOF'
t,qw,qx,qy,qz
0,1,0,0,0
1,0.8775825618903728,0.479425538604203,0,0
2,0.5,0.5,0.5,0.5
3,0,0,1,0
4.5,-0.5,0.5,0.5,-0.5
EOF
# The same rotations with q -> -q on rows 2 and 4, and spaces and CRLF line ends.
printf 't, qw, qx, qy, qz\r\n0,1,0,0,0\r\n1,-0.8775825618903728,-0.479425538604203,0,0\r\n2,0.5,0.5,0.5,0.5\r\n3, 0, 0, -1, 0\r\n4.5,-0.5,0.5,0.5,-0.5\r\n\r\n' >"$tmp/flipped.csv"

num='[0-9.e+-]+'
success_line="^energy=$num iterations=[0-9]+ residual=$num duration=$num max_rate=$num max_accel=$num opt_iterations=[0-9]+ retime_iterations=[0-9]+\$"
run_ok() {  # label, arguments...: runs, checks exit 0, header and the stderr line
  local label=$1
  shift
  if "$tool" "$@" >"$tmp/out" 2>"$tmp/err"; then
    [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$label: stderr has $(wc -l <"$tmp/err") lines"
    grep -Eq "$success_line" "$tmp/err" || fail "$label: stderr line '$(cat "$tmp/err")'"
    head -n 1 "$tmp/out" | grep -q '^t,qw,qx,qy,qz,w1,w2,w3,a1,a2,a3' ||
      fail "$label: bad header $(head -n 1 "$tmp/out")"
    return 0
  fi
  fail "$label: exit status $?: $(cat "$tmp/err")"
  return 1
}
# max over rows of |column - value| for columns c1..c2 (values given as a list)
max_dev() {  # file row-selector-awk-condition c1 v1 [c2 v2 ...]
  local file=$1 cond=$2
  shift 2
  awk -F, -v spec="$*" "NR > 1 && ($cond) {
      n = split(spec, s, \" \"); for (i = 1; i < n; i += 2) { d = \$(s[i]) - s[i + 1];
      if (d < 0) d = -d; if (d > w) w = d } } END { printf \"%.3g\", w + 0 }" "$file"
}
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }

# --help
"$tool" --help >"$tmp/out" 2>"$tmp/err" && grep -q "usage: rcubic-spline" "$tmp/out" ||
  fail "--help does not print usage"

# Natural spline at the knots: interpolation (q up to sign) and V' = 0 at both ends.
if run_ok "natural at knots" --keys "$tmp/keys.csv" --bc natural --times 0,1,2,3,4.5; then
  rows=$(($(wc -l <"$tmp/out") - 1))
  [ "$rows" -eq 5 ] || fail "natural: $rows rows"
  worst=$(awk -F, 'NR == FNR { if (FNR > 1) { for (i = 2; i <= 5; i++) k[FNR, i] = $i }; next }
    FNR > 1 { d1 = 0; d2 = 0; for (i = 2; i <= 5; i++) { a = $i - k[FNR, i]; b = $i + k[FNR, i];
      d1 += a * a; d2 += b * b } d = (d1 < d2 ? d1 : d2); if (d > w) w = d }
    END { printf "%.3g", sqrt(w) }' "$tmp/keys.csv" "$tmp/out")
  le "$worst" 1e-9 || fail "natural: keyframes missed by $worst"
  ends=$(max_dev "$tmp/out" 'NR == 2 || NR == 6' 9 0 10 0 11 0)
  le "$ends" 1e-9 || fail "natural: |V'| at the ends $ends"
  echo "natural spline: keyframe error $worst, end |V'| $ends ($(cat "$tmp/err"))"
  # 17 significant digits: qw at t = 1 printed with at least 16.
  digits=$(awk -F, 'NR==3{v=$2; gsub(/[-.]/,"",v); sub(/e.*/,"",v); sub(/^0+/,"",v); print length(v)}' "$tmp/out")
  [ "${digits:-0}" -ge 16 ] || fail "qw printed with $digits digits"
fi

# stdin gives the same table as the file; q -> -q, spaces and CRLF change nothing.
run_ok "file" --keys "$tmp/keys.csv" --bc natural --samples 37 && cp "$tmp/out" "$tmp/file.out"
run_ok "stdin" --keys - --bc natural --samples 37 <"$tmp/keys.csv" &&
  { cmp -s "$tmp/out" "$tmp/file.out" || fail "stdin and file differ"; }
run_ok "flipped" --keys "$tmp/flipped.csv" --bc natural --samples 37 &&
  { cmp -s "$tmp/out" "$tmp/file.out" || fail "q -> -q changed the spline"; }
rows=$(($(wc -l <"$tmp/file.out") - 1))
[ "$rows" -eq 37 ] || fail "--samples 37 gave $rows rows"
awk -F, 'NR == 2 && $1 != 0 { exit 1 } NR == 38 && $1 != 4.5 { exit 1 }' "$tmp/file.out" ||
  fail "--samples does not start at t_0 and end at t_n exactly"

# Clamped ends match --w0 and --w1; the mixed kinds use one of each.
if run_ok "clamped" --keys "$tmp/keys.csv" --bc clamped --w0 0.1,-0.2,0.3 --w1 -1,0.5,2 --samples 9; then
  d=$(max_dev "$tmp/out" 'NR == 2' 6 0.1 7 -0.2 8 0.3)
  e=$(max_dev "$tmp/out" 'NR == 10' 6 -1 7 0.5 8 2)
  le "$d" 1e-9 && le "$e" 1e-9 || fail "clamped: V at the ends off by $d and $e"
fi
if run_ok "natural-clamped" --keys "$tmp/keys.csv" --bc natural-clamped --w1 0,0,1 --samples 3; then
  d=$(max_dev "$tmp/out" 'NR == 2' 9 0 10 0 11 0)
  e=$(max_dev "$tmp/out" 'NR == 4' 6 0 7 0 8 1)
  le "$d" 1e-9 && le "$e" 1e-9 || fail "natural-clamped: ends off by $d and $e"
fi
if run_ok "clamped-natural" --keys "$tmp/keys.csv" --bc clamped-natural --w0 0,1,0 --samples 3; then
  d=$(max_dev "$tmp/out" 'NR == 2' 6 0 7 1 8 0)
  e=$(max_dev "$tmp/out" 'NR == 4' 9 0 10 0 11 0)
  le "$d" 1e-9 && le "$e" 1e-9 || fail "clamped-natural: ends off by $d and $e"
fi

# Periodic ends. Keyframes a third of a turn apart about e3, closing the loop (the last is
# q = -q_0): the loop is the uniform rotation V = (2 pi / 3) e3, V' = 0 (J = 0, a critical
# and periodic motion).
awk 'BEGIN { pi = atan2(0, -1); print "t,qw,qx,qy,qz"; for (i = 0; i <= 3; i++) printf "%d,%.17g,0,0,%.17g\n", i, cos(i * pi / 3), sin(i * pi / 3) }' >"$tmp/loop.csv"
if run_ok "periodic circle" --keys "$tmp/loop.csv" --bc periodic --times 0:0.25:3; then
  d=$(max_dev "$tmp/out" 'NR > 1' 6 0 7 0 8 2.0943951023931957 9 0 10 0 11 0)
  le "$d" 1e-9 || fail "periodic circle: V, V' off the uniform rotation by $d"
fi
# An irregular loop (the keys of keys.csv with the first repeated at the end): x, V and V'
# continuous across the wrap, i.e. the rows at t_0 and t_n agree (q up to sign).
{ cat "$tmp/keys.csv"; echo "6,-1,0,0,0"; } >"$tmp/loop2.csv"
if run_ok "periodic loop" --keys "$tmp/loop2.csv" --bc periodic --samples 13; then
  w=$(awk -F, 'NR == 2 { for (i = 2; i <= 11; i++) a[i] = $i }
    NR == 14 { s = ($2 * a[2] + $3 * a[3] + $4 * a[4] + $5 * a[5] < 0) ? -1 : 1;
      for (i = 2; i <= 11; i++) { d = (i <= 5 ? s * $i : $i) - a[i]; if (d < 0) d = -d; if (d > w) w = d } }
    END { printf "%.3g", w + 0 }' "$tmp/out")
  le "$w" 1e-9 || fail "periodic loop: x, V, V' jump by $w across the wrap"
fi

# A time one ulp past t_n (the rounding of a computed clock) is clamped to t_n; the row says t_n.
if run_ok "one ulp past t_n" --keys "$tmp/keys.csv" --bc natural --times 0,4.500000000000001; then
  [ "$(awk -F, 'NR == 3 { print $1 }' "$tmp/out")" = "4.5" ] ||
    fail "one ulp past t_n: last row t = $(awk -F, 'NR == 3 { print $1 }' "$tmp/out")"
fi

# A uniform rotation about e3 at 0.5 rad/s: the natural spline is that geodesic, V = 0.5 e3,
# V' = 0, J = 0 everywhere (quaternion (cos(t/4), 0, 0, sin(t/4))).
awk 'BEGIN { print "t,qw,qx,qy,qz"; for (i = 0; i <= 6; i++) printf "%d,%.17g,0,0,%.17g\n", i, cos(i / 4), sin(i / 4) }' >"$tmp/geodesic.csv"
if run_ok "geodesic" --keys "$tmp/geodesic.csv" --bc natural --times 0:0.25:6; then
  d=$(max_dev "$tmp/out" 'NR > 1' 6 0 7 0 8 0.5 9 0 10 0 11 0)
  q=$(awk -F, 'NR > 1 { a = $2 - cos($1 / 4); b = $5 - sin($1 / 4); d = sqrt(a * a + b * b + $3 * $3 + $4 * $4);
    if (d > w) w = d } END { printf "%.3g", w + 0 }' "$tmp/out")
  le "$d" 1e-9 && le "$q" 1e-9 || fail "geodesic: V, V' off by $d, q by $q"
  grep -Eq '^energy=[0-9.e+-]+' "$tmp/err" && le "$(sed 's/energy=\([^ ]*\).*/\1/' "$tmp/err")" 1e-18 ||
    fail "geodesic: $(cat "$tmp/err")"
fi

# A segment of exactly pi: q = (0, 0, 0, +-1) is a half turn about e3 either way; the spline
# takes the tie rule's axis +e3 (largest-magnitude component positive) for both signs.
for s in 1 -1; do
  printf 't,qw,qx,qy,qz\n0,1,0,0,0\n1,0,0,0,%s\n' "$s" >"$tmp/pi.csv"
  if run_ok "pi ($s)" --keys "$tmp/pi.csv" --bc natural --times 0.5; then
    d=$(max_dev "$tmp/out" 'NR == 2' 6 0 7 0 8 3.14159265358979 9 0 10 0 11 0)
    le "$d" 1e-9 || fail "pi ($s): V at 0.5 is not pi e3: $(sed -n 2p "$tmp/out")"
  fi
done

expect_error() {
  local label=$1
  shift
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err" <"${STDIN:-/dev/null}"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$label: exit status $rc, expected 2"
  [ -s "$tmp/out" ] && fail "$label: wrote to stdout"
  local lines
  lines=$(wc -l <"$tmp/err")
  [ "$lines" -eq 1 ] || fail "$label: $lines stderr lines"
  grep -q '^rcubic-spline: ' "$tmp/err" || fail "$label: stderr does not start with 'rcubic-spline: '"
}
k=(--keys "$tmp/keys.csv")
keys_with() {  # writes $tmp/bad.csv from the given rows after the header
  { echo "t,qw,qx,qy,qz"; printf '%s\n' "$@"; } >"$tmp/bad.csv"
}

# No arguments: the usage on stderr, exit status 2, nothing on stdout.
"$tool" >"$tmp/out" 2>"$tmp/err" </dev/null
rc=$?
[ "$rc" -eq 2 ] || fail "no arguments: exit status $rc, expected 2"
[ -s "$tmp/out" ] && fail "no arguments: wrote to stdout"
head -n 1 "$tmp/err" | grep -q '^usage: rcubic-spline --keys FILE' ||
  fail "no arguments: stderr is not the usage: $(head -n 1 "$tmp/err")"
grep -q -- '--knots-out FILE' "$tmp/err" || fail "no arguments: the usage lacks --knots-out"
expect_error "missing --keys" --bc natural --samples 3
expect_error "missing --bc" "${k[@]}" --samples 3
expect_error "unknown --bc" "${k[@]}" --bc free --samples 3
expect_error "no samples or times" "${k[@]}" --bc natural
expect_error "samples and times" "${k[@]}" --bc natural --samples 3 --times 0,1
expect_error "clamped without --w0" "${k[@]}" --bc clamped --w1 0,0,0 --samples 3
expect_error "clamped without --w1" "${k[@]}" --bc clamped --w0 0,0,0 --samples 3
expect_error "natural with --w0" "${k[@]}" --bc natural --w0 0,0,0 --samples 3
expect_error "natural-clamped with --w0" "${k[@]}" --bc natural-clamped --w0 0,0,0 --w1 0,0,0 --samples 3
expect_error "clamped-natural with --w1" "${k[@]}" --bc clamped-natural --w0 0,0,0 --w1 0,0,0 --samples 3
expect_error "a time 1e-9 past t_n" "${k[@]}" --bc natural --times 0,4.500000001
expect_error "periodic with --w0" --keys "$tmp/loop.csv" --bc periodic --w0 0,0,0 --samples 3
expect_error "periodic, first and last keyframes differ" "${k[@]}" --bc periodic --samples 3
expect_error "--w0 count" "${k[@]}" --bc clamped --w0 0,0 --w1 0,0,0 --samples 3
expect_error "--w0 nan" "${k[@]}" --bc clamped --w0 0,nan,0 --w1 0,0,0 --samples 3
for bad in 0 1 -3 2.5 abc '' 1e3 99999999999999999999999; do
  expect_error "--samples '$bad'" "${k[@]}" --bc natural --samples "$bad"
done
expect_error "times before t_0" "${k[@]}" --bc natural --times -0.1,1
expect_error "times after t_n" "${k[@]}" --bc natural --times 1,4.6
expect_error "times not increasing" "${k[@]}" --bc natural --times 1,0.5
expect_error "--tol 0" "${k[@]}" --bc natural --samples 3 --tol 0
expect_error "--tol -1" "${k[@]}" --bc natural --samples 3 --tol -1
expect_error "--tol abc" "${k[@]}" --bc natural --samples 3 --tol abc
expect_error "non-convergence (tol 1e-300)" "${k[@]}" --bc natural --samples 3 --tol 1e-300
expect_error "unknown option" "${k[@]}" --bc natural --samples 3 --order 2
# An unknown option is reported as unknown, also when nothing follows it (not "needs a value").
for tail in "--verbose" "--verbose=1" "--verbose 1"; do
  # shellcheck disable=SC2086
  expect_error "unknown option '$tail'" "${k[@]}" --bc natural --samples 3 $tail
  grep -qx 'rcubic-spline: unknown option --verbose' "$tmp/err" ||
    fail "unknown option '$tail': stderr '$(cat "$tmp/err")'"
done
expect_error "--samples without a value" "${k[@]}" --bc natural --samples
grep -qx 'rcubic-spline: option --samples needs a value' "$tmp/err" ||
  fail "--samples without a value: stderr '$(cat "$tmp/err")'"
expect_error "repeated option" "${k[@]}" --bc natural --samples 3 --samples 4
expect_error "stray argument" "${k[@]}" --bc natural --samples 3 extra
expect_error "missing file" --keys "$tmp/none.csv" --bc natural --samples 3
: >"$tmp/empty.csv"
expect_error "empty file" --keys "$tmp/empty.csv" --bc natural --samples 3
STDIN=/dev/null expect_error "empty stdin" --keys - --bc natural --samples 3
printf 'time,w,x,y,z\n0,1,0,0,0\n1,1,0,0,0\n' >"$tmp/bad.csv"
expect_error "bad header" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with "0,1,0,0,0"
expect_error "one keyframe" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with
expect_error "no keyframes" --keys "$tmp/bad.csv" --bc natural --samples 3
# Keyframe times are checked as the file is read: the message names the file's line, as for
# every other input error, and the two times (not the library's t[i]).
keys_with "0,1,0,0,0" "1,1,0,0,0" "1,0,1,0,0"
expect_error "repeated time" --keys "$tmp/bad.csv" --bc natural --samples 3
grep -Eq "^rcubic-spline: $tmp/bad.csv line 4: t = 1 is not after the previous keyframe's t = 1 " \
  "$tmp/err" || fail "repeated time: stderr '$(cat "$tmp/err")'"
keys_with "0,1,0,0,0" "2,1,0,0,0" "1,0,1,0,0"
expect_error "decreasing time" --keys "$tmp/bad.csv" --bc natural --samples 3
grep -Eq "^rcubic-spline: $tmp/bad.csv line 4: t = 1 is not after the previous keyframe's t = 2 " \
  "$tmp/err" || fail "decreasing time: stderr '$(cat "$tmp/err")'"
grep -q 'CubicSpline\|t\[' "$tmp/err" && fail "decreasing time: quotes the library: $(cat "$tmp/err")"
keys_with "0,1,0,0,0" "1,1.00001,0,0,0"
expect_error "non-unit quaternion (1e-5)" --keys "$tmp/bad.csv" --bc natural --samples 3
grep -q -- 'line 3: .*pass --normalise' "$tmp/err" ||
  fail "non-unit quaternion: the message names no line or does not suggest --normalise: $(cat "$tmp/err")"
keys_with "0,1,0,0,0" "1,0,0,0,0"
expect_error "zero quaternion" --keys "$tmp/bad.csv" --bc natural --samples 3
expect_error "zero quaternion with --normalise" --keys "$tmp/bad.csv" --bc natural --samples 3 --normalise
# Options are spelt -ise; the -ize spellings are aliases: the same output, and both at once are
# one option given twice.
keys_with "0,1,0,0,0" "1,1.001,0,0,0" "2,0.5,0.5,0.5,0.5"
run_ok "--normalise" --keys "$tmp/bad.csv" --bc natural --samples 5 --normalise &&
  cp "$tmp/out" "$tmp/normalise.out"
run_ok "--normalize" --keys "$tmp/bad.csv" --bc natural --samples 5 --normalize &&
  { cmp -s "$tmp/out" "$tmp/normalise.out" || fail "--normalize differs from --normalise"; }
expect_error "--normalise and --normalize" --keys "$tmp/bad.csv" --bc natural --samples 5 \
  --normalise --normalize
grep -qx 'rcubic-spline: option --normalise given twice' "$tmp/err" ||
  fail "--normalise and --normalize: stderr '$(cat "$tmp/err")'"
run_ok "--optimise-times" "${k[@]}" --bc natural --samples 5 --optimise-times &&
  cp "$tmp/out" "$tmp/optimise.out"
run_ok "--optimize-times" "${k[@]}" --bc natural --samples 5 --optimize-times &&
  { cmp -s "$tmp/out" "$tmp/optimise.out" || fail "--optimize-times differs from --optimise-times"; }
expect_error "--optimize-times=1" "${k[@]}" --bc natural --samples 5 --optimize-times=1
grep -qx 'rcubic-spline: option --optimize-times takes no value' "$tmp/err" ||
  fail "--optimize-times=1: stderr '$(cat "$tmp/err")'"
keys_with "0,1,0,0,0" "1,1,0,0"
expect_error "4 fields" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with "0,1,0,0,0" "1,1,0,0,0,0"
expect_error "6 fields" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with "0,1,0,0,0" "1,1,x,0,0"
expect_error "non-numeric field" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with "0,1,0,0,0" "inf,1,0,0,0"
expect_error "infinite time" --keys "$tmp/bad.csv" --bc natural --samples 3
keys_with "0,1,0,0,0" "1,nan,0,0,0"
expect_error "nan quaternion" --keys "$tmp/bad.csv" --bc natural --samples 3
# 1 + 5e-7 is within the 1e-6 tolerance: accepted.
keys_with "0,1,0,0,0" "1,1.0000005,0,0,0"
run_ok "quaternion within 1e-6" --keys "$tmp/bad.csv" --bc natural --samples 3

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "rcubic-spline contract: all checks passed"
