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
assert t["entries"][1] == [[0, 2, 1]] or len(t["entries"][1]) == 1
e = json.load(open("entries.json"))
assert set(e["entries"]) == {"1", "4294967296", "0"}, e["entries"].keys()
assert len(e["entries"]["1"]) == 1 and len(e["entries"]["1"][0]) == 6
assert e["entries"]["0"] == []
m = json.load(open("sample.json"))
assert m["entries"] == 50 and m["sampled"] is True and m["seconds_per_entry"] > 0, m
print("json ok")
PY
