#!/usr/bin/env bash
# mpi_scaling.sh [ISOHULL] [N] [RANKS] [ROUNDS]: mpirun -n P isohull extract of a gyroid, one
# thread a rank: strong scaling (N^3 for every P) and weak scaling (N^2 x (N*P/2): the same
# layers a rank for every P; ranks beyond the cores oversubscribed), the job's read, extract
# (the slowest rank's slab and the gather to rank 0) and write seconds from --stats, and each
# rank's extract and gather seconds: the round of least wall time of ROUNDS (page faults and
# the VM's memory reclaim make single runs vary several-fold). Default: build/isohull, 256,
# 1,2,4, 5.
set -eu
isohull=${1:-build/isohull}
n=${2:-256}
ranks=${3:-1,2,4}
rounds=${4:-5}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
expr='sin(20*x)*cos(16*y)+sin(16*y)*cos(12*z)+sin(12*z)*cos(20*x)'
printf '%-6s %-5s %-14s %8s %8s %8s %8s  %s\n' scaling ranks grid read extract write wall "per rank: extract / gather"
for kind in strong weak; do
  for p in ${ranks//,/ }; do
    nz=$n
    [ "$kind" = weak ] && nz=$((n * p / 2))
    best=""
    for _ in $(seq "$rounds"); do
      json=$(mpirun --oversubscribe -n "$p" "$isohull" extract --expr "$expr" --dims "$n,$n,$nz" --iso 0.1 --threads 1 --out "$out/m.ply" --stats --quiet)
      best=$(/usr/bin/python3 -c "
import json, sys
a = json.loads(sys.argv[1]); b = json.loads(sys.argv[2]) if sys.argv[2] else None
print(json.dumps(a if b is None or a['wall_seconds'] < b['wall_seconds'] else b))" "$json" "$best")
    done
    /usr/bin/python3 -c "
import json, sys
s = json.loads(sys.argv[1])
r = s.get('rank_seconds', {'extract': [s['seconds']], 'gather': [0.0]})
per = ' '.join('%.3f/%.3f' % (e, g) for e, g in zip(r['extract'], r['gather']))
print('%-6s %-5s %-14s %8.3f %8.3f %8.3f %8.3f  %s' % (sys.argv[2], sys.argv[3], sys.argv[4], s['read_seconds'], s['seconds'], s['write_seconds'], s['wall_seconds'], per))
" "$best" "$kind" "$p" "${n}x${n}x${nz}"
  done
done
