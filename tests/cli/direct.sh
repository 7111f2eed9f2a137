#!/usr/bin/env bash
# cli.direct: extract --direct (the paper's basic algorithm, CPU only). A 3D and a 4D sphere
# pass --validate and --check-intersections with the direct counts in --stats; the vertex array
# is the table path's byte for byte, the simplices are not, and the output does not depend on
# --threads; the 5-cube counterexample of tests/README.md, whose moved table patch meets itself
# in 26 pairs, has none built directly; --backend vulkan and --at-t are refused in one line.
set -eu
cli=$1 work=$2 expect=$3
mkdir -p "$work"
"$expect" 0 '"euler_characteristic":2,"direct_cells":[0-9]+,"direct_differing_cells":[1-9][0-9]*,"direct_count_differs":0,"direct_table_cells":0,"intersection_seconds":[0-9.]+,"intersecting_pairs":0,"degenerate_simplices":0' -- \
  "$cli" extract --expr 'x^2+y^2+z^2' --dims 20,20,20 --iso 0.5 --direct --validate --check-intersections --stats
"$expect" 0 '"euler_characteristic":0,"direct_cells":[0-9]+,"direct_differing_cells":[1-9][0-9]*,"direct_count_differs":[1-9][0-9]*,"direct_table_cells":0,"intersection_seconds":[0-9.]+,"intersecting_pairs":0' -- \
  "$cli" extract --expr 'x^2+y^2+z^2+t^2' --dims 9,8,8,7 --iso 0.5 --direct --validate --check-intersections --stats
e='sin(3*x)*cos(2*y)+sin(2*z)*cos(3*t)+0.3*x'
"$cli" extract --expr "$e" --dims 9,8,8,7 --iso 0.1 --out "$work/table.npy" --quiet
"$cli" extract --expr "$e" --dims 9,8,8,7 --iso 0.1 --direct --threads 1 --out "$work/direct1.npy" --quiet
"$cli" extract --expr "$e" --dims 9,8,8,7 --iso 0.1 --direct --threads 3 --out "$work/direct3.npy" --quiet
cmp "$work/table.vertices.npy" "$work/direct1.vertices.npy"
cmp "$work/direct1.vertices.npy" "$work/direct3.vertices.npy"
cmp "$work/direct1.simplices.npy" "$work/direct3.simplices.npy"
if cmp -s "$work/table.simplices.npy" "$work/direct1.simplices.npy"; then
  echo "direct.sh: the direct simplices are the table's" >&2
  exit 1
fi
python3 -c 'import struct, sys; sys.stdout.buffer.write(struct.pack("<32f", *[float(k in (13, 19, 21, 26, 29)) for k in range(32)]))' >"$work/cube5.raw"
"$expect" 0 '"vertices":21,"simplices":61,.*"manifold":true,.*"direct_differing_cells":1,.*"intersecting_pairs":0,"degenerate_simplices":0' -- \
  "$cli" extract "$work/cube5.raw" --dims 2,2,2,2,2 --type f32 --iso 0.8125 --direct --validate --check-intersections --stats
"$expect" 1 '^isohull: error: --direct runs on the CPU only; give --backend cpu or auto$' --one-line -- \
  "$cli" extract --expr 'x^2+y^2' --dims 9,9 --iso 0.5 --direct --backend vulkan
"$expect" 1 '^isohull: error: --direct is for the extracted mesh, not --at-t or --frames slices$' --one-line -- \
  "$cli" extract --expr 'x^2+y^2+z^2' --dims 9,9,9 --iso 0.5 --direct --at-t 0 --out "$work/at.ply"
"$expect" 0 '--direct' -- "$cli" extract --help
