#!/usr/bin/env bash
# The main job on the built-in materials and shipped data, each step with what it shows, what is
# expected and what came out, and a summary table at the end:
#   1. the full property-check suite on every physical material in data/materials/ (all must be
#      as expected);
#   2. the course-notes forms in data/materials/course_notes/ (each must fail the check its
#      simplification breaks);
#   3. a fit the model can explain: the Neural-BRDF encoding of MERL's dark-red-paint, two GGX
#      lobes plus Lambert (expected: a good fit that passes the energy check), with its figures;
#   4. a fit it cannot: the Cornell cayman (ASTM E1392), one Cook-Torrance lobe (expected: poor,
#      and said so: the measured lobe is not a microfacet lobe this model can follow);
#   5. GLSL export, and the built-in scenes rendered headless with the generated GLSL and
#      compared with the CPU reference.
# Outputs go to BUILD_DIR/builtin-out/. Exit 0 when every step came out as expected.
# Usage: scripts/run-builtin.sh [BUILD_DIR]   (default: build)
set -uo pipefail
cd "$(dirname "$0")/.."
bk="${1:-build}/cli/brdfkit"
[ -x "$bk" ] || { echo "run-builtin: $bk not found; build first" >&2; exit 2; }
out_dir="${1:-build}/builtin-out"
mkdir -p "$out_dir"
status=0
rows=()
# row STEP SHOWS EXPECTED CAME_OUT OK(0|1)
row() {
  local mark=ok
  [ "$5" -eq 0 ] || { mark=UNEXPECTED; status=1; }
  rows+=("$1|$2|$3|$4|$mark")
}
quality() { sed -n 's/.*"quality": "\([a-z]*\)".*/\1/p' "$1" | head -n 1; }

echo "== 1. physical materials: every check must be as expected"
out=$("$bk" check data/materials/*.json); rc=$?
echo "$out"
n=$(ls data/materials/*.json | wc -l)
row "check data/materials/*.json" "the property checks on $n built-in materials" \
    "every check as expected (exit 0)" "exit $rc" $((rc != 0))
echo
echo "== 2. course-notes forms: each must fail where the notes simplify"
for f in data/materials/course_notes/*.json; do
  out=$("$bk" check "$f"); rc=$?
  echo "$out"
  failed=$(awk '$2 == "FAIL" {printf "%s%s", s, $1; s = ", "}' <<<"$out")
  row "check $(basename "$f")" "the notes' simplification is caught" \
      "a check fails (exit 1)" "exit $rc${failed:+: $failed FAIL}" $((rc != 1))
done
echo
echo "== 3. a fit the model can explain: MERL dark-red-paint (Neural-BRDF network), 2 GGX lobes"
fit3="$out_dir/dark-red-paint_fit.json"
"$bk" fit data/nbrdf/dark-red-paint.h5 --model ggx --lobes 2 -o "$fit3"; rc=$?
q=$(quality "$fit3" 2>/dev/null)
echo "figures: ${fit3%.json}_residual.png, ${fit3%.json}_residual_slices.png, ${fit3%.json}_residual_scatter.png"
ok=1; [ $rc -eq 0 ] && [ "$q" = good ] && ok=0
row "fit dark-red-paint.h5 --model ggx --lobes 2" "fitting 909,696 MERL samples, with figures" \
    "good fit, energy check passes (exit 0)" "${q:-no fit} fit, exit $rc" $ok
echo
echo "== 4. a fit the model cannot explain: Cornell cayman (ASTM E1392), one Cook-Torrance lobe"
fit4="$out_dir/cayman_fit.json"
"$bk" fit data/measured/cayman.astm --model cook-torrance -o "$fit4"; rc=$?
q=$(quality "$fit4" 2>/dev/null)
echo "What this shows: cayman's measured lobe is not one a Beckmann Cook-Torrance lobe plus Lambert"
echo "can follow; the fit says so itself (grade poor, alpha at the start grid's floor) rather than"
echo "reporting a small error carried by the specular peak."
ok=1; [ $rc -eq 0 ] && [ "$q" = poor ] && ok=0
row "fit cayman.astm --model cook-torrance" "a model that cannot explain the data says so" \
    "poor fit, with a warning (exit 0)" "${q:-no fit} fit, exit $rc" $ok
echo
echo "== 5. GLSL and scenes: the built-in scenes, raster (generated GLSL) against the CPU reference"
"$bk" glsl data/materials/gold_beckmann_smith.json -o "$out_dir/gold.glsl"; rc=$?
[ $rc -eq 0 ] && echo "wrote $out_dir/gold.glsl"
row "glsl gold_beckmann_smith.json" "GLSL export of a material" "exit 0" "exit $rc" $((rc != 0))
for scene in $("$bk" render --list | cut -d' ' -f1); do
  out=$("$bk" render "$scene" --compare -o "$out_dir/$scene.exr" 2>&1); rc=$?
  echo "$out"
  verdict=$(sed -n 's/^image check .*: \([a-zA-Z]*\)$/image check \1/p' <<<"$out" | head -n 1)
  row "render $scene --compare" "every raster pixel within its tolerance of the C++ shading" "image check pass (exit 0)" \
      "${verdict:-no verdict}, exit $rc" $((rc != 0))
done
echo
echo "== summary"
{
  echo "step|what it shows|expected|came out|verdict"
  for r in "${rows[@]}"; do echo "$r"; done
} | awk -F'|' '{ for (i = 1; i <= NF; ++i) { cell[NR, i] = $i; if (length($i) > w[i]) w[i] = length($i) } n = NR; f = NF }
           END { for (r = 1; r <= n; ++r) { line = ""
                   for (i = 1; i <= f; ++i) line = line sprintf(i < f ? "%-" w[i] "s  " : "%s", cell[r, i])
                   sub(/ +$/, "", line); print line } }'
echo
[ $status -eq 0 ] && echo "run-builtin: OK, every step as expected" || echo "run-builtin: FAILED: a step came out otherwise (UNEXPECTED above)"
exit $status
