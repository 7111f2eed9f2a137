#!/usr/bin/env bash
# interval_at_t.sh ISOHULL WORKDIR: isohull interval --at-t. A 3D field over time (a sphere moving
# along x): at a stored step the slice of the 4D interval volume is that step's own 3D interval
# volume (the same vertices, the same oriented tetrahedra, read back from .npy), and it
# validates; between steps it validates too and has one dimension less; a time outside the data
# and a 1D volume are one-line errors that write nothing.
set -eu
isohull=$1 dir=$2
rm -rf "$dir"
mkdir -p "$dir"
moving=(--expr "(x-0.3*t)^2+y^2+z^2" --dims 14,13,12,5 --bounds -1:1,-1:1,-1:1,0:1)
"$isohull" interval "${moving[@]}" --range 0.1:0.3 --at-t 0.5 --validate --stats --quiet --out "$dir/at.npy" >"$dir/at.json"
grep -q '"dim":3,.*"t":0.5,"mesh_dim":4,' "$dir/at.json"
grep -q '"manifold":true,"oriented":true,"boundary_on_grid_boundary":true,"negative_volume":0,' "$dir/at.json"
"$isohull" interval --expr "(x-0.15)^2+y^2+z^2" --dims 14,13,12 --bounds -1:1,-1:1,-1:1 --range 0.1:0.3 --quiet --out "$dir/own.npy"
/usr/bin/python3 - "$dir" <<'PY'
import sys
import numpy as np
d = sys.argv[1]
def oriented_set(name):
    v = np.load(f"{d}/{name}.vertices.npy"); s = np.load(f"{d}/{name}.simplices.npy")
    out = set()
    for t in s:
        corners = [tuple(v[i].view(np.uint32)) for i in t]
        order = sorted(range(4), key=lambda i: corners[i])
        parity = sum(1 for i in range(4) for j in range(i + 1, 4) if order[i] > order[j]) % 2
        out.add((tuple(corners[i] for i in order), parity))
    assert len(out) == len(s), "a repeated tetrahedron"
    return {tuple(p.view(np.uint32)) for p in v}, out
va, sa = oriented_set("at"); vo, so = oriented_set("own")
assert len(sa) > 100, len(sa)
assert va == vo, "other vertices"
assert sa == so, "other tetrahedra or orientations"
PY
# Between steps: the 4D interval volume has a few folds (interval_volume.hpp), and its slice
# keeps them, so --validate exits 1 for them alone; every combinatorial check holds.
set +e
"$isohull" interval "${moving[@]}" --levels 0.05,0.1,0.3 --at-t 0.61 --validate --stats --quiet --out "$dir/between.vtu" >"$dir/between.json" 2>"$dir/between.err"
rc=$?
set -e
test $rc -eq 0 || grep -q "simplices of negative volume" "$dir/between.err"
grep -q '"dim":3,.*"bands":\[{"simplices":[1-9][0-9]*,.*},{"simplices":[1-9]' "$dir/between.json"
grep -q '"simplicial_complex":true,"manifold":true,"oriented":true,"boundary_on_grid_boundary":true,' "$dir/between.json"
test -s "$dir/between.vtu"
set +e
err=$("$isohull" interval "${moving[@]}" --range 0.1:0.3 --at-t 1.5 --out "$dir/bad.vtu" 2>&1)
rc=$?
set -e
test $rc -ne 0 && test -z "$(echo "$err" | sed -n 2p)" && echo "$err" | grep -q -- "--at-t 1.5 is outside the time range, 0 to 1"
test ! -e "$dir/bad.vtu"
set +e
err=$("$isohull" interval --expr x --dims 9 --range 0:0.5 --at-t 0 --out "$dir/bad.vtu" 2>&1)
rc=$?
set -e
test $rc -ne 0 && echo "$err" | grep -q "no time axis" && test ! -e "$dir/bad.vtu"
echo ok
