#!/usr/bin/env bash
# The main job on the built-in materials: the full property-check suite on every physical
# material in data/materials/ (all must pass), then on the course-notes forms in
# data/materials/course_notes/ (each must fail exactly the check its simplification breaks).
# Usage: scripts/run-builtin.sh [BUILD_DIR]   (default: build)
set -uo pipefail
cd "$(dirname "$0")/.."
bk="${1:-build}/cli/brdfkit"
[ -x "$bk" ] || { echo "run-builtin: $bk not found; build first" >&2; exit 2; }
status=0
echo "== physical materials: every check must be as expected"
"$bk" check data/materials/*.json || status=1
echo
echo "== course-notes forms: each must fail where the notes simplify"
for f in data/materials/course_notes/*.json; do
  out=$("$bk" check "$f"); rc=$?
  echo "$out"
  if [ $rc -ne 1 ]; then echo "run-builtin: expected $f to fail a check (exit 1), got exit $rc" >&2; status=1; fi
done
echo
[ $status -eq 0 ] && echo "run-builtin: OK" || echo "run-builtin: FAILED"
exit $status
