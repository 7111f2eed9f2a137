#!/usr/bin/env bash
# batch.sh ISOHULL WORKDIR [vulkan]: extract --iso A,B,C writes the k-th isovalue's mesh to the
# --out pattern's file k, each the bytes that --iso alone writes (every format, .npy's two files,
# 4D with NaN, on lavapipe too), one --stats line each; bad batches are one-line errors that
# write nothing, and a write failing part-way leaves none of the batch's files.
set -eu
isohull=$1 dir=$2 vulkan=${3:-}
rm -rf "$dir" && mkdir -p "$dir/out" "$dir/one"
sphere=(--expr 'x^2+y^2+z^2' --dims 24,22,20)
isos=(0.3 0.55 0.3 3.5)  # a repeat, and one the field never reaches: an empty mesh
list=$(IFS=,; echo "${isos[*]}")
backends=(cpu)
[ -n "$vulkan" ] && backends+=(vulkan)
for b in "${backends[@]}"; do
  for ext in ply vtu npy off ihmesh; do
    normals=()
    [ "$ext" = ply ] && normals=(--normals)
    "$isohull" extract "${sphere[@]}" --iso "$list" "${normals[@]}" --validate --quiet --backend "$b" --out "$dir/out/${b}_%d.$ext"
    for k in "${!isos[@]}"; do
      "$isohull" extract "${sphere[@]}" --iso "${isos[$k]}" "${normals[@]}" --quiet --backend cpu --out "$dir/one/$k.$ext"
      if [ "$ext" = npy ]; then
        cmp "$dir/out/${b}_$k.vertices.npy" "$dir/one/$k.vertices.npy" && cmp "$dir/out/${b}_$k.simplices.npy" "$dir/one/$k.simplices.npy"
      else
        cmp "$dir/out/${b}_$k.$ext" "$dir/one/$k.$ext"
      fi
    done
  done
  # 4D with missing values (NaN inside a ball).
  hollow=(--expr 'x^2+y^2+z^2+t^2 < 0.1 ? 0/0 : x+2*y-z+0.5*t' --dims 9,8,7,6)
  "$isohull" extract "${hollow[@]}" --iso 0.2,-0.4 --validate --quiet --backend "$b" --out "$dir/out/${b}4_%02d.off"
  "$isohull" extract "${hollow[@]}" --iso 0.2 --quiet --out "$dir/one/h0.off"
  "$isohull" extract "${hollow[@]}" --iso -0.4 --quiet --out "$dir/one/h1.off"
  cmp "$dir/out/${b}4_00.off" "$dir/one/h0.off" && cmp "$dir/out/${b}4_01.off" "$dir/one/h1.off"
done
# --stats: a line each, in order, with its file; seconds is the batch's.
"$isohull" extract "${sphere[@]}" --iso "$list" --validate --stats --quiet --out "$dir/out/s_%d.ply" >"$dir/stats.jsonl"
/usr/bin/python3 - "$dir" <<'PY'
import json, sys
d = sys.argv[1]
lines = [json.loads(l) for l in open(d + "/stats.jsonl")]
assert [l["isovalue"] for l in lines] == [0.3, 0.55, 0.3, 3.5], lines
assert [l["batch_index"] for l in lines] == [0, 1, 2, 3] and all(l["batch_size"] == 4 for l in lines), lines
assert [l["file"] for l in lines] == [d + "/out/s_%d.ply" % k for k in range(4)], lines
assert len({l["seconds"] for l in lines}) == 1, lines
assert lines[0]["simplices"] == lines[2]["simplices"] > 0 and lines[3]["simplices"] == 0, lines
assert all(l["manifold"] and l["oriented"] for l in lines[:3]), lines
print("batch: stats lines ok")
PY
# Bad batches: one line on stderr, exit 1, nothing written.
mkdir "$dir/bad"
bad() {  # bad EXPECTED ARGS...
  local want=$1; shift
  if "$isohull" extract "${sphere[@]}" "$@" 2>"$dir/err"; then echo "accepted: $*"; exit 1; fi
  [ "$(wc -l <"$dir/err")" -eq 1 ] && grep -q -- "$want" "$dir/err" || { echo "for $*:"; cat "$dir/err"; exit 1; }
}
bad "isovalue '' is not a number" --iso 0.3,0.5, --out "$dir/bad/a_%d.ply"
bad "isovalue 'x' is not a number" --iso 0.3,x --out "$dir/bad/a_%d.ply"
bad "needs a pattern with one %d" --iso 0.3,0.5 --out "$dir/bad/a.ply"
bad "--out" --iso 0.3,0.5 --out "$dir/bad/a_%d_%d.ply"
bad "--at-t and --frames take one isovalue" --iso 0.3,0.5 --at-t 0 --out "$dir/bad/a_%d.ply"
bad "--at-t and --frames take one isovalue" --iso 0.3,0.5 --frames 2 --out "$dir/bad/a_%d.ply"
bad "--direct takes one isovalue" --iso 0.3,0.5 --direct --out "$dir/bad/a_%d.ply"
bad "no folder" --iso 0.3,0.5 --out "$dir/bad/nodir/a_%d.ply"
bad "normals are written to .ply and .obj only" --iso 0.3,0.5 --normals --out "$dir/bad/a_%d.ihmesh"
mkdir "$dir/bad/a_1.ply"
bad "bad/a_1.ply: is a folder" --iso 0.3,0.5 --out "$dir/bad/a_%d.ply"
rmdir "$dir/bad/a_1.ply"
[ -z "$(ls -A "$dir/bad")" ] || { echo "a bad batch wrote:"; ls -A "$dir/bad"; exit 1; }
# A write failing part-way (a file size limit, as a full disk): the small first mesh fits, the
# large second does not; none is left, nor a temporary folder, and an older file stays.
mkdir "$dir/full" && echo old >"$dir/full/g_0.off"
if (trap '' XFSZ; ulimit -f 32; exec "$isohull" extract --expr 'x^2+y^2+z^2' --dims 40,40,40 --iso 0.05,0.9 --quiet --out "$dir/full/g_%d.off") 2>"$dir/err"; then
  echo "a mesh over the size limit was written"; exit 1
fi
[ "$(wc -l <"$dir/err")" -eq 1 ] && grep -q "full/g_1.off: " "$dir/err" || { cat "$dir/err"; exit 1; }
[ "$(ls -A "$dir/full")" = g_0.off ] && [ "$(cat "$dir/full/g_0.off")" = old ] || { echo "a failed batch left:"; ls -A "$dir/full"; exit 1; }
echo "batch ok (${backends[*]})"
