#!/usr/bin/env bash
# mpi.sh ISOHULL WORKDIR [MAKE_NETCDF]: `mpirun -n P isohull extract` (each rank its slab of the last axis,
# the ranks writing the file together by MPI-IO, or rank 0 gathering where a step needs the
# whole mesh) writes the single process's bytes for P = 1 to 4 (more ranks
# than cores: --oversubscribe): 3D and 4D, slabs of uneven sizes, missing values, every output
# format, a 4D mesh sliced at a time, each rank on the CPU or on its Vulkan device; --stats has
# one summary with the ranks' times; `interval` too. A rank that
# fails stops the job with one error naming it and no file; other commands are refused. Each
# rank reads its layers alone where the format allows (raw, .npy, raw and gzip NRRD, NetCDF,
# --expr, time series), the others reading all: the same bytes from each format.
set -eu
isohull=$1 dir=$2 make_netcdf=${3:-}
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir"
cd "$dir"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
export OMPI_MCA_rmaps_base_oversubscribe=1
run() { mpirun --oversubscribe -n "$@"; }

gyroid=(--expr "sin(5*x)*cos(4*y)+sin(4*y)*cos(3*z)+sin(3*z)*cos(5*x)" --dims 41,37,53 --iso 0.1)
# 4D with missing values (NaN where x*y > 0.3) and 10 time layers: slabs of 2 and 3 layers.
moving=(--expr "(x*y>0.3) ? 0/0 : sin(5*x)*cos(4*y)+sin(3*z)*cos(5*t)" --dims 13,11,9,10 --iso 0.1)
flat=(--expr "sin(7*x)*cos(5*y)" --dims 61,45 --iso 0.2)
"$isohull" extract "${gyroid[@]}" --out one.ply --quiet
"$isohull" extract "${gyroid[@]}" --out one.obj --quiet
"$isohull" extract "${flat[@]}" --out one2.obj --quiet
"$isohull" extract "${flat[@]}" --out one2.vtu --quiet
"$isohull" extract "${moving[@]}" --out one4.vtu --quiet
"$isohull" extract "${moving[@]}" --out one4.npy --quiet
"$isohull" extract "${gyroid[@]}" --out one.vtu --quiet
"$isohull" extract "${gyroid[@]}" --out one.npy --quiet
"$isohull" extract "${gyroid[@]}" --out one.ihmesh --quiet
"$isohull" extract "${moving[@]}" --out one4.off --quiet --stats >one4.json
"$isohull" extract "${moving[@]}" --at-t 0.3 --out one_t.ply --quiet
for p in 1 2 3 4; do
  run "$p" "$isohull" extract "${gyroid[@]}" --out "p$p.ply" --quiet
  cmp one.ply "p$p.ply"
  run "$p" "$isohull" extract "${moving[@]}" --out "p$p.off" --stats --quiet >"p$p.json"
  cmp one4.off "p$p.off"
  run "$p" "$isohull" extract "${moving[@]}" --at-t 0.3 --out "p${p}_t.ply" --quiet
  cmp one_t.ply "p${p}_t.ply"
done
run 2 "$isohull" extract "${gyroid[@]}" --validate --stats --out p2v.ply --quiet >p2v.json && cmp one.ply p2v.ply
for p in 2 3; do  # every format written by the ranks together (MPI-IO), 2D too
  run "$p" "$isohull" extract "${gyroid[@]}" --out "p$p.obj" --quiet && cmp one.obj "p$p.obj"
  run "$p" "$isohull" extract "${flat[@]}" --out "p$p.2.obj" --quiet && cmp one2.obj "p$p.2.obj"
  run "$p" "$isohull" extract "${flat[@]}" --out "p$p.2.vtu" --quiet && cmp one2.vtu "p$p.2.vtu"
  run "$p" "$isohull" extract "${moving[@]}" --out "p$p.4.vtu" --quiet && cmp one4.vtu "p$p.4.vtu"
  run "$p" "$isohull" extract "${moving[@]}" --out "p$p.4.npy" --quiet && cmp one4.vertices.npy "p$p.4.vertices.npy" && cmp one4.simplices.npy "p$p.4.simplices.npy"
