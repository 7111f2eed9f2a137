#!/usr/bin/env bash
# interval.sh ISOHULL WORKDIR [vulkan]: isohull interval writes what it says. The .vtu holds the
# tetrahedra and their band (read back by VTK where python3-vtk9 is there: the cell count, the
# band array, every volume positive and their sum the --stats volume); .npy writes the three
# arrays with their shapes; .off is for 2D alone; bad levels and formats are one-line errors
# that write nothing. With "vulkan", --backend vulkan writes the same bytes as --backend cpu.
set -eu
isohull=$1 dir=$2 vulkan=${3:-}
rm -rf "$dir"
mkdir -p "$dir"
sphere=(--expr "(x-.5)^2+(y-.5)^2+(z-.5)^2" --dims 24,23,22 --bounds 0:1,0:1,0:1)
"$isohull" interval "${sphere[@]}" --levels 0.03,0.05,0.08 --quiet --stats --validate --out "$dir/bands.vtu" >"$dir/stats.json"
grep -q '"negative_volume":0,' "$dir/stats.json"
"$isohull" interval "${sphere[@]}" --levels 0.03,0.05,0.08 --quiet --out "$dir/bands.npy"
for f in vertices simplices band; do test -s "$dir/bands.$f.npy"; done
if /usr/bin/python3 -c "import vtk, numpy" 2>/dev/null; then
  /usr/bin/python3 - "$dir" <<'PY'
import json, sys
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
d = sys.argv[1]
stats = json.load(open(f"{d}/stats.json"))
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(f"{d}/bands.vtu")
r.Update()
g = r.GetOutput()
assert g.GetNumberOfCells() == stats["simplices"] and g.GetNumberOfPoints() == stats["vertices"], "counts"
band = vtk_to_numpy(g.GetCellData().GetArray("band"))
assert [int((band == k).sum()) for k in range(2)] == [b["simplices"] for b in stats["bands"]], "bands"
q = vtk.vtkMeshQuality()
q.SetInputData(g)
q.SetTetQualityMeasureToVolume()
q.Update()
vol = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality"))
assert vol.min() > 0, "a tetrahedron of non-positive volume in VTK's eyes"
assert abs(vol.sum() - stats["volume"]) < 1e-9 * stats["volume"], (vol.sum(), stats["volume"])
v = np.load(f"{d}/bands.vertices.npy"); s = np.load(f"{d}/bands.simplices.npy"); b = np.load(f"{d}/bands.band.npy")
assert v.shape == (stats["vertices"], 3) and s.shape == (stats["simplices"], 4) and b.shape == (stats["simplices"],), "npy shapes"
assert (b == band).all(), "npy bands"
PY
fi
"$isohull" interval --expr "x^2+y^2" --dims 41,37 --range 0.2:0.5 --quiet --validate --out "$dir/ring.off"
head -c 8 "$dir/ring.off" | grep -q nOFF
fails() {  # fails PATTERN ARGS...: exit 1, one line on stderr matching PATTERN, no file
  local pattern=$1; shift
  local err
  if err=$("$isohull" interval "$@" 2>&1 >/dev/null); then echo "expected a failure: $*"; exit 1; fi
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { echo "not one line: $err"; exit 1; }
  printf '%s\n' "$err" | grep -Eq -- "$pattern" || { echo "'$err' does not match '$pattern'"; exit 1; }
  if ls "$dir"/bad* >/dev/null 2>&1; then echo "a file was written: $*"; exit 1; fi
}
fails "A must be below B" "${sphere[@]}" --range 0.3:0.2 --out "$dir/bad.vtu"
fails "A must be below B" "${sphere[@]}" --range 0.3:0.3 --out "$dir/bad.vtu"
fails "levels must increase strictly" "${sphere[@]}" --levels 0.1,0.3,0.2 --out "$dir/bad.vtu"
fails "levels must increase strictly" "${sphere[@]}" --levels 0.1,0.1 --out "$dir/bad.vtu"
fails "two levels or more" "${sphere[@]}" --levels 0.1 --out "$dir/bad.vtu"
fails "--range A:B or --levels" "${sphere[@]}" --out "$dir/bad.vtu"
fails "not a number" "${sphere[@]}" --range 0.1:x --out "$dir/bad.vtu"
fails "bad.ply: .ply holds surfaces" "${sphere[@]}" --range 0.1:0.2 --out "$dir/bad.ply"
fails "bad.off: .off holds polygons" "${sphere[@]}" --range 0.1:0.2 --out "$dir/bad.off"
fails "adds an axis" --expr "x" --dims 2,2,2,2,2,2 --range 0:1 --out "$dir/bad.vtu"
# A range no value reaches: an empty mesh, written, and a note.
"$isohull" interval "${sphere[@]}" --range 5:6 --out "$dir/empty.vtu" 2>&1 | grep -q "the interval volume is empty"
grep -q 'NumberOfCells="0"' "$dir/empty.vtu"
if [ "$vulkan" = vulkan ]; then
  for b in cpu vulkan; do
    "$isohull" interval "${sphere[@]}" --levels 0.03,0.05,0.08 --backend $b --quiet --out "$dir/same.$b.vtu"
    "$isohull" interval --expr "sin(3*x)+cos(2*y)+z*t" --dims 7,6,6,5 --range -0.2:0.4 --backend $b --quiet --out "$dir/four.$b.vtu"
  done
  cmp "$dir/same.cpu.vtu" "$dir/same.vulkan.vtu"
  cmp "$dir/four.cpu.vtu" "$dir/four.vulkan.vtu"
  "$isohull" interval "${sphere[@]}" --range 0.03:0.05 --backend vulkan --stats | grep -q '"backend":"vulkan","device":"'
fi
echo ok
