#!/usr/bin/env bash
# inputs.sh ISOHULL WORKDIR [vulkan]: extract with several INPUT files writes the k-th file's mesh
# to the --out pattern's file k, each the bytes that the file alone gives (NRRD and .npy, 3D of
# three sizes and two types, NaN, a 4D file; on lavapipe too, where each file after the first is
# uploaded ahead while the one before is extracted: --stats says so), one --stats line each in
# order; bad lists are one-line errors that write nothing, also when a file part-way is bad.
set -eu
isohull=$1 dir=$2 vulkan=${3:-}
rm -rf "$dir" && mkdir -p "$dir/in" "$dir/out" "$dir/one" "$dir/bad"
/usr/bin/python3 - "$dir/in" <<'PY'
import sys
import numpy as np
d = sys.argv[1]
def grid(*n):
    axes = [np.linspace(-1, 1, k) for k in n]
    return np.meshgrid(*axes[::-1], indexing="ij")[::-1]  # axis 0 fastest: arrays are [z, y, x]
x, y, z = grid(40, 36, 30)
np.save(d + "/a.npy", (x**2 + y**2 + z**2).astype(np.float32))
x, y, z = grid(23, 29, 31)
b = (x - 0.3)**2 + y**2 + z**2
b[10:14, 10:14, 5:9] = np.nan
np.save(d + "/b.npy", b.astype(np.float64))
x, y, z = grid(50, 44, 38)
c = ((x**2 + 0.5 * y**2 + z**2) * 100).astype(np.uint16)
with open(d + "/c.nrrd", "wb") as f:
    f.write(b"NRRD0004\ntype: uint16\ndimension: 3\nsizes: 50 44 38\nendian: little\nencoding: raw\n\n")
    f.write(c.tobytes())
x, y, z, t = grid(9, 8, 7, 6)
np.save(d + "/d4.npy", (x**2 + y**2 + z**2 + t**2).astype(np.float32))
PY
files=("$dir/in/a.npy" "$dir/in/b.npy" "$dir/in/c.nrrd" "$dir/in/a.npy")  # a repeat, of other sizes between
backends=(cpu)
[ -n "$vulkan" ] && backends+=(vulkan)
for b in "${backends[@]}"; do
  for ext in ply npy; do
    "$isohull" extract "${files[@]}" --iso 0.3 --validate --quiet --backend "$b" --out "$dir/out/${b}_%d.$ext"
    for k in "${!files[@]}"; do
      "$isohull" extract "${files[$k]}" --iso 0.3 --quiet --backend cpu --out "$dir/one/$k.$ext"
      if [ "$ext" = npy ]; then
        cmp "$dir/out/${b}_$k.vertices.npy" "$dir/one/$k.vertices.npy" && cmp "$dir/out/${b}_$k.simplices.npy" "$dir/one/$k.simplices.npy"
      else
        cmp "$dir/out/${b}_$k.$ext" "$dir/one/$k.$ext"
      fi
    done
  done
  # Dimensions may differ from one file to the next.
  "$isohull" extract "$dir/in/d4.npy" "$dir/in/a.npy" "$dir/in/d4.npy" --iso 0.5 --validate --quiet --backend "$b" --out "$dir/out/${b}4_%02d.off"
  "$isohull" extract "$dir/in/d4.npy" --iso 0.5 --quiet --out "$dir/one/d4.off"
  "$isohull" extract "$dir/in/a.npy" --iso 0.5 --quiet --out "$dir/one/a5.off"
  cmp "$dir/out/${b}4_00.off" "$dir/one/d4.off" && cmp "$dir/out/${b}4_01.off" "$dir/one/a5.off" && cmp "$dir/out/${b}4_02.off" "$dir/one/d4.off"
  # --stats: a line each, in order, naming its input and its file.
  "$isohull" extract "${files[@]}" --iso 0.3 --validate --stats --quiet --backend "$b" --out "$dir/out/s_%d.ply" >"$dir/stats_$b.jsonl"
  /usr/bin/python3 - "$dir" "$b" "${files[@]}" <<'PY'
import json, sys
d, backend, files = sys.argv[1], sys.argv[2], sys.argv[3:]
lines = [json.loads(l) for l in open("%s/stats_%s.jsonl" % (d, backend))]
assert [l["input"] for l in lines] == files, lines
assert [l["batch_index"] for l in lines] == [0, 1, 2, 3] and all(l["batch_size"] == 4 for l in lines), lines
assert [l["file"] for l in lines] == [d + "/out/s_%d.ply" % k for k in range(4)], lines
assert lines[0]["simplices"] == lines[3]["simplices"] > 0 and lines[1]["simplices"] > 0 and lines[2]["simplices"] > 0, lines
assert all(l["manifold"] and l["oriented"] and l["backend"] == backend for l in lines), lines
if backend == "vulkan":  # each file after the first went to the device while the one before was extracted
    assert [l["uploads_ahead"] for l in lines] == [0, 1, 1, 1], lines
print("inputs: stats lines ok (%s)" % backend)
PY
done
# Bad lists: one line on stderr, exit 1, nothing written.
bad() {  # bad EXPECTED ARGS...
  local want=$1; shift
  if "$isohull" extract "$@" 2>"$dir/err"; then echo "accepted: $*"; exit 1; fi
  [ "$(wc -l <"$dir/err")" -eq 1 ] && grep -q -- "$want" "$dir/err" || { echo "for $*:"; cat "$dir/err"; exit 1; }
}
two=("$dir/in/a.npy" "$dir/in/b.npy")
bad "need a pattern with one %d" "${two[@]}" --iso 0.3 --out "$dir/bad/a.ply"
bad "give one isovalue" "${two[@]}" --iso 0.3,0.5 --out "$dir/bad/a_%d.ply"
bad "--at-t and --frames slice one INPUT" "${two[@]}" --iso 0.3 --at-t 0 --out "$dir/bad/a_%d.ply"
bad "--direct takes one INPUT" "${two[@]}" --iso 0.3 --direct --out "$dir/bad/a_%d.ply"
bad "give an INPUT file, --time-series or --expr" "${two[@]}" --expr x --dims 4 --iso 0.3 --out "$dir/bad/a_%d.ply"
bad "in/nope.npy: cannot open file" "${two[@]}" "$dir/in/nope.npy" --iso 0.3 --out "$dir/bad/a_%d.ply"
head -c 100 "$dir/in/a.npy" >"$dir/in/short.npy"
bad "in/short.npy: " "${two[@]}" "$dir/in/short.npy" "$dir/in/a.npy" --iso 0.3 --out "$dir/bad/a_%d.ply"
[ -n "$vulkan" ] && bad "in/short.npy: " "${two[@]}" "$dir/in/short.npy" "$dir/in/a.npy" --iso 0.3 --backend vulkan --out "$dir/bad/a_%d.ply"
mkdir "$dir/bad/a_1.ply"
bad "bad/a_1.ply: is a folder" "${two[@]}" --iso 0.3 --out "$dir/bad/a_%d.ply"
rmdir "$dir/bad/a_1.ply"
[ -z "$(ls -A "$dir/bad")" ] || { echo "a bad list wrote:"; ls -A "$dir/bad"; exit 1; }
echo "inputs ok (${backends[*]})"