done
run 3 "$isohull" extract "${gyroid[@]}" --out p.vtu --quiet && cmp one.vtu p.vtu
# Text records formatted on 3 threads a rank (a run of 2^16 records or more a thread).
big=(--expr "sin(20*x)*cos(16*y)+sin(16*y)*cos(12*z)+sin(12*z)*cos(20*x)" --dims 200,200,100 --iso 0.1)
"$isohull" extract "${big[@]}" --out big1.obj --quiet
run 2 "$isohull" extract "${big[@]}" --out big2.obj --threads 3 --quiet && cmp big1.obj big2.obj && rm big1.obj big2.obj
# .pvtu: a .vtu piece a rank, ParaView's parallel format; VTK reads the pieces as the single
# process's simplices (the seams' vertices in both pieces), in 3D and 4D.
"$isohull" extract "${gyroid[@]}" --out one.pvtu --quiet && cmp one.vtu one_0.vtu
run 3 "$isohull" extract "${gyroid[@]}" --out p3.pvtu --quiet
[ "$(grep -c '<Piece Source="p3_[0-2].vtu"/>' p3.pvtu)" = 3 ] && [ ! -e p3_3.vtu ] || { echo "mpi: p3.pvtu: not 3 pieces" >&2; exit 1; }
/usr/bin/python3 "$here/pvtu_check.py" p3.pvtu one.vtu
run 4 "$isohull" extract "${moving[@]}" --out p4.pvtu --quiet
/usr/bin/python3 "$here/pvtu_check.py" p4.pvtu one4.vtu 4
run 3 "$isohull" extract "${gyroid[@]}" --out p.npy --quiet && cmp one.vertices.npy p.vertices.npy && cmp one.simplices.npy p.simplices.npy
run 2 "$isohull" extract "${gyroid[@]}" --out p.ihmesh --quiet && cmp one.ihmesh p.ihmesh
# Slabs balanced by active cells: a ball low in z, its layers spread over the ranks (the upper
# ranks take the empty layers); the same bytes as even slabs and as one process.
low=(--expr "x^2+y^2+(z+0.8)^2" --dims 33,33,48 --iso 0.09)
"$isohull" extract "${low[@]}" --out low1.ply --quiet
run 3 "$isohull" extract "${low[@]}" --out low3.ply --stats --quiet >low3.json && cmp low1.ply low3.ply
run 3 "$isohull" extract "${low[@]}" --slabs even --out low3e.ply --stats --quiet >low3e.json && cmp low1.ply low3e.ply
/usr/bin/python3 - <<'PY'
import json
b, e = json.load(open("low3.json")), json.load(open("low3e.json"))
assert e["rank_layers"] == [0, 15, 31, 47], e["rank_layers"]
# The ball's 12 layers of 47 hold half the cost (kActiveCellCost): the first two ranks share them.
assert b["rank_layers"][0] == 0 and b["rank_layers"][3] == 47 and b["rank_layers"][1] < 10 and b["rank_layers"][2] < 20, b["rank_layers"]
assert len(b["rank_seconds"]["balance"]) == 3 and b["vertices"] == e["vertices"], b
PY
# More ranks than layers: some ranks have no cells.
run 4 "$isohull" extract --expr "x^2+y^2+z^2" --dims 9,9,3 --iso 0.5 --out few.ply --quiet
"$isohull" extract --expr "x^2+y^2+z^2" --dims 9,9,3 --iso 0.5 --out few1.ply --quiet
cmp few.ply few1.ply
# Each rank reads its slab's layers alone from raw files, C-order .npy, raw NRRD, --expr and
# time series (the others read all and keep their part): every format the same bytes.
/usr/bin/python3 - <<'PY'
import gzip
import numpy as np
z, y, x = np.meshgrid(np.linspace(-1, 1, 23), np.linspace(-1, 1, 19), np.linspace(-1, 1, 21), indexing="ij")
f = (np.sin(4 * x) * np.cos(3 * y) + np.sin(3 * z) * np.cos(4 * x)).astype(np.float32)
np.save("c.npy", f)
np.save("fortran.npy", np.asfortranarray(f))
f.tofile("f.raw")
header = "NRRD0004\ntype: float\ndimension: 3\nsizes: 21 19 23\nendian: little\nencoding: %s\n\n"
open("raw.nrrd", "wb").write((header % "raw").encode() + f.tobytes())
open("gz.nrrd", "wb").write((header % "gzip").encode() + gzip.compress(f.tobytes()))
for k in range(7):
    np.save("frame%d.npy" % k, (f[:, :, :] + 0.1 * k).astype(np.float32))
PY
same_from() {  # same_from INPUT ARGS...
  "$isohull" extract "$@" --iso 0.05 --out one_in.off --quiet
  run 3 "$isohull" extract "$@" --iso 0.05 --out p_in.off --quiet
  cmp one_in.off p_in.off || { echo "mpi: $*: not the single process's bytes" >&2; exit 1; }
}
same_from c.npy
same_from fortran.npy
same_from raw.nrrd
same_from gz.nrrd
same_from f.raw --dims 21,19,23 --type f32
same_from --time-series "frame*.npy"
if [ -n "$make_netcdf" ]; then  # a hyperslab of the slowest dimension a rank
  "$make_netcdf" two.nc
  same_from two.nc --var b
fi

