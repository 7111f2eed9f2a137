#!/usr/bin/env bash
# slice_frame.sh ISOHULL WORKDIR: a 4D isosurface sliced at a stored time step has the counts of
# that frame's own 3D isosurface (the pure-hull one; Lemma 2), and between steps it validates.
set -eu
isohull=$1 dir=$2
mkdir -p "$dir"
count() { sed -E 's/.*"vertices":([0-9]+),"simplices":([0-9]+).*/\1 \2/'; }
# 9 time steps over [-1, 1]: step 4 is t = 0, where the field is x^2+y^2+(z-0.1)^2.
"$isohull" extract --expr "x^2+y^2+(z-0.1)^2+t^3" --dims 17,15,13,9 --iso 0.4 --quiet --out "$dir/m.ihmesh"
frame=$("$isohull" extract --expr "x^2+y^2+(z-0.1)^2" --dims 17,15,13 --iso 0.4 --pure-hull --stats --out "$dir/frame.off" | count)
slice=$("$isohull" slice "$dir/m.ihmesh" --t 0 --stats --validate --out "$dir/slice.off" | count)
echo "frame: $frame, slice: $slice"
[ "$frame" = "$slice" ]
"$isohull" slice "$dir/m.ihmesh" --t 0.123 --validate --quiet --out "$dir/between.vtu"
echo "same counts"
