#!/usr/bin/env bash
# same_output.sh ISOHULL WORKDIR: 1 and 2 threads write byte-identical files in every format.
set -eu
isohull=$1 dir=$2
mkdir -p "$dir"
for ext in off vtu obj ply; do
  for t in 1 2; do
    "$isohull" extract --expr "sin(4*x)*cos(3*y)+z" --dims 41,37,29 --iso 0.2 --threads $t --quiet --out "$dir/m$t.$ext"
  done
  cmp "$dir/m1.$ext" "$dir/m2.$ext"
done
echo "identical"
