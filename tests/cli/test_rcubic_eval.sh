#!/usr/bin/env bash
# The command-line contract of rcubic-eval (see tools/rcubic_eval.cpp and docs/cli.md):
#  - success: CSV on stdout, matching the independent reference data, exit 0;
#  - bad input: exit 2, exactly one stderr line starting "rcubic-eval:", nothing on stdout.
# usage: test_rcubic_eval.sh <rcubic-eval> <tests/data dir>
set -u
tool=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

ex10=(--V 1,0.05,0 --dV 0,0,0.025 --ddV 0.0125,0.0125,0.0125)

# --help
if "$tool" --help >"$tmp/out" 2>"$tmp/err"; then
  grep -q "usage: rcubic-eval" "$tmp/out" || fail "--help does not print usage"
else
  fail "--help exit status $?"
fi

# Success: Example 10 on the reference grid, compared with the scipy reference.
if "$tool" --method numeric "${ex10[@]}" --times 0:0.25:10 --rtol 1e-12 --atol 1e-15 \
  >"$tmp/out" 2>"$tmp/err"; then
  [ -s "$tmp/err" ] && fail "success wrote to stderr: $(cat "$tmp/err")"
  head -n 1 "$tmp/out" | grep -q '^t,V1,V2,V3,.*x11,x12,x13,x21,x22,x23,x31,x32,x33$' ||
    fail "bad header: $(head -n 1 "$tmp/out")"
  rows=$(($(wc -l <"$tmp/out") - 1))
  [ "$rows" -eq 41 ] || fail "expected 41 rows, got $rows"
  # 17 significant digits: x22 at t = 0.25 printed with at least 16 digits.
  digits=$(awk -F, 'NR==3{v=$15; gsub(/[-.]/,"",v); sub(/e.*/,"",v); sub(/^0+/,"",v); print length(v)}' "$tmp/out")
  [ "${digits:-0}" -ge 16 ] || fail "x22 printed with $digits digits"
  worst=$(awk -F, 'NR==FNR { if ($1 ~ /^[0-9]/) for (i = 1; i <= 19; i++) ref[$1, i] = $i; next }
    FNR > 1 { for (i = 2; i <= 19; i++) { d = $i - ref[$1 + 0, i]; if (d < 0) d = -d; if (d > w) w = d } }
    END { printf "%.3g", w + 0 }' "$data/example10.csv" "$tmp/out")
  awk -v w="$worst" 'BEGIN { exit !(w <= 1e-9) }' || fail "max deviation from reference $worst > 1e-9"
  echo "Example 10 via rcubic-eval: max deviation from the scipy reference = $worst"
else
  fail "Example 10 run failed: $(cat "$tmp/err")"
fi

# --method geometric (RKMK4, fixed steps) against the same references. Measured deviations:
# 1.0e-10 (Example 10, default N = 100) and 1.1e-11 (Example 9, N = 200). The Example 9
# tolerance 1e-10 also checks that --steps is honoured: at the default N = 100 it is 1.8e-10.
ex9=(--V 1.005,0.006,-0.01 --dV -0.005,-0.00449,0 --ddV 0.001,-0.005,0.005)
geometric_vs_reference() {  # label, reference file, tolerance, rcubic-eval arguments...
  local label=$1 ref=$2 tol=$3
  shift 3
  if "$tool" --method geometric "$@" >"$tmp/out" 2>"$tmp/err"; then
    [ -s "$tmp/err" ] && fail "$label: success wrote to stderr: $(cat "$tmp/err")"
    head -n 1 "$tmp/out" | grep -q '^t,V1,V2,V3,.*x31,x32,x33$' || fail "$label: bad header"
    local rows worst
    rows=$(($(wc -l <"$tmp/out") - 1))
    [ "$rows" -eq "$(grep -c '^[0-9]' "$data/$ref")" ] || fail "$label: $rows rows"
    worst=$(awk -F, 'NR==FNR { if ($1 ~ /^[0-9]/) for (i = 1; i <= 19; i++) ref[$1, i] = $i; next }
      FNR > 1 { for (i = 2; i <= 19; i++) { d = $i - ref[$1 + 0, i]; if (d < 0) d = -d; if (d > w) w = d } }
      END { printf "%.3g", w + 0 }' "$data/$ref" "$tmp/out")
    awk -v w="$worst" -v t="$tol" 'BEGIN { exit !(w <= t) }' ||
      fail "$label: max deviation from reference $worst > $tol"
    echo "$label via rcubic-eval --method geometric: max deviation from the scipy reference = $worst"
  else
    fail "$label geometric run failed: $(cat "$tmp/err")"
  fi
}
geometric_vs_reference "Example 10 (default --steps)" example10.csv 1e-9 "${ex10[@]}" --times 0:0.25:10
geometric_vs_reference "Example 9 (--steps 200)" example9.csv 1e-10 "${ex9[@]}" --times 0:0.5:25 --steps 200

# x0 and t0 are honoured: a geodesic about e3 from a rotated start.
if "$tool" --method numeric --V 0,0,1 --dV 0,0,0 --ddV 0,0,0 --t0 1 \
  --x0 0,-1,0,1,0,0,0,0,1 --times 1,2 >"$tmp/out" 2>"$tmp/err"; then
  # x(2) = Rz(pi/2) Rz(1): x11 = cos(pi/2 + 1) = -sin(1).
  awk -F, 'NR==3 { d = $11 + sin(1); if (d < 0) d = -d; exit !(d < 1e-8) }' "$tmp/out" ||
    fail "x0/t0 not honoured: $(sed -n 3p "$tmp/out")"
else
  fail "x0 run failed: $(cat "$tmp/err")"
fi

# ... also by --method geometric (exact for a geodesic up to rounding).
if "$tool" --method geometric --V 0,0,1 --dV 0,0,0 --ddV 0,0,0 --t0 1 \
  --x0 0,-1,0,1,0,0,0,0,1 --times 1,2 --steps 3 >"$tmp/out" 2>"$tmp/err"; then
  awk -F, 'NR==3 { d = $11 + sin(1); if (d < 0) d = -d; exit !(d < 1e-14) }' "$tmp/out" ||
    fail "geometric: x0/t0 not honoured: $(sed -n 3p "$tmp/out")"
else
  fail "geometric x0 run failed: $(cat "$tmp/err")"
fi
# --method approx on Example 10 (D = e1): V^2 and x^ against the reference within the accuracy
# Theorems 3 and 4 give there (docs/conventions.md: ||x - x^||_F ~ 3e-3 at t = 1).
if "$tool" --method approx "${ex10[@]}" --D 1,0,0 --times 0:0.25:1 >"$tmp/out" 2>"$tmp/err"; then
  head -n 1 "$tmp/out" | grep -q '^t,V1,V2,V3,.*x33$' || fail "approx: bad header"
  read -r wv wx < <(awk -F, 'NR==FNR { if ($1 ~ /^[0-9]/) for (i = 1; i <= 19; i++) ref[$1, i] = $i; next }
    FNR > 1 { for (i = 2; i <= 19; i++) { d = $i - ref[$1 + 0, i]; if (d < 0) d = -d;
      if (i <= 4 && d > wv) wv = d; if (i >= 11 && d > wx) wx = d } }
    END { printf "%.3g %.3g\n", wv + 0, wx + 0 }' "$data/example10.csv" "$tmp/out")
  awk -v a="$wv" -v b="$wx" 'BEGIN { exit !(a <= 1e-5 && b <= 5e-3) }' ||
    fail "approx: max |V - ref| = $wv, max |x - ref| = $wx"
  echo "Example 10 via --method approx on [0, 1]: max |V^2 - V| = $wv, max |x^ - x| = $wx"
else
  fail "approx run failed: $(cat "$tmp/err")"
fi
"$tool" --method approx --order 1 "${ex10[@]}" --times 0,1 >/dev/null 2>&1 || fail "approx --order 1 failed"

# --error-estimate appends eV,ex (the V and x error indicators); the other columns are unchanged.
# On Example 10 (D = e1) both indicators are within a factor of 10 of the true errors against
# the scipy reference at t = 0.5, 1, 1.5, 2 (measured ratios 0.98-1.1: docs/approximants.md).
if "$tool" --method approx "${ex10[@]}" --D 1,0,0 --times 0:0.5:2 --error-estimate \
  >"$tmp/est" 2>"$tmp/err"; then
  [ -s "$tmp/err" ] && fail "--error-estimate: success wrote to stderr: $(cat "$tmp/err")"
  head -n 1 "$tmp/est" | grep -q '^t,V1,V2,V3,.*x31,x32,x33,eV,ex$' ||
    fail "--error-estimate: bad header: $(head -n 1 "$tmp/est")"
  "$tool" --method approx "${ex10[@]}" --D 1,0,0 --times 0:0.5:2 >"$tmp/plain" 2>/dev/null
  cut -d, -f1-19 "$tmp/est" | diff -q - "$tmp/plain" >/dev/null ||
    fail "--error-estimate changed the existing columns"
  awk -F, 'NR > 1 && NF != 21 { bad = 1 } END { exit bad }' "$tmp/est" ||
    fail "--error-estimate: rows without 21 columns"
  ratios=$(awk -F, 'NR==FNR { if ($1 ~ /^[0-9]/) for (i = 1; i <= 19; i++) ref[$1, i] = $i; next }
    FNR > 1 && $1 > 0 { v = 0; x = 0
      for (i = 2; i <= 4; i++) { d = $i - ref[$1 + 0, i]; v += d * d }
      for (i = 11; i <= 19; i++) { d = $i - ref[$1 + 0, i]; x += d * d }
      printf "%.3g %.3g ", $20 / sqrt(v), $21 / sqrt(x) }' "$data/example10.csv" "$tmp/est")
  for r in $ratios; do
    awk -v r="$r" 'BEGIN { exit !(r >= 0.1 && r <= 10) }' ||
      fail "--error-estimate: indicator / true error = $r (ratios: $ratios)"
  done
  echo "--error-estimate on Example 10: eV and ex over the true errors at t = 0.5..2: $ratios"
else
  fail "--error-estimate run failed: $(cat "$tmp/err")"
fi

expect_usage_error() {
  local label=$1
  shift
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$label: exit status $rc, expected 2"
  [ -s "$tmp/out" ] && fail "$label: wrote to stdout"
  local lines
  lines=$(wc -l <"$tmp/err")
  [ "$lines" -eq 1 ] || fail "$label: $lines stderr lines"
  grep -q '^rcubic-eval: ' "$tmp/err" || fail "$label: stderr does not start with 'rcubic-eval: '"
}

expect_usage_error "no arguments"
expect_usage_error "missing method" "${ex10[@]}" --times 0,1
expect_usage_error "unknown method" --method magic "${ex10[@]}" --times 0,1
expect_usage_error "unknown option" --method numeric "${ex10[@]}" --times 0,1 --frobnicate 3
# Unknown also when nothing follows it (not "needs a value").
expect_usage_error "unknown last option" --method numeric "${ex10[@]}" --times 0,1 --verbose
grep -qx 'rcubic-eval: unknown option --verbose' "$tmp/err" ||
  fail "unknown last option: stderr '$(cat "$tmp/err")'"
expect_usage_error "missing --V" --method numeric --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "missing --times" --method numeric "${ex10[@]}"
expect_usage_error "missing value" --method numeric "${ex10[@]}" --times
expect_usage_error "repeated option" --method numeric "${ex10[@]}" --V 1,0,0 --times 0,1
expect_usage_error "wrong count" --method numeric --V 1,0 --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "unparsable" --method numeric --V 1,x,0 --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "trailing junk" --method numeric --V 1,0,0abc --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "nan" --method numeric --V nan,0,0 --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "inf" --method numeric --V 1,0,0 --dV inf,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "overflow" --method numeric --V 1e999,0,0 --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "empty field" --method numeric --V 1,,0 --dV 0,0,0 --ddV 0,0,0 --times 0,1
expect_usage_error "zero rtol" --method numeric "${ex10[@]}" --times 0,1 --rtol 0
expect_usage_error "negative atol" --method numeric "${ex10[@]}" --times 0,1 --atol -1e-9
expect_usage_error "non-rotation x0" --method numeric "${ex10[@]}" --times 0,1 --x0 1,0,0,0,1,0,0,0,-1
expect_usage_error "scaled x0" --method numeric "${ex10[@]}" --times 0,1 --x0 2,0,0,0,2,0,0,0,2
expect_usage_error "x0 count" --method numeric "${ex10[@]}" --times 0,1 --x0 1,0,0,0,1,0,0,0
expect_usage_error "time before t0" --method numeric "${ex10[@]}" --t0 1 --times 0,2
expect_usage_error "times not increasing" --method numeric "${ex10[@]}" --times 0,2,1
expect_usage_error "times repeated" --method numeric "${ex10[@]}" --times 0,1,1
expect_usage_error "range step 0" --method numeric "${ex10[@]}" --times 0:0:1
expect_usage_error "range backwards" --method numeric "${ex10[@]}" --times 1:0.1:0
expect_usage_error "range malformed" --method numeric "${ex10[@]}" --times 0:1
expect_usage_error "range too long" --method numeric "${ex10[@]}" --times 0:1e-300:1
expect_usage_error "solver failure" --method numeric --V 1e6,1e6,0 --dV 0,1e6,1e6 --ddV 1e6,0,1e6 --times 1
expect_usage_error "approx d = 0" --method approx "${ex10[@]}" --D 0,0,0 --times 0,1
expect_usage_error "approx default D = V = 0" --method approx --V 0,0,0 --dV 0,0,1 --ddV 1,0,0 --times 0,1
expect_usage_error "approx D not finite" --method approx "${ex10[@]}" --D 1,nan,0 --times 0,1
expect_usage_error "approx D count" --method approx "${ex10[@]}" --D 1,0 --times 0,1
expect_usage_error "approx order 3" --method approx --order 3 "${ex10[@]}" --times 0,1
expect_usage_error "approx order 0" --method approx --order 0 "${ex10[@]}" --times 0,1
expect_usage_error "approx order 1.5" --method approx --order 1.5 "${ex10[@]}" --times 0,1
expect_usage_error "approx beta = 0" --method approx --V 1,0.05,0 --dV 0,0,0.025 --ddV 0.0125,0,0 --D 1,0,0 --times 0,1
expect_usage_error "approx with --rtol" --method approx "${ex10[@]}" --times 0,1 --rtol 1e-9
expect_usage_error "numeric with --order" --method numeric "${ex10[@]}" --times 0,1 --order 2
expect_usage_error "numeric with --D" --method numeric "${ex10[@]}" --times 0,1 --D 1,0,0
expect_usage_error "approx overflow" --method approx "${ex10[@]}" --times 0,1e100
expect_usage_error "stray argument" --method numeric "${ex10[@]}" --times 0,1 extra
for bad in 0 -5 2.5 abc 1e3 +3 '' ' 7' 99999999999999999999999; do
  expect_usage_error "--steps '$bad'" --method geometric "${ex10[@]}" --times 0,1 --steps "$bad"
done
expect_usage_error "--steps with numeric" --method numeric "${ex10[@]}" --times 0,1 --steps 10
expect_usage_error "--steps with approx" --method approx "${ex10[@]}" --times 0,1 --steps 10
expect_usage_error "--order with geometric" --method geometric "${ex10[@]}" --times 0,1 --order 2
expect_usage_error "--D with geometric" --method geometric "${ex10[@]}" --times 0,1 --D 1,0,0
expect_usage_error "--rtol with geometric" --method geometric "${ex10[@]}" --times 0,1 --rtol 1e-8
expect_usage_error "--error-estimate with numeric" --method numeric "${ex10[@]}" --times 0,1 --error-estimate
expect_usage_error "--error-estimate with geometric" --method geometric "${ex10[@]}" --times 0,1 --error-estimate
expect_usage_error "--error-estimate twice" --method approx "${ex10[@]}" --times 0,1 --error-estimate --error-estimate
expect_usage_error "--error-estimate with a value" --method approx "${ex10[@]}" --times 0,1 --error-estimate=1
expect_usage_error "--error-estimate beta = 0" --method approx --V 1,0.05,0 --dV 0,0,0.025 --ddV 0.0125,0,0 --D 1,0,0 --times 0,1 --error-estimate
expect_usage_error "--atol with geometric" --method geometric "${ex10[@]}" --times 0,1 --atol 1e-8
expect_usage_error "geometric too many steps" --method geometric "${ex10[@]}" --times 0,100 --steps 1000000000
expect_usage_error "geometric time before t0" --method geometric "${ex10[@]}" --t0 1 --times 0,2
expect_usage_error "geometric overflow" --method geometric --V 1e150,1e150,0 --dV 0,1e150,1e150 --ddV 1e150,0,1e150 --times 1

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "rcubic-eval contract: all checks passed"
