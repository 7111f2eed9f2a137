#!/usr/bin/env bash
# cli.check_intersections: extract --check-intersections passes a 3D and a 4D sphere (exit 0,
# the counts printed) and fails the 5-cube counterexample of tests/README.md (exit 1, one
# line naming the first pair), with --stats too, and passes it at its midpoints.
set -eu
cli=$1 work=$2 expect=$3
mkdir -p "$work"
"$expect" 0 '"intersecting_pairs":0,"degenerate_simplices":0' -- "$cli" extract --expr 'x^2+y^2+z^2' --dims 20,20,20 --iso 0.5 --check-intersections --stats
"$expect" 0 '^isohull: 0 self-intersecting pairs of simplices, 0 degenerate simplices \([0-9]+ pairs tested\)' -- \
  "$cli" extract --expr 'x^2+y^2+z^2+t^2' --dims 8,8,8,8 --iso 0.5 --check-intersections
# The 5-cube counterexample: 0 but 1 at corners 13, 19, 21, 26 and 29 (axis 0 fastest).
python3 -c 'import struct, sys; sys.stdout.buffer.write(struct.pack("<32f", *[float(k in (13, 19, 21, 26, 29)) for k in range(32)]))' >"$work/cube5.raw"
"$expect" 1 '^isohull: error: self-intersections: 26 pairs of simplices meet beyond their shared face \(first: [0-9]+ and [0-9]+\)$' --one-line -- \
  "$cli" extract "$work/cube5.raw" --dims 2,2,2,2,2 --type f32 --iso 0.8125 --check-intersections --quiet
"$expect" 1 '"intersecting_pairs":26,"degenerate_simplices":0' -- \
  "$cli" extract "$work/cube5.raw" --dims 2,2,2,2,2 --type f32 --iso 0.8125 --check-intersections --stats
"$expect" 0 '"intersecting_pairs":0,"degenerate_simplices":0' -- \
  "$cli" extract "$work/cube5.raw" --dims 2,2,2,2,2 --type f32 --iso 0.5 --check-intersections --stats