/usr/bin/python3 - <<'PY'
import json
one = json.load(open("one4.json"))
for p in (2, 3, 4):
    s = json.load(open("p%d.json" % p))  # one line: rank 0's summary for the job
    assert s["ranks"] == p and s["written_by"] == "ranks", s
    assert all(len(s["rank_seconds"][k]) == p for k in ("read", "balance", "extract", "scan", "write")), s
    for k in ("cells", "active_cells", "vertices", "simplices"):
        assert s[k] == one[k], (k, s[k], one[k])
# Where a step needs the whole mesh (here --validate), rank 0 gathers it.
s = json.load(open("p2v.json"))
assert s["written_by"] == "rank 0" and len(s["rank_seconds"]["gather"]) == 2 and s["manifold"], s
PY

# Each rank on its Vulkan device (lavapipe here; skipped without one): the CPU's bytes, 3D and
# 4D with missing values, .pvtu pieces, and with each rank's slab cut into the engine's smaller
# slabs (out of device memory, injected, is retried in slabs half as large).
if "$isohull" extract "${flat[@]}" --backend vulkan --quiet --out probe.off 2>/dev/null; then
  for p in 2 3; do
    run "$p" "$isohull" extract "${gyroid[@]}" --backend vulkan --out "v$p.ply" --quiet && cmp one.ply "v$p.ply"
    run "$p" "$isohull" extract "${moving[@]}" --backend vulkan --out "v$p.4.vtu" --quiet && cmp one4.vtu "v$p.4.vtu"
  done
  run 3 -x ISOHULL_VULKAN_FAULT=oom-above=65536 "$isohull" extract "${gyroid[@]}" --backend vulkan --out v3o.ply --quiet && cmp one.ply v3o.ply
  run 3 "$isohull" extract "${gyroid[@]}" --backend vulkan --out v3.pvtu --stats --quiet >v3.json
  for k in 0 1 2; do cmp "p3_$k.vtu" "v3_$k.vtu"; done
  grep -q '"backend":"vulkan"' v3.json || { echo "mpi: --backend vulkan: $(cat v3.json)" >&2; exit 1; }
  vulkan=", on the CPU and on Vulkan"
fi

# Interval volumes: each rank's slab's vertices are a run of each level's and its simplices a
# run of each band's; the ranks write them at their places (.vtu, .npy), or rank 0 gathers for
# --validate and --at-t: the single process's bytes, 3D with missing values and three levels,
# 2D, a 4D volume sliced at a time, on Vulkan too.
shell=(--expr "(x*y>0.5) ? 0/0 : (x-.5)^2+(y-.4)^2+(z-.5)^2" --dims 23,21,29 --bounds 0:1,0:1,0:1 --levels 0.04,0.09,0.2)
ring=(--expr "(x-.5)^2+(y-.5)^2" --dims 41,37 --bounds 0:1,0:1 --range 0.05:0.12)
moving_band=(--expr "(x-.5)^2+(y-.5)^2+(z-.5)^2+(t-.5)^2" --dims 11,10,9,12 --bounds 0:1,0:1,0:1,0:1 --range 0.1:0.2)
"$isohull" interval "${shell[@]}" --out i1.vtu --stats --quiet >i1.json
"$isohull" interval "${shell[@]}" --out i1.npy --quiet
"$isohull" interval "${ring[@]}" --out i1.off --quiet
"$isohull" interval "${moving_band[@]}" --at-t 0.4 --out i1t.vtu --quiet
for p in 1 2 3 4; do
  run "$p" "$isohull" interval "${shell[@]}" --out "ip$p.vtu" --stats --quiet >"ip$p.json" && cmp i1.vtu "ip$p.vtu"
  [ "$p" = 1 ] && continue
  run "$p" "$isohull" interval "${shell[@]}" --out "ip$p.npy" --quiet
  for a in vertices simplices band; do cmp "i1.$a.npy" "ip$p.$a.npy"; done
  run "$p" "$isohull" interval "${ring[@]}" --out "ip$p.off" --quiet && cmp i1.off "ip$p.off"
