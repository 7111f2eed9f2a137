#!/usr/bin/env bash
# frames.sh ISOHULL WORKDIR: extract --frames N writes N slices evenly spaced over the time
# axis, first to last, and a ParaView collection naming them relative to itself; a bad pattern
# is a one-line error and writes nothing.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir/out"
moving=(--expr '(x-0.5*t)^2+y^2+z^2' --dims 20,20,20,9 --bounds -1:1,-1:1,-1:1,0:1 --iso 0.2)
"$isohull" extract "${moving[@]}" --frames 5 --validate --stats --quiet --out "$dir/out/frame_%04d.ply" >"$dir/stats.json"
ls "$dir/out" >"$dir/listing"
printf 'frame.pvd\nframe_0000.ply\nframe_0001.ply\nframe_0002.ply\nframe_0003.ply\nframe_0004.ply\n' | diff - "$dir/listing"
/usr/bin/python3 - "$dir" <<'PY'
import json, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
sets = ET.parse(d + "/out/frame.pvd").getroot().find("Collection").findall("DataSet")
assert [float(s.get("timestep")) for s in sets] == [0, 0.25, 0.5, 0.75, 1], [s.attrib for s in sets]
assert [s.get("file") for s in sets] == ["frame_%04d.ply" % k for k in range(5)], [s.attrib for s in sets]
stats = json.load(open(d + "/stats.json"))
assert stats["dim"] == 3 and stats["mesh_dim"] == 4 and "slice_seconds" in stats, stats
frames = stats["frames"]
assert [f["t"] for f in frames] == [0, 0.25, 0.5, 0.75, 1], frames
assert all(f["manifold"] and f["oriented"] and f["euler_characteristic"] == 2 and f["simplices"] > 0 for f in frames), frames
print("5 frames, their collection")
PY
# One frame is the first time; the collection of a pattern without a prefix is frames.pvd.
"$isohull" extract "${moving[@]}" --frames 1 --quiet --out "$dir/out/%d.off"
grep -q '<DataSet timestep="0" file="0.off"/>' "$dir/out/frames.pvd"
# Bad patterns: one line on stderr, exit 1, nothing written.
mkdir "$dir/bad"
for pattern in frame.ply 'frame_%d_%d.ply' 'frame_%s.ply' 'f%d/x.ply' 'frame_%04d.ihmesh'; do
  if "$isohull" extract "${moving[@]}" --frames 3 --out "$dir/bad/$pattern" 2>"$dir/err"; then echo "pattern $pattern accepted"; exit 1; fi
  [ "$(wc -l <"$dir/err")" -eq 1 ] || { echo "pattern $pattern: not one line:"; cat "$dir/err"; exit 1; }
  grep -q -- "--out" "$dir/err" || { cat "$dir/err"; exit 1; }
done
[ -z "$(ls -A "$dir/bad")" ] || { echo "a bad pattern wrote:"; ls "$dir/bad"; exit 1; }
echo "frames ok"
