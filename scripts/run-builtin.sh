#!/usr/bin/env bash
# The main job on the built-in materials: the full property-check suite on every physical
# material in data/materials/ (all must pass), then on the course-notes forms in
# data/materials/course_notes/ (each must fail exactly the check its simplification breaks);
# a fit of the Cornell cayman measurement; the built-in scenes rendered headless with the
# generated GLSL and compared with the CPU reference. Outputs go to BUILD_DIR/builtin-out/.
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
out_dir="${1:-build}/builtin-out"
mkdir -p "$out_dir"
echo
echo "== fitting measured data: Cornell cayman (ASTM E1392)"
"$bk" fit data/measured/cayman.astm --model cook-torrance -o "$out_dir/cayman_fit.json" || status=1
echo
echo "== GLSL and scenes: the built-in scenes, raster (generated GLSL) against the CPU reference"
"$bk" glsl data/materials/gold_beckmann_smith.json -o "$out_dir/gold.glsl" && echo "wrote $out_dir/gold.glsl" || status=1
for scene in $("$bk" render --list | cut -d' ' -f1); do
  "$bk" render "$scene" --compare -o "$out_dir/$scene.exr" || status=1
done
echo
[ $status -eq 0 ] && echo "run-builtin: OK" || echo "run-builtin: FAILED"
exit $status
