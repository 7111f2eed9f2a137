#!/usr/bin/env bash
# mpi_scaling.sh [ISOHULL] [N] [RANKS] [ROUNDS]: mpirun -n P isohull extract of a gyroid, one
# thread a rank: strong scaling (N^3 for every P) and weak scaling (N^2 x (N*P/2): the same
# layers a rank for every P; ranks beyond the cores oversubscribed), the job's read, extract
# (the slowest rank's slab and the scan) and write seconds from --stats (rank 0's), and each
# rank's read / balance / extract / scan / write seconds (the write: its part of the file by MPI-IO, or
# of the gather to rank 0 where a build gathers): the round of least wall time of ROUNDS (page
# faults and the VM's memory reclaim make single runs vary several-fold). Default:
# build/isohull, 256, 1,2,4, 5. And the same strong scaling of a field whose crossings lie in
# the lowest 35% of the layers, with even and balanced slabs.
set -eu
isohull=${1:-build/isohull}
n=${2:-256}
ranks=${3:-1,2,4}
rounds=${4:-5}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
expr='sin(20*x)*cos(16*y)+sin(16*y)*cos(12*z)+sin(12*z)*cos(20*x)'
printf '%-14s %-5s %-14s %8s %8s %8s %8s  %s\n' scaling ranks grid read extract write wall "per rank: read / balance / extract / scan / write (or gather)"
# lower-even / lower-balanced: strong scaling of the gyroid cut to the lowest 35% of z (1
# elsewhere: no crossings), with --slabs even and balanced (builds without --slabs: the first
# two kinds alone).
kinds="strong weak"
"$isohull" extract --help | grep -q -- --slabs && kinds="$kinds lower-even lower-balanced"
for kind in $kinds; do
  for p in ${ranks//,/ }; do
    nz=$n
    [ "$kind" = weak ] && nz=$((n * p / 2))
    field=$expr slabs=()
    case $kind in lower-*) field="z < -0.3 ? $expr : 1" slabs=(--slabs "${kind#lower-}") ;; esac
    best=""
    for _ in $(seq "$rounds"); do
      json=$(mpirun --oversubscribe -n "$p" "$isohull" extract --expr "$field" --dims "$n,$n,$nz" --iso 0.1 --threads 1 --out "$out/m.ply" --stats --quiet "${slabs[@]}")
      best=$(/usr/bin/python3 -c "
import json, sys
a = json.loads(sys.argv[1]); b = json.loads(sys.argv[2]) if sys.argv[2] else None
print(json.dumps(a if b is None or a['wall_seconds'] < b['wall_seconds'] else b))" "$json" "$best")
    done
    /usr/bin/python3 -c "
import json, sys
s = json.loads(sys.argv[1])
r = s.get('rank_seconds', {'read': [s['read_seconds']], 'extract': [s['seconds']], 'scan': [0.0], 'write': [s['write_seconds']]})
last = r.get('write', r.get('gather'))
zeros = [0.0] * len(last)
per = ' '.join('%.3f/%.3f/%.3f/%.3f/%.3f' % k for k in zip(r.get('read', zeros), r.get('balance', zeros), r['extract'], r.get('scan', zeros), last))
print('%-14s %-5s %-14s %8.3f %8.3f %8.3f %8.3f  %s' % (sys.argv[2], sys.argv[3], sys.argv[4], s['read_seconds'], s['seconds'], s['write_seconds'], s['wall_seconds'], per))
" "$best" "$kind" "$p" "${n}x${n}x${nz}"
  done
done
