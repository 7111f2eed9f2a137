#!/usr/bin/env bash
# time_series.sh ISOHULL WORKDIR: --time-series stacks NRRD frames into a 4D volume (a u8 ramp
# along z that rises frame by frame) whose isosurface is a valid 3-manifold; a frame of another
# size is a one-line error naming it.
set -eu
cli=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
frame() {  # frame FILE SIZES VALUES-PER-Z-SLICE SHIFT
  printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: %s\nencoding: raw\n\n' "$2" >"$1"
  for z in 0 1 2 3; do
    for _ in $(seq "$3"); do printf "\\$(printf '%03o' $((z * 60 + $4)))" >>"$1"; done
  done
}
frame "$dir/f0.nrrd" "6 5 4" 30 0
frame "$dir/f1.nrrd" "6 5 4" 30 20
frame "$dir/f2.nrrd" "6 5 4" 30 40
"$cli" extract --time-series "$dir/f*.nrrd" --times 0,1,3 --iso 100 --validate --stats --quiet --out "$dir/s.off" >"$dir/stats.json"
grep -q '"dim":4' "$dir/stats.json" && grep -q '"manifold":true' "$dir/stats.json" && grep -q '"boundary_on_grid_boundary":true' "$dir/stats.json"
frame "$dir/f3.nrrd" "6 5 3" 30 60
if "$cli" extract --time-series "$dir/f*.nrrd" --iso 100 2>"$dir/err"; then echo "a mismatched frame was accepted"; exit 1; fi
grep -q 'f3.nrrd: a 6x5x3 u8 frame, unlike the 6x5x4 u8 of' "$dir/err" && [ "$(wc -l <"$dir/err")" -eq 1 ]
