#!/usr/bin/env bash
# big_grid.sh ISOHULL WORKDIR [N]: a grid past 2^31 cells (N^3 u8, default N = 1300: 2.19 G
# cells, 2.2 GB of input), extracted on the CPU with the counts worked out by hand and the
# vertices checked where they must be. The field is x mod 256 along axis 0: at 127.5 its
# isosurface is the planes x = 127.5 + 128 m, 2 triangles a cell of each, one vertex a grid
# edge crossing them. Linear vertex indices pass 2^31 and the vertices' grid edges pass 2^32.
# The Vulkan backend's run of the same grid (82 slabs, 4.5 minutes on lavapipe) is in
# tests/README.md, too long for CI.
set -eu
isohull=$1 dir=$2 n=${3:-1300}
rm -rf "$dir" && mkdir -p "$dir"
trap 'rm -rf "$dir"' EXIT
/usr/bin/python3 - "$dir/field.raw" "$n" <<'PY'
import sys, numpy as np
path, n = sys.argv[1], int(sys.argv[2])
plane = np.broadcast_to((np.arange(n) % 256).astype(np.uint8), (n, n)).copy().tobytes()
with open(path, "wb") as f:
    for _ in range(n): f.write(plane)
PY
"$isohull" extract "$dir/field.raw" --dims $n,$n,$n --type u8 --iso 127.5 --threads 2 --stats --quiet --out "$dir/planes.npy" >"$dir/stats.json"
rm "$dir/field.raw"
/usr/bin/python3 - "$dir" "$n" <<'PY'
import json, sys, numpy as np
d, n = sys.argv[1], int(sys.argv[2])
planes = sum(1 for i in range(n - 1) if (i % 256 >= 128) != ((i + 1) % 256 >= 128))
s = json.load(open(d + "/stats.json"))
want = {"cells": (n - 1) ** 3, "active_cells": planes * (n - 1) ** 2, "vertices": planes * n * n, "simplices": 2 * planes * (n - 1) ** 2}
got = {k: s[k] for k in want}
assert got == want, (got, want)
assert s["cells"] > 2 ** 31
v = np.load(d + "/planes.vertices.npy", mmap_mode="r")
t = np.load(d + "/planes.simplices.npy", mmap_mode="r")
assert v.shape == (want["vertices"], 3) and t.shape == (want["simplices"], 3), (v.shape, t.shape)
xs = np.unique(v[:, 0])
assert list(xs) == [127.5 + 128 * m for m in range(planes)], xs
for a in (1, 2):  # the other coordinates on the grid, every grid point once a plane
    c = v[:, a]
    assert c.min() == 0 and c.max() == n - 1 and np.all(c == np.floor(c)), a
assert t.min() == 0 and t.max() == want["vertices"] - 1
print("%d^3 u8 (%d cells): %d planes, %d vertices, %d triangles, as worked out" % (n, s["cells"], planes, want["vertices"], want["simplices"]))
PY
