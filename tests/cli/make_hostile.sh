#!/usr/bin/env bash
# make_hostile.sh DIR [NETWORK.h5 MAKE_NBRDF_VARIANT]: writes the inputs too large to keep in
# the repository into DIR; with a network and the variant tool, also the hostile networks.
set -eu
dir=$1
mkdir -p "$dir"
repeat() { printf "%${2}s" "" | tr ' ' "$1"; }
# D1: a fit block nested 130k levels deep (400 KB)
{ printf '{"model": "lambert", "kd": 0.5, "fit": {"a": '; repeat '[' 130000; repeat ']' 130000; printf '}}\n'; } >"$dir/deep_fit.json"
# D1 in a scene: an inline material with the same fit block
{
  printf '{"camera": {"position": [0, 1, 4], "fov_y": 40}, "materials": {"m": {"model": "lambert", "kd": 0.5, "fit": {"a": '
  repeat '[' 130000; repeat ']' 130000
  printf '}}}, "objects": [{"type": "sphere", "radius": 1, "material": "m"}], '
  printf '"lights": [{"type": "point", "position": [2, 3, 2], "intensity": 10}]}\n'
} >"$dir/deep_scene.json"
# D2: one 200k-character line in a .fit file
{ printf 'blue-acrylic = Aggregate(Lambertian(albedo = [0.0143, 0.033, 0.'; repeat '1' 200000; printf ']))\n'; } >"$dir/long_line.fit"
{ printf 'x'; repeat 'a' 200000; printf ' = Aggregate(\n'; } >"$dir/long_name.fit"
# a material file that is one long JSON string: the error quotes only an excerpt
{ printf '"'; repeat 'a' 100000; printf '"\n'; } >"$dir/long_string.json"

# issue 31: Neural-BRDF networks with hostile sidecars and weights
if [ $# -ge 3 ]; then
  net=$2; variant=$3
  json=${net%.h5}.json
  for n in deep_sidecar deep100_sidecar units_string units_float array_sidecar; do cp "$net" "$dir/$n.h5"; done
  # a 300k-deep array inside layers[0] (nlohmann's recursive copy overflowed the stack), and 100
  { printf '{"class_name": "Sequential", "config": {"layers": [{"x": '; repeat '[' 300000; repeat ']' 300000; printf '}]}}\n'; } >"$dir/deep_sidecar.json"
  { printf '{"class_name": "Sequential", "config": {"layers": [{"x": '; repeat '[' 100; repeat ']' 100; printf '}]}}\n'; } >"$dir/deep100_sidecar.json"
  sed 's/"units": 21,/"units": "21",/' "$json" >"$dir/units_string.json"
  sed 's/"units": 21,/"units": 21.5,/' "$json" >"$dir/units_float.json"
  printf '[1, 2, 3]\n' >"$dir/array_sidecar.json"
  "$variant" "$net" "$dir/dense_4.h5" extra-layer
  cp "$json" "$dir/dense_4.json"
  "$variant" "$net" "$dir/overflow.h5" scale 1e30
fi
