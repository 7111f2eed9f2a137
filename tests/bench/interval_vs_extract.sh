#!/usr/bin/env bash
# interval_vs_extract.sh [ISOHULL] [N] [REPEATS]: the interval volume of an N^3 field (default
# 128) against one 3D extraction of the same field, both on the CPU backend with 2 threads,
# from --stats' "seconds" (the work alone: no sampling, no writing). Prints the minimum and the
# median of REPEATS runs (default 11) of each, and the output sizes, for two fields: the
# squared distance from the centre of [0,1]^3 (iso .05, band .05:.07) and a gyroid (iso 0,
# band 0:.2).
set -eu
isohull=${1:-build/isohull} n=${2:-128} repeats=${3:-11}
dims=$n,$n,$n
run() {  # run NAME EXPR ISO HI
  local name=$1 expr=$2 iso=$3 hi=$4
  for _ in $(seq "$repeats"); do
    "$isohull" extract --expr "$expr" --dims $dims --bounds 0:1,0:1,0:1 --iso "$iso" --backend cpu --threads 2 --stats --quiet
    "$isohull" interval --expr "$expr" --dims $dims --bounds 0:1,0:1,0:1 --range "$iso:$hi" --backend cpu --threads 2 --stats --quiet
  done | /usr/bin/python3 -c "
import json, sys
rows = [json.loads(l) for l in sys.stdin]
ex = sorted(r['seconds'] for r in rows if 'isovalue' in r)
iv = sorted(r['seconds'] for r in rows if 'levels' in r)
e = next(r for r in rows if 'isovalue' in r); i = next(r for r in rows if 'levels' in r)
print('%-8s extract %7.4f s (median %7.4f), %9d triangles | interval %7.4f s (median %7.4f), %9d tetrahedra | ratio of minima %.1f'
      % ('$name', ex[0], ex[len(ex) // 2], e['simplices'], iv[0], iv[len(iv) // 2], i['simplices'], iv[0] / ex[0]))"
}
run sphere "(x-.5)^2+(y-.5)^2+(z-.5)^2" 0.05 0.07
run gyroid "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" 0 0.2
