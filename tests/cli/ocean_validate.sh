#!/usr/bin/env bash
# ocean_validate.sh CLI: the ocean temperatures of tests/data/fetch.sh (land and sea floor
# missing) validate as extracted, holes and all, and so does a slice between months; skipped
# (77) when the file is not there.
set -u
cli=$1
file=${ISOHULL_DATA:-${HOME:-}/.cache/isohull-data}/climate/ocean_atlas_subset.nc
[ -f "$file" ] || { echo "no $file (tests/data/fetch.sh fetches it)"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$cli" extract "$file" --var TEMP --iso 10 --validate --stats --quiet --out "$out/t10.npy" >"$out/stats" 2>&1
rc=$?
cat "$out/stats"
[ "$rc" -eq 0 ] || { echo "exit code $rc, expected 0"; exit 1; }
grep -q '"simplicial_complex":true,"manifold":true,"oriented":true,"boundary_on_grid_boundary":true' "$out/stats" || { echo "a check failed"; exit 1; }
# A time slice between months validates against the missing region of the months around it.
"$cli" extract "$file" --var TEMP --iso 10.0037012 --at-t 1000 --validate --stats --quiet --out "$out/t1000.ply" >"$out/slice" 2>&1
rc=$?
cat "$out/slice"
[ "$rc" -eq 0 ] || { echo "--at-t 1000: exit code $rc, expected 0"; exit 1; }
grep -q '"simplicial_complex":true,"manifold":true,"oriented":true,"boundary_on_grid_boundary":true' "$out/slice" || { echo "--at-t 1000: a check failed"; exit 1; }
