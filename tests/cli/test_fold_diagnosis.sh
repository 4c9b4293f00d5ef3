#!/usr/bin/env bash
# The argument checks of rcubic-fold-diagnosis (tools/fold_diagnosis.cpp): a bad argument
# gives exit status 2, exactly one stderr line starting "rcubic-fold-diagnosis:" and nothing
# on stdout, before any work. (A run itself takes seconds per Jacobian: not tested here.)
# usage: test_fold_diagnosis.sh <rcubic-fold-diagnosis>
set -u
tool=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
run_bad() {  # label, expected stderr text, arguments...
  local label=$1 expected=$2
  shift 2
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
  local status=$?
  [ "$status" -eq 2 ] || fail "$label: exit status $status"
  [ ! -s "$tmp/out" ] || fail "$label: stdout not empty"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$label: stderr has $(wc -l <"$tmp/err") lines"
  grep -q "^rcubic-fold-diagnosis: .*$expected" "$tmp/err" ||
    fail "$label: stderr '$(cat "$tmp/err")' lacks '$expected'"
}
"$tool" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q "^usage: rcubic-fold-diagnosis" "$tmp/err" ||
  fail "no arguments: not the usage with status 2"
run_bad "amax not a number" "amax: not a number: 'x'" x 3 1
run_bad "amax too large" "amax must be in" 4 3 1
run_bad "ratio below 1" "ratio must be in" 1.5 0.5 1
run_bad "ratio not finite" "ratio: not a finite number" 1.5 inf 1
run_bad "seed not an integer" "seed must be an integer" 1.5 3 1.5
run_bad "seed negative" "seed must be an integer" 1.5 3 -1
run_bad "steps trailing text" "arclength steps: not a number" 1.5 3 1 30x
run_bad "steps zero" "arclength steps must be an integer" 1.5 3 1 0
if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "rcubic-fold-diagnosis: all argument checks passed"
