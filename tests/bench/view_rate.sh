#!/usr/bin/env bash
# view_rate.sh [ISOHULL] [VOLUME] [LO:HI] [N] [SIZE] [--headless] [VIEW OPTIONS..]: isohull view's frame rate while
# the isovalue changes every frame (N values from LO to HI, each re-extracted and drawn: the
# time per isovalue change), then while it stands still (N frames redrawn), from the viewer's
# own clock (the script's `print`: seconds since the first frame). Default: the CT head
# (tests/data/fetch.sh's), 1800:500 (the still frames at the skin), 60, 960x720, in a window on $DISPLAY or else on Xvfb;
# --headless draws offscreen (a GPU machine with no display). The viewer presents with FIFO:
# on a real display the rate is capped at the refresh rate.
set -eu
isohull=${1:-build/isohull}
volume=${2:-$(tests/data/fetch.sh | tail -n 1)/ct-head/ct_head.nhdr}
range=${3:-1800:500}
n=${4:-60}
size=${5:-960x720}
mode=${6:-}
shift $(($# < 6 ? $# : 6))
lo=${range%:*} hi=${range#*:}
script="frames 3; print"
for i in $(seq 0 $((n - 1))); do script+="; iso $(/usr/bin/python3 -c "print($lo + ($hi - $lo) * $i / max($n - 1, 1))")"; done
script+="; print; frames $n; print; close"
run=("$isohull" view "$volume" --iso "$lo" --size "$size" --script "$script" --quiet --stats "$@")
if [ "$mode" = --headless ]; then run+=(--headless)
elif [ -z "${DISPLAY:-}" ]; then run=(xvfb-run -a -s "-screen 0 2048x2048x24" "${run[@]}"); fi
"${run[@]}" | /usr/bin/python3 -c "
import json, sys
lines = [json.loads(l) for l in sys.stdin]
start, swept, still, summary = lines[0], lines[1], lines[2], lines[3]
n = int(sys.argv[1])
sweep, redraw = swept['seconds'] - start['seconds'], still['seconds'] - swept['seconds']
print('device: %s; %s' % (summary['device'], sys.argv[2]))
print('isovalue changing every frame: %5.1f frames/s, %6.1f ms per isovalue change (%d extractions)' % (n / sweep, 1e3 * sweep / n, swept['extractions'] - start['extractions']))
print('isovalue still:                %5.1f frames/s, %6.1f ms per frame' % (n / redraw, 1e3 * redraw / n))
print('triangles at the last isovalue: %d' % swept['simplices'])
" "$n" "${volume##*/} $range, $size${mode:+ $mode} $*"
