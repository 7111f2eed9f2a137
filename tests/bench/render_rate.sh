#!/usr/bin/env bash
# render_rate.sh [ISOHULL] [VOLUME] [ISOVALUES] [SIZE]: the time per isovalue change of the CT
# head (default tests/data/fetch.sh's) as `isohull render` makes it: a one-shot run per isovalue,
# --stats' extract_seconds and render_seconds (the render: device, pipeline, upload, draw, copy
# out) and the whole run's wall time. What a viewer holding its device and pipeline would pay per
# change is the extraction and the draw, not the device's creation: the last column bounds it.
set -eu
isohull=${1:-build/isohull}
volume=${2:-$(tests/data/fetch.sh | tail -n 1)/ct-head/ct_head.nhdr}
isovalues=${3:-400,600,800,1000,1200,1400,1600,1800}
size=${4:-800x600}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%-8s %10s %10s %10s %10s\n' iso triangles extract_ms render_ms wall_ms
for iso in ${isovalues//,/ }; do
  start=$(date +%s%N)
  json=$("$isohull" render "$volume" --iso "$iso" --size "$size" --png "$out/f.png" --stats --quiet)
  wall=$(( ($(date +%s%N) - start) / 1000000 ))
  /usr/bin/python3 -c "
import json, sys
s = json.loads(sys.argv[1])
print('%-8s %10d %10.1f %10.1f %10d' % (sys.argv[2], s['triangles'], 1e3 * s['extract_seconds'], 1e3 * s['render_seconds'], int(sys.argv[3])))" "$json" "$iso" "$wall"
done
