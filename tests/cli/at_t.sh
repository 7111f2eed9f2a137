#!/usr/bin/env bash
# at_t.sh ISOHULL WORKDIR: extract --at-t at a stored time step writes that frame's own 3D
# isosurface (the pure-hull one; Lemma 2): the same oriented triangles at the same positions;
# between steps the slice validates, from --expr and from --time-series input alike.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
# 9 time steps over [-1, 1]: step 4 is t = 0, where the field is x^2+y^2+(z-0.1)^2.
"$isohull" extract --expr "x^2+y^2+(z-0.1)^2+t^3" --dims 17,15,13,9 --iso 0.4 --at-t 0 --quiet --out "$dir/slice.off"
"$isohull" extract --expr "x^2+y^2+(z-0.1)^2" --dims 17,15,13 --iso 0.4 --pure-hull --quiet --out "$dir/frame.off"
/usr/bin/python3 - "$dir/slice.off" "$dir/frame.off" <<'PY'
import sys
def oriented_triangles(path):
    words = open(path).read().split()
    assert words[0] == "OFF", path
    nv, nf = int(words[1]), int(words[2])
    v = [tuple(words[4 + 3 * i: 7 + 3 * i]) for i in range(nv)]
    f, at = [], 4 + 3 * nv
    for _ in range(nf):
        assert words[at] == "3"
        tri = [v[int(w)] for w in words[at + 1: at + 4]]
        k = tri.index(min(tri))  # the same triangle, the same orientation, whatever its first vertex
        f.append(tuple(tri[k:] + tri[:k]))
        at += 4
    return sorted(f)
a, b = (oriented_triangles(p) for p in sys.argv[1:3])
assert a and a == b, (len(a), len(b))
print(len(a), "triangles, the same oriented set")
PY
"$isohull" extract --expr "x^2+y^2+(z-0.1)^2+t^3" --dims 17,15,13,9 --iso 0.4 --at-t 0.123 --validate --quiet --out "$dir/between.vtu"
# NRRD frames stacked in time: a u8 ramp along z rising from frame to frame.
frame() {  # frame FILE SHIFT
  printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 4\nencoding: raw\n\n' >"$1"
  for z in 0 1 2 3; do
    for _ in $(seq 30); do printf "\\$(printf '%03o' $((z * 60 + $2)))" >>"$1"; done
  done
}
frame "$dir/f0.nrrd" 0 && frame "$dir/f1.nrrd" 20 && frame "$dir/f2.nrrd" 40
"$isohull" extract --time-series "$dir/f*.nrrd" --times 0,1,3 --iso 100 --at-t 2 --validate --stats --out "$dir/series.off" >"$dir/series.json"
grep -q '"dim":3,.*"mesh_dim":4,.*"t":2,.*"manifold":true,"oriented":true,"boundary_on_grid_boundary":true' "$dir/series.json"
echo "at-t ok"
