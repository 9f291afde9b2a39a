#!/usr/bin/env bash
# scripts/make-torus-obj.sh [OUT] [MAJOR_SEGMENTS] [MINOR_SEGMENTS]: writes a torus (major radius
# 0.6, minor radius 0.25, about the y axis) as a Wavefront OBJ, positions only: brdfkit computes
# area-weighted vertex normals. data/scenes/torus.obj is its output with the defaults.
set -euo pipefail
out=${1:-data/scenes/torus.obj}
nu=${2:-48}
nv=${3:-24}
awk -v nu="$nu" -v nv="$nv" 'BEGIN {
  pi = atan2(0, -1); R = 0.6; r = 0.25
  printf "# a torus, R %g, r %g, %d x %d segments (scripts/make-torus-obj.sh)\n", R, r, nu, nv
  for (i = 0; i < nu; ++i)
    for (j = 0; j < nv; ++j) {
      u = 2 * pi * i / nu; v = 2 * pi * j / nv
      printf "v %.6f %.6f %.6f\n", (R + r * cos(v)) * cos(u), r * sin(v), (R + r * cos(v)) * sin(u)
    }
  for (i = 0; i < nu; ++i)
    for (j = 0; j < nv; ++j) {
      a = i * nv + j + 1; b = ((i + 1) % nu) * nv + j + 1
      c = ((i + 1) % nu) * nv + (j + 1) % nv + 1; d = i * nv + (j + 1) % nv + 1
      printf "f %d %d %d\nf %d %d %d\n", a, d, c, a, c, b
    }
}' > "$out.tmp"
mv "$out.tmp" "$out"
