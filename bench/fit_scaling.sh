#!/usr/bin/env bash
# bench/fit_scaling.sh [BUILD_DIR] [RUNS]: issue 37's scaling table. `brdfkit fit TABLE --model
# ggx -v` on gold_ggx measured at 1% noise, as CSV at random directions and as a MERL table
# (the full grid with bins dropped at random, --missing), at 1e4, 1e5 and 1e6 samples; each
# stage's time as `fit -v` prints it (the least of RUNS runs, default 3), and each stage's
# log-log slope from 1e4 to 1e6 (least squares over the three sizes: 1 is linear). A MERL
# table is the whole grid whatever its valid bins (its read is of 1,458,000 bins at every size),
# and its 1e6 row is the grid's 80-degree cut-off, 910k bins.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-3}
bk=$build/cli/brdfkit
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
material=data/materials/gold_ggx.json

# time_of LOG LABEL: the seconds `fit -v` printed for the stage whose line starts with LABEL
time_of() { sed -n "s/^brdfkit fit: $2[^:]*: \([0-9.e+-]*\) s$/\1/p" "$1" | head -1; }

declare -A best
measure_row() {  # measure_row FORMAT N FILE
  local format=$1 n=$2 file=$3 r stage t
  for ((r = 0; r < runs; r++)); do
    "$bk" fit "$file" --model ggx -v -o "$work/fit.json" 2> "$work/log" > /dev/null || true
    for stage in "read the data" "fit" "wrote the residual image"; do
      t=$(time_of "$work/log" "$stage")
      [ -n "$t" ] || { echo "fit_scaling: no \"$stage\" time in:" >&2; cat "$work/log" >&2; exit 1; }
      local key="$format,$n,$stage"
      if [ -z "${best[$key]:-}" ] || awk -v a="$t" -v b="${best[$key]}" 'BEGIN { exit !(a < b) }'
      then best[$key]=$t; fi
    done
  done
  printf '| %s | %s | %s | %s | %s |\n' "$format" "$n" "${best[$format,$n,read the data]}" \
    "${best[$format,$n,fit]}" "${best[$format,$n,wrote the residual image]}"
}

echo "| data | samples | read the data (s) | the fit (s) | residual image and figures (s) |"
echo "| --- | --- | --- | --- | --- |"
for n in 10000 100000 1000000; do
  "$bk" measure "$material" --grid "random:$n" --noise 0.01 -o "$work/t$n.csv" > /dev/null 2>&1
  measure_row csv "$n" "$work/t$n.csv"
done
# the MERL grid's 1,458,000 bins, of which 910k lie within the fit's 80 degrees: --missing keeps
# about 1e4 and 1e5 of those
for keep in 10000 100000 910000; do
  missing=$(awk -v k="$keep" 'BEGIN { printf "%.6f", 1 - k / 910000 }')
  "$bk" measure "$material" --grid merl --noise 0.01 --missing "$missing" \
    -o "$work/t$keep.binary" > /dev/null 2>&1
  measure_row merl "$keep" "$work/t$keep.binary"
done

echo
echo "| data | read the data | the fit | residual image and figures |"
echo "| --- | --- | --- | --- |"
for format in csv merl; do
  sizes=(10000 100000 1000000)
  [ "$format" = merl ] && sizes=(10000 100000 910000)
  line="| $format slope"
  for stage in "read the data" "fit" "wrote the residual image"; do
    pts=""
    for n in "${sizes[@]}"; do pts+="$n ${best[$format,$n,$stage]} "; done
    line+=" | $(echo "$pts" | awk '{ for (i = 1; i < NF; i += 2) { x = log($i); y = log($(i + 1));
      n++; sx += x; sy += y; sxx += x * x; sxy += x * y } }
      END { printf "%.2f", (n * sxy - sx * sy) / (n * sxx - sx * sx) }')"
  done
  echo "$line |"
done
