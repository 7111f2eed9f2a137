#!/usr/bin/env bash
# morph.sh ISOHULL WORKDIR: the paper's Figure 11, a sphere into a torus into two spheres, by
# morph's blend of two fields; Euler characteristics 2, 0 and 4 at t = 0, 0.5 and 1. Fields
# and isovalues as README.md derives them: every level set of the blend is a surface of
# revolution about the z axis whose profile is two mirrored disks, on the axis at t = 0, off
# it at t = 0.5, apart at t = 1. Then: the same bytes for 1 and 2 threads; files in, the same
# frames; one-line errors.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
fields=(--expr-a '(sqrt(x^2+y^2)-0.8)^2+z^2' --expr-b '0.85*(x^2+y^2+(abs(z)-0.7)^2)' --dims 73,73,49 --bounds -1.8:1.8,-1.8:1.8,-1.2:1.2)
"$isohull" morph "${fields[@]}" --iso 0.73,0.053125 --frames 5 --validate --stats --quiet --out "$dir/morph_%04d.vtu" >"$dir/stats.json"
/usr/bin/python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
frames = json.load(open(d + "/stats.json"))["frames"]
assert [f["t"] for f in frames] == [0, 0.25, 0.5, 0.75, 1], frames
chi = [f["euler_characteristic"] for f in frames]
print("euler characteristics", chi)
assert (chi[0], chi[2], chi[4]) == (2, 0, 4), chi
assert all(f["manifold"] and f["oriented"] and f["boundary_ridges"] == 0 for f in frames), frames
PY
grep -c '<DataSet' "$dir/morph.pvd" | grep -qx 5
# The blend on 1 and 2 threads (the field has several of its 64 Ki-vertex pieces): the same bytes.
for threads in 1 2; do
  mkdir "$dir/threads$threads"
  "$isohull" morph "${fields[@]}" --iso 0.73,0.053125 --frames 3 --threads $threads --quiet --out "$dir/threads$threads/m_%d.vtu"
done
diff -r "$dir/threads1" "$dir/threads2"
# A torus (A) into two spheres (B) from .npy files: --iso A alone is both isovalues.
/usr/bin/python3 - "$dir" <<'PY'
import struct, sys
def npy(path, n, f):
    header = "{'descr': '<f4', 'fortran_order': False, 'shape': (%d, %d, %d), }" % (n, n, n)
    header += " " * (63 - len(header) % 64) + "\n"
    with open(path, "wb") as out:
        out.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header.encode())
        h = 2.4 / (n - 1)
        for i in range(n):          # C order: the first index is the slowest, axis 2 (z)
            for j in range(n):
                out.write(struct.pack("<%df" % n, *(f(-1.2 + k * h, -1.2 + j * h, -1.2 + i * h) for k in range(n))))
npy(sys.argv[1] + "/torus.npy", 33, lambda x, y, z: ((x * x + y * y) ** 0.5 - 0.6) ** 2 + z * z)
npy(sys.argv[1] + "/spheres.npy", 33, lambda x, y, z: x * x + y * y + (abs(z) - 0.6) ** 2)
npy(sys.argv[1] + "/small.npy", 9, lambda x, y, z: x)
PY
"$isohull" morph "$dir/torus.npy" "$dir/spheres.npy" --iso 0.09 --steps 5 --frames 2 --validate --stats --quiet --out "$dir/files-%d.off" >"$dir/files.json"
grep -q '"euler_characteristic":0.*"euler_characteristic":4' "$dir/files.json"
[ -f "$dir/files-1.off" ] && [ ! -e "$dir/files.pvd" ]  # a collection for .vtu frames only
# Errors: one line, exit 1, nothing written.
mkdir "$dir/bad"
fail() {  # fail PATTERN ARGS...: morph fails with one line matching PATTERN
  local want=$1; shift
  if "$isohull" morph "$@" 2>"$dir/err"; then echo "accepted: $*"; exit 1; fi
  [ "$(wc -l <"$dir/err")" -eq 1 ] && grep -q -- "$want" "$dir/err" || { echo "for $*:"; cat "$dir/err"; exit 1; }
}
fail "give one frame number conversion" "${fields[@]}" --iso 0.5 --frames 3 --out "$dir/bad/m.vtu"
fail "is not ALPHA or ALPHA0,ALPHA1" "${fields[@]}" --iso 1,2,3 --frames 3 --out "$dir/bad/m%d.vtu"
fail "--steps 1: give 2 or more" "${fields[@]}" --iso 0.5 --steps 1 --frames 3 --out "$dir/bad/m%d.vtu"
fail "small.npy differ in shape: 33x33x33 and 9x9x9" "$dir/torus.npy" "$dir/small.npy" --iso 0.5 --frames 3 --out "$dir/bad/m%d.vtu"
fail "two files A B or --expr-a and --expr-b" "$dir/torus.npy" --expr-b y --dims 4,4 --iso 0 --frames 2 --out "$dir/bad/m%d.vtu"
[ -z "$(ls -A "$dir/bad")" ] || { echo "an error wrote:"; ls "$dir/bad"; exit 1; }
echo "morph ok"
