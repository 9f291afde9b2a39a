#!/usr/bin/env bash
# scripts/term-files.sh: the source files each term of the table (brdf/model.hpp) touches, as
# docs/layout.md's "What a term touches" table gives them. Counted outside tests/, notebooks_cpp/,
# bench/ and fuzz/: the term's own files (its C++ header and the GLSL file beside it),
# brdf/model.hpp (its entry), and every other source file whose code names its enum value
# (Enum::value).
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.glsl' | grep -vE '^(tests|notebooks_cpp|bench|fuzz)/')
row() {  # row LABEL ENUM_VALUE OWN_FILE...
  local label=$1 value=$2
  shift 2
  local own=("$@") others=() f o mine
  for f in "${sources[@]}"; do
    [[ $f == brdf/include/brdfkit/brdf/model.hpp ]] && continue
    mine=0
    for o in "${own[@]}"; do [[ $f == "$o" ]] && mine=1; done
    [[ $mine == 1 ]] && continue
    grep -q "$value\b" "$f" && others+=("\`${f##*/}\`")
  done
  local list
  list=$(IFS=,; echo "${others[*]:-}" | sed 's/,/, /g')
  echo "| $label | $(( ${#own[@]} + 1 + ${#others[@]} )) | ${list:-none} |"
}
B=brdf/include/brdfkit/brdf F=fresnel/include/brdfkit/fresnel
echo "| term | files | beyond its own files and model.hpp |"
echo "| --- | --- | --- |"
row "Fresnel \`f82_tint\`" FresnelType::f82_tint $F/f82_tint.hpp $F/f82_tint.glsl
row "Fresnel \`none\`" FresnelType::none
row "Fresnel \`dielectric\`" FresnelType::dielectric $F/dielectric.hpp $F/dielectric.glsl
row "Fresnel \`conductor\`" FresnelType::conductor $F/conductor.hpp $F/conductor.glsl
row "Fresnel \`schlick\`" FresnelType::schlick $F/schlick.hpp $F/schlick.glsl
row "D \`ggx\`" Distribution::ggx $B/ggx.hpp $B/ggx.glsl
row "D \`beckmann\`" Distribution::beckmann $B/beckmann.hpp $B/beckmann.glsl
row "D \`gaussian\`" Distribution::gaussian $B/gaussian.hpp $B/gaussian.glsl
row "G \`v_cavity\`" Masking::v_cavity $B/v_cavity.hpp $B/v_cavity.glsl
row "G \`smith_separable\`" Masking::smith_separable $B/smith.hpp $B/smith.glsl
row "G \`smith_correlated\`" Masking::smith_correlated $B/smith.hpp $B/smith.glsl
row "Smith form \`rational\`" SmithForm::rational
