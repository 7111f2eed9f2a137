#!/usr/bin/env bash
# interval_vs_extract.sh [ISOHULL] [N] [REPEATS] [BASELINE]: the interval volume of an N^3 field
# (default 128) against one 3D extraction of the same field, both on the CPU backend with 2
# threads, from --stats' "seconds" (the work alone: no sampling, no writing). Prints the minimum
# and the median of REPEATS runs (default 11) of each, and the output sizes, for two fields: the
# squared distance from the centre of [0,1]^3 (iso .05, band .05:.07) and a gyroid (iso 0,
# band 0:.2). "4D table" is a 2^4-vertex 4D extraction: its seconds are the fixed cost of
# loading the built-in 4D tables, which every interval volume of a 3D field pays once a process.
# With BASELINE (another isohull binary), its interval volume runs in the same rounds,
# interleaved, so that both are measured under the same load.
set -eu
isohull=${1:-build/isohull} n=${2:-128} repeats=${3:-11} baseline=${4:-}
dims=$n,$n,$n
run() {  # run NAME EXPR ISO HI
  local name=$1 expr=$2 iso=$3 hi=$4
  for _ in $(seq "$repeats"); do
    echo "extract $("$isohull" extract --expr "$expr" --dims $dims --bounds 0:1,0:1,0:1 --iso "$iso" --backend cpu --threads 2 --stats --quiet)"
    echo "table $("$isohull" extract --expr "x+y+z+t" --dims 2,2,2,2 --iso 0 --backend cpu --threads 2 --stats --quiet)"
    echo "interval $("$isohull" interval --expr "$expr" --dims $dims --bounds 0:1,0:1,0:1 --range "$iso:$hi" --backend cpu --threads 2 --stats --quiet)"
    if [ -n "$baseline" ]; then
      echo "baseline $("$baseline" interval --expr "$expr" --dims $dims --bounds 0:1,0:1,0:1 --range "$iso:$hi" --backend cpu --threads 2 --stats --quiet)"
    fi
  done | /usr/bin/python3 -c "
import json, sys
rows = {}
for l in sys.stdin:
    tag, js = l.split(' ', 1)
    rows.setdefault(tag, []).append(json.loads(js))
t = {k: sorted(r['seconds'] for r in v) for k, v in rows.items()}
mn = lambda k: t[k][0]
med = lambda k: t[k][len(t[k]) // 2]
print('%-7s extract %7.4f s (median %7.4f), %8d triangles | 4D table %7.4f s (median %7.4f) | interval %7.4f s (median %7.4f), %8d tetrahedra | ratio of minima %.1f'
      % ('$name', mn('extract'), med('extract'), rows['extract'][0]['simplices'], mn('table'), med('table'), mn('interval'), med('interval'),
         rows['interval'][0]['simplices'], mn('interval') / mn('extract')))
if 'baseline' in rows:
    assert rows['baseline'][0]['simplices'] == rows['interval'][0]['simplices']
    print('%-7s baseline interval %7.4f s (median %7.4f) | ratio of minima %.1f' % ('', mn('baseline'), med('baseline'), mn('baseline') / mn('extract')))"
}
run sphere "(x-.5)^2+(y-.5)^2+(z-.5)^2" 0.05 0.07
run gyroid "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" 0 0.2
