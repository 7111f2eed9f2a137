#!/usr/bin/env bash
# frames.sh ISOHULL WORKDIR: extract --frames N writes N slices evenly spaced over the time
# axis, first to last, and for .vtu frames a ParaView collection naming them relative to itself
# (its reader loads XML VTK only); a bad pattern is a one-line error and writes nothing; a frame
# that cannot be written leaves none of the run's files.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir/out"
moving=(--expr '(x-0.5*t)^2+y^2+z^2' --dims 20,20,20,9 --bounds -1:1,-1:1,-1:1,0:1 --iso 0.2)
"$isohull" extract "${moving[@]}" --frames 5 --validate --stats --quiet --out "$dir/out/frame_%04d.vtu" >"$dir/stats.json"
ls -A "$dir/out" >"$dir/listing"
printf 'frame.pvd\nframe_0000.vtu\nframe_0001.vtu\nframe_0002.vtu\nframe_0003.vtu\nframe_0004.vtu\n' | diff - "$dir/listing"
# Other formats: the frames alone (ParaView opens a numbered series as one).
"$isohull" extract "${moving[@]}" --frames 2 --quiet --out "$dir/out/ply_%d.ply"
[ -f "$dir/out/ply_1.ply" ] && [ ! -e "$dir/out/ply.pvd" ]
/usr/bin/python3 - "$dir" <<'PY'
import json, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
sets = ET.parse(d + "/out/frame.pvd").getroot().find("Collection").findall("DataSet")
assert [float(s.get("timestep")) for s in sets] == [0, 0.25, 0.5, 0.75, 1], [s.attrib for s in sets]
assert [s.get("file") for s in sets] == ["frame_%04d.vtu" % k for k in range(5)], [s.attrib for s in sets]
stats = json.load(open(d + "/stats.json"))
assert stats["dim"] == 3 and stats["mesh_dim"] == 4 and "slice_seconds" in stats, stats
frames = stats["frames"]
assert [f["t"] for f in frames] == [0, 0.25, 0.5, 0.75, 1], frames
assert all(f["manifold"] and f["oriented"] and f["euler_characteristic"] == 2 and f["simplices"] > 0 for f in frames), frames
print("5 frames, their collection")
PY
# One frame is the first time; the collection of a pattern without a prefix is frames.pvd.
"$isohull" extract "${moving[@]}" --frames 1 --quiet --out "$dir/out/%d.vtu"
grep -q '<DataSet timestep="0" file="0.vtu"/>' "$dir/out/frames.pvd"
# Bad patterns: one line on stderr, exit 1, nothing written.
mkdir "$dir/bad"
for pattern in frame.ply 'frame_%d_%d.ply' 'frame_%s.ply' 'f%d/x.ply' 'frame_%04d.ihmesh'; do
  if "$isohull" extract "${moving[@]}" --frames 3 --out "$dir/bad/$pattern" 2>"$dir/err"; then echo "pattern $pattern accepted"; exit 1; fi
  [ "$(wc -l <"$dir/err")" -eq 1 ] || { echo "pattern $pattern: not one line:"; cat "$dir/err"; exit 1; }
  grep -q -- "--out" "$dir/err" || { cat "$dir/err"; exit 1; }
done
[ -z "$(ls -A "$dir/bad")" ] || { echo "a bad pattern wrote:"; ls "$dir/bad"; exit 1; }
# All or nothing. A frame whose name is a folder: refused before any work, nothing written.
mkdir -p "$dir/clash/frame_0002.vtu"
if "$isohull" extract "${moving[@]}" --frames 5 --out "$dir/clash/frame_%04d.vtu" 2>"$dir/err"; then echo "a folder as a frame accepted"; exit 1; fi
[ "$(wc -l <"$dir/err")" -eq 1 ] && grep -q "clash/frame_0002.vtu: is a folder" "$dir/err" || { cat "$dir/err"; exit 1; }
[ "$(ls -A "$dir/clash")" = frame_0002.vtu ] || { echo "a refused run wrote:"; ls -A "$dir/clash"; exit 1; }
# A write failing part-way (a file size limit, as a full disk): the growing sphere's first
# frames fit, a later one does not; none is left, nor a temporary file, and an older frame stays.
mkdir "$dir/full" && echo old >"$dir/full/grow_0000.off"
growing=(--expr 'x^2+y^2+z^2-t' --dims 24,24,24,6 --bounds -1:1,-1:1,-1:1,0:1 --iso 0)
if (trap '' XFSZ; ulimit -f 64; exec "$isohull" extract "${growing[@]}" --frames 6 --quiet --out "$dir/full/grow_%04d.off") 2>"$dir/err"; then
  echo "a frame over the size limit was written"; exit 1
fi
[ "$(wc -l <"$dir/err")" -eq 1 ] && grep -Eq "full/grow_000[1-5].off: " "$dir/err" || { cat "$dir/err"; exit 1; }
[ "$(ls -A "$dir/full")" = grow_0000.off ] && [ "$(cat "$dir/full/grow_0000.off")" = old ] || { echo "a failed run left:"; ls -A "$dir/full"; exit 1; }
echo "frames ok"
