#!/usr/bin/env bash
# rectilinear.sh ISOHULL WORKDIR: --coords puts a raw volume's vertices on uneven coordinates.
# A 6 x 5 x 4 u8 ramp along z (0, 60, 120, 180) cut at 100 crosses between z = 10 and z = 40
# at t = 2/3: every vertex has z = 10 + 30 * (2/3) = 30, x and y on the uniform grid.
set -eu
cli=$1 dir=$2
mkdir -p "$dir"
: >"$dir/ramp.raw"
for z in 0 1 2 3; do
  for _ in $(seq 30); do printf "\\$(printf '%03o' $((z * 60)))" >>"$dir/ramp.raw"; done
done
printf '0\n10\n40 # uneven\n100\n' >"$dir/z.txt"
"$cli" extract "$dir/ramp.raw" --type u8 --dims 6,5,4 --coords 2="$dir/z.txt" --iso 100 --validate --stats --quiet --out "$dir/r.off" >"$dir/stats.json"
grep -q '"manifold":true' "$dir/stats.json"
awk 'NR > 2 && NF == 3 { if ($3 < 29.9999 || $3 > 30.0001) { print "z is " $3; bad = 1 } n++ } END { exit bad || n != 30 }' "$dir/r.off"
