#!/usr/bin/env bash
# determinism.sh ISOHULL WORKDIR: every command writes the same bytes whatever the thread count
# and the backend, on random fields (uniform noise, with missing values) in every dimension it
# takes: extract (1D to 6D), interval (1D to 4D), slice (of 3D to 5D meshes: a time, an axis, an
# oblique plane), morph, render, view --headless (the embedded extractor against the CPU's).
# The backends are the CPU and Vulkan on the first device (lavapipe in CI); without a Vulkan
# device only the thread counts are compared.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
cd "$dir"
/usr/bin/python3 - <<'PY'
import numpy as np
rng = np.random.default_rng(20261216)
shapes = {1: (97,), 2: (23, 19), 3: (13, 11, 12), 4: (7, 8, 6, 9), 5: (5, 6, 4, 5, 6), 6: (4, 3, 4, 3, 4, 5)}
for d, shape in shapes.items():
    f = rng.uniform(-1, 1, shape).astype(np.float32)
    f.flat[rng.integers(0, f.size, max(1, f.size // 40))] = np.nan
    np.save("r%d.npy" % d, f)
np.save("a3.npy", rng.uniform(-1, 1, (14, 13, 12)).astype(np.float32))
np.save("b3.npy", rng.uniform(-1, 1, (14, 13, 12)).astype(np.float32))
PY
backends=(cpu)
"$isohull" extract r3.npy --iso 0 --backend vulkan --quiet --out probe.off 2>/dev/null && backends+=(vulkan)
same() {  # same FILE...: all the same bytes as the first
  local first=$1
  shift
  for f in "$@"; do cmp "$first" "$f" || { echo "determinism: $f differs from $first" >&2; exit 1; }; done
}
variants() {  # variants NAME EXT COMMAND...: the command once per backend and thread count, then same
  local name=$1 ext=$2 files=()
  shift 2
  for b in "${backends[@]}"; do
    for t in 1 3; do
      "$isohull" "$@" --backend "$b" --threads "$t" --quiet --out "$name.$b.$t.$ext"
      files+=("$name.$b.$t.$ext")
    done
  done
  same "${files[@]}"
}
for d in 1 2 3 4 5 6; do variants "extract$d" off extract "r$d.npy" --iso 0.1; done
for d in 1 2 3 4; do variants "interval$d" vtu interval "r$d.npy" --levels -0.3,0,0.4; done
for d in 3 4 5; do
  "$isohull" extract "r$d.npy" --iso 0.1 --quiet --out "m$d.ihmesh"
  for slice in "--t 2.5" "--axis 0 --at 1.25" "--hyperplane $(seq -s, 1 "$d" | sed 's/[0-9]*/0.5/g;s/^0.5/1/'):2"; do
    files=()
    for b in "${backends[@]}"; do
      # shellcheck disable=SC2086
      "$isohull" slice "m$d.ihmesh" $slice --backend "$b" --quiet --out "s$d.$b.off"
      files+=("s$d.$b.off")
    done
    same "${files[@]}"
  done
done
# The summary's volumes, summed in chunks of a million simplices worked out on the threads: the
# same digits for 1, 2 and 3 threads (1.70 M tetrahedra, two chunks), and those of the mesh
# written (each band's count, and the volumes from NumPy's determinants).
for t in 1 2 3; do
  "$isohull" interval --expr "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" --dims 128,128,128 --bounds 0:1,0:1,0:1 --levels 0,0.1,0.2 \
    --backend cpu --threads "$t" --stats --quiet --out "gyroid$t.npy" | grep -o '"volume":.*"threads"' >"volumes$t.txt"
done
same volumes1.txt volumes2.txt volumes3.txt
/usr/bin/python3 - <<'PY'
import json
import numpy as np
stats = json.loads("{" + open("volumes3.txt").read().strip().removesuffix(',"threads"') + "}")
v, s, band = (np.load("gyroid3.%s.npy" % a) for a in ("vertices", "simplices", "band"))
assert len(s) > 1 << 20, len(s)  # two chunks
assert np.bincount(band).tolist() == [b["simplices"] for b in stats["bands"]], stats
p = v[s].astype(np.float64)
vol = np.linalg.det(p[:, 1:] - p[:, :1]) / 6
for k, b in enumerate(stats["bands"]):
    assert abs(vol[band == k].sum() - b["volume"]) < 1e-9 * b["volume"], (k, vol[band == k].sum(), b)
assert abs(vol.sum() - stats["volume"]) < 1e-9 * stats["volume"], (vol.sum(), stats["volume"])
PY
for t in 1 3; do "$isohull" morph a3.npy b3.npy --iso 0.1 --frames 3 --threads "$t" --quiet --out "morph$t.%d.off"; done
for k in 0 1 2; do same "morph1.$k.off" "morph3.$k.off"; done
files=()
for b in "${backends[@]}"; do
  "$isohull" render r3.npy --iso 0.1 --size 160x120 --backend "$b" --png "render.$b.png" --quiet
  files+=("render.$b.png")
done
"$isohull" render r3.npy --iso 0.1 --size 160x120 --png render.again.png --quiet
same "${files[@]}" render.again.png
if "$isohull" view --help >/dev/null 2>&1; then
  files=()
  for b in "${backends[@]}"; do
    env -u DISPLAY "$isohull" view r3.npy --iso 0.1 --size 160x120 --headless --backend "$b" --script "screenshot view.$b.png" --quiet >/dev/null
    files+=("view.$b.png")
  done
  same "${files[@]}"
fi
echo "determinism: extract 1D-6D, interval 1D-4D (and its volumes), slice 3D-5D, morph, render, view: the same bytes on ${backends[*]} with 1 and 3 threads"
