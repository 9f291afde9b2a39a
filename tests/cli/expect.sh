#!/usr/bin/env bash
# expect.sh CODE REGEX [NOT_REGEX] -- command args...
# Runs the command; passes if it exits with CODE and its stdout+stderr match REGEX (and do not
# match NOT_REGEX when given). Prints the output on failure.
set -u
code=$1; regex=$2; shift 2
not_regex=""
if [ "$1" != "--" ]; then not_regex=$1; shift; fi
shift  # --
out=$("$@" 2>&1); rc=$?
fail() { echo "FAIL: $1"; echo "command: $*"; echo "--- output ---"; echo "$out"; exit 1; }
[ "$rc" -eq "$code" ] || fail "exit code $rc, expected $code"
echo "$out" | grep -Eq -- "$regex" || fail "output does not match /$regex/"
if [ -n "$not_regex" ] && echo "$out" | grep -Eq -- "$not_regex"; then fail "output matches /$not_regex/"; fi
echo "ok: exit $rc, output matches /$regex/"
