#!/usr/bin/env bash
# check_render.sh RENDERER OUT.png: the embedding example draws the extracted mesh offscreen;
# the PNG must exist, be a PNG, and show the surface (thousands of lit pixels).
set -eu
out=$("$1" "$2" 256)
echo "$out"
echo "$out" | grep -q '"nonempty":true'
lit=$(echo "$out" | sed -n 's/.*"lit_pixels":\([0-9]*\).*/\1/p')
[ "$lit" -gt 5000 ] || { echo "only $lit lit pixels"; exit 1; }
[ "$(head -c 8 "$2" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "$2 is not a PNG"; exit 1; }
echo "rendered"
