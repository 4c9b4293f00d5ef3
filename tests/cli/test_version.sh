#!/usr/bin/env bash
# --version of a command-line tool: exactly "<tool> <version>" on stdout, nothing on stderr,
# exit 0, where <version> is the one CMake read from include/rcubic/version.hpp (passed by
# tests/CMakeLists.txt); --version with other arguments is bad input (exit 2, one stderr line).
# usage: test_version.sh <tool binary> <tool name> <expected version>
set -u
tool=$1 name=$2 version=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

[[ $version =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "expected version '$version' is not MAJOR.MINOR.PATCH"
"$tool" --version >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] || fail "--version exit status $rc"
[ "$(cat "$tmp/out")" = "$name $version" ] || fail "--version printed '$(cat "$tmp/out")', expected '$name $version'"
[ "$(wc -l <"$tmp/out")" -eq 1 ] || fail "--version printed $(wc -l <"$tmp/out") lines"
[ ! -s "$tmp/err" ] || fail "--version wrote to stderr: $(cat "$tmp/err")"

"$tool" --version --bogus >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] || fail "--version --bogus exit status $rc, expected 2"
[ ! -s "$tmp/out" ] || fail "--version --bogus wrote to stdout"
[ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "^$name: " "$tmp/err" ||
  fail "--version --bogus stderr is not one '$name:' line: $(cat "$tmp/err")"

[ $failures -eq 0 ] && echo "PASS: $name --version = $version"
exit $((failures > 0))
