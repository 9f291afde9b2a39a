#!/usr/bin/env bash
# make_hostile.sh DIR: writes the inputs too large to keep in the repository into DIR.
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