done
run 3 "$isohull" interval "${shell[@]}" --validate --out i3v.vtu --stats --quiet >i3v.json && cmp i1.vtu i3v.vtu
# Balanced by the cells between the levels (the default), a shell low in z: the first ranks share
# its layers; even slabs (where the upper ranks' slabs hold nothing: they still write the band
# array's empty part, or the job would hang) and one process write the same bytes.
low_shell=(--expr "x^2+y^2+(z+0.8)^2" --dims 33,33,48 --range 0.04:0.09)
"$isohull" interval "${low_shell[@]}" --out il1.vtu --quiet
run 3 "$isohull" interval "${low_shell[@]}" --out il3.vtu --stats --quiet >il3.json && cmp il1.vtu il3.vtu
run 3 "$isohull" interval "${low_shell[@]}" --slabs even --out il3e.vtu --stats --quiet >il3e.json && cmp il1.vtu il3e.vtu
/usr/bin/python3 - <<'PY'
import json
b, e = json.load(open("il3.json")), json.load(open("il3e.json"))
assert e["rank_layers"] == [0, 15, 31, 47], e["rank_layers"]
assert b["rank_layers"][0] == 0 and b["rank_layers"][3] == 47 and b["rank_layers"][1] < 10 and b["rank_layers"][2] < 20, b["rank_layers"]
assert len(b["rank_seconds"]["balance"]) == 3 and b["simplices"] == e["simplices"] > 0, b
PY
run 3 "$isohull" interval "${moving_band[@]}" --at-t 0.4 --out i3t.vtu --quiet && cmp i1t.vtu i3t.vtu
if [ -n "${vulkan:-}" ]; then run 3 "$isohull" interval "${shell[@]}" --backend vulkan --out i3g.vtu --quiet && cmp i1.vtu i3g.vtu; fi
/usr/bin/python3 - <<'PY'
import json
one = json.load(open("i1.json"))
for p in (2, 3, 4):
    s = json.load(open("ip%d.json" % p))
    assert s["ranks"] == p and s["written_by"] == "ranks", s
    for k in ("cells", "active_cells", "vertices", "simplices"):
        assert s[k] == one[k], (k, s[k], one[k])
    assert [b["simplices"] for b in s["bands"]] == [b["simplices"] for b in one["bands"]], s
    assert abs(s["volume"] - one["volume"]) < 1e-12 * abs(one["volume"]), (s["volume"], one["volume"])
s = json.load(open("i3v.json"))
assert s["written_by"] == "rank 0" and s["manifold"] and s["volume"] == one["volume"], s
PY

# Failures: one line from rank 0, exit 1, no file. Ranks 1 and 2 are given a file that is not
# there (mpirun's ':' gives ranks their own command lines); a rectilinear grid is refused.
rc=0
run 1 "$isohull" extract "${gyroid[@]}" --out bad.ply : -n 2 "$isohull" extract missing.nrrd --iso 0.1 --out bad.ply 2>err || rc=$?
[ "$rc" != 0 ] && grep -q "^isohull: error: missing.nrrd: .*(rank 1)$" err && [ "$(grep -c '^isohull: error' err)" = 1 ] && [ ! -e bad.ply ] ||
  { echo "mpi: a failing rank: exit $rc, $(cat err)" >&2; exit 1; }
rc=0
run 1 "$isohull" interval "${shell[@]}" --out badi.vtu : -n 2 "$isohull" interval missing.nrrd --range 0:1 --out badi.vtu 2>err || rc=$?
[ "$rc" != 0 ] && grep -q "^isohull: error: missing.nrrd: .*(rank 1)$" err && [ "$(grep -c '^isohull: error' err)" = 1 ] && [ ! -e badi.vtu ] ||
  { echo "mpi: a failing rank of interval: exit $rc, $(cat err)" >&2; exit 1; }
# The ranks cannot create the file together: one line, exit 1, nothing left.
rc=0
run 3 "$isohull" extract "${gyroid[@]}" --out nodir/bad.ply 2>err || rc=$?
[ "$rc" != 0 ] && grep -q "^isohull: error: nodir/bad.ply: cannot create file" err && [ "$(grep -c '^isohull: error' err)" = 1 ] && [ -z "$(ls -A | grep -e '^\.isohull' -e '^bad')" ] ||
  { echo "mpi: a file the ranks cannot create: exit $rc, $(cat err)" >&2; exit 1; }
printf '0\n0.5\n2\n' >z.txt
/usr/bin/python3 -c "import numpy as np; np.save('f.npy', np.arange(48, dtype=np.float32).reshape(3, 4, 4))"
rc=0
run 2 "$isohull" extract f.npy --coords 2=z.txt --iso 20.5 --out bad.ply 2>err || rc=$?
[ "$rc" != 0 ] && grep -q "^isohull: error: .*uniform increasing axes" err && [ ! -e bad.ply ] || { echo "mpi: rectilinear: exit $rc, $(cat err)" >&2; exit 1; }
rc=0
run 2 "$isohull" table cube 3 2>err || rc=$?
[ "$rc" != 0 ] && grep -q "isohull runs .extract. and .interval. only, not 'table'" err || { echo "mpi: table: exit $rc, $(cat err)" >&2; exit 1; }
echo "mpi: P = 1 to 4 ranks write the single process's bytes together (3D, 4D with missing values, 2D, a time slice, .ply .obj .off .vtu .npy .ihmesh; .pvtu pieces), balanced or even slabs${vulkan:-}; interval volumes (.vtu .npy .off, --validate, --at-t, balanced or even, empty parts); failures stop the job"
