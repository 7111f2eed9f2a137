#!/usr/bin/env bash
# check_json.sh ISOHULL WORKDIR: the JSON outputs parse and hold what --help promises.
set -eu
isohull=$1 dir=$2
mkdir -p "$dir"
cd "$dir"
"$isohull" table cube 3 --json cube3.json --stats --quiet > stats.json
"$isohull" table cube 6 --entries 1,4294967296,0 --json entries.json --quiet
"$isohull" table cube 5 --sample 50 --stats --quiet > sample.json
/usr/bin/python3 - <<'PY'
import json
s = json.load(open("stats.json"))
assert s["polytope"] == "cube" and s["dim"] == 3 and s["entries"] == 256, s
assert s["simplices_total"] == 820 and s["max_simplices"] == 5, s
assert isinstance(s["seconds"], float) and s["mean_simplices"] > 3.2
t = json.load(open("cube3.json"))
assert len(t["vertices"]) == 8 and t["vertices"][7] == [2, 2, 2]
assert len(t["edges"]) == 12 and t["edges"][0] == [0, 1]
assert len(t["entries"]) == 256 and t["entries"][0] == []
assert sum(len(e) for e in t["entries"]) == 820
# Labeling 1 (vertex 0 positive) is the triangle on edges (0,1), (0,2), (0,4), which are edges
# 0, 1, 2; its complement 254 is the same triangle flipped. Orientation as documented: for
# crossing points p0, p1, p2, (p1 - p0) x (p2 - p0) points towards the negative vertices; the
# edges ascend except that the last two are swapped when that rule demands it.
def crossing(e):
    u, v = (t["vertices"][i] for i in t["edges"][e])
    return [(a + b) / 2 for a, b in zip(u, v)]
def towards_negative(labeling, tri):
    p0, p1, p2 = (crossing(e) for e in tri)
    a = [x - y for x, y in zip(p1, p0)]
    b = [x - y for x, y in zip(p2, p0)]
    n = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    side = [0.0, 0.0, 0.0]  # sum of (negative - positive) vertex positions
    for v, x in enumerate(t["vertices"]):
        for j in range(3):
            side[j] += -x[j] if labeling >> v & 1 else x[j]
    return sum(p * q for p, q in zip(n, side)) > 0
assert t["entries"][1] == [[0, 1, 2]], t["entries"][1]
assert t["entries"][254] == [[0, 2, 1]], t["entries"][254]
for labeling in (1, 254):
    assert towards_negative(labeling, t["entries"][labeling][0]), (labeling, t["entries"][labeling])
e = json.load(open("entries.json"))
assert set(e["entries"]) == {"1", "4294967296", "0"}, e["entries"].keys()
assert len(e["entries"]["1"]) == 1 and len(e["entries"]["1"][0]) == 6
assert e["entries"]["0"] == []
m = json.load(open("sample.json"))
assert m["entries"] == 50 and m["sampled"] is True and m["seconds_per_entry"] > 0, m
print("json ok")
PY
