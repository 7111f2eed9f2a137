#!/usr/bin/env bash
# interval_checksums.sh ISOHULL WORKDIR [vulkan]: isohull interval writes exactly the bytes
# recorded before its speed work (issue 12): 2D .off and .npy, 3D multi-level .vtu (also with
# --hull-below and with missing values), 4D .vtu, a 5D field (a 6D lifted extraction, lazy
# tables), a u16 raw input with a rectilinear axis and a 3D .npy; with several thread counts. With
# "vulkan", --backend vulkan writes the same bytes.
set -eu
isohull=$1 dir=$2 vulkan=${3:-}
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
printf '0\n0.05\n0.1\n0.2\n0.3\n0.45\n0.5\n0.7\n0.75\n1\n' >coords.txt
/bin/echo -n "" >u16.raw
for i in $(seq 0 999); do printf "\\x$(printf %02x $(( (i * 37) % 256 )))\\x$(printf %02x $(( (i * 11 / 7) % 3 )))" >>u16.raw; done
run() {  # run BACKEND THREADS
  local b=$1 t=$2 o="$1.$2"
  x() { local out=$1; shift; "$isohull" interval "$@" --backend "$b" --threads "$t" --quiet --out "$o.$out"; }
  x ring.off --expr "x^2+y^2" --dims 41,37 --levels 0.2,0.35,0.5
  x ring.npy --expr "sin(3*x)*cos(2*y)" --dims 53,47 --range -0.3:0.4
  x sphere.vtu --expr "(x-.5)^2+(y-.5)^2+(z-.5)^2" --dims 24,23,22 --bounds 0:1,0:1,0:1 --levels 0.03,0.05,0.08
  x below.vtu --expr "(x-.5)^2+(y-.5)^2+(z-.5)^2" --dims 24,23,22 --bounds 0:1,0:1,0:1 --levels 0.03,0.05,0.08,0.1 --hull-below
  x gyroid.npy --expr "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" --dims 45,41,37 --range 0:0.2
  x missing.vtu --expr "sqrt(0.6-x^2)+y*z" --dims 31,29,27 --levels 0.2,0.5,0.9
  x raw.vtu u16.raw --dims 10,10,10 --type u16 --coords 0=coords.txt --levels 40,300,700
  x four.vtu --expr "sin(3*x)+cos(2*y)+z*t" --dims 7,6,6,5 --range -0.2:0.4
  x five.vtu --expr "x^2+y^2+z^2+t^2+u^2" --dims 6,5,5,4,4 --range 0.5:0.9
}
run cpu 1
run cpu 3
[ "$vulkan" = vulkan ] && run vulkan 2
for f in cpu.1.*; do
  for g in cpu.3 ${vulkan:+vulkan.2}; do cmp "$f" "$g.${f#cpu.1.}"; done
done
sha256sum --quiet -c - <<'SUMS'
2e34fff92373da08041454f25ebb405300549afeb1cdbe282e81d901ebb85255  cpu.1.below.vtu
d58223b4a1a2e25464426b353117ae4d89772438078c391a5b620a8861ba1d30  cpu.1.five.vtu
8f69f096b5678c28ded23e274484a01691986cbc3b4239d1449f16775a03f428  cpu.1.four.vtu
05f346974a0d592b28d31ec65ecb6cfd53cbc4d989450f179209a69f7138dc3e  cpu.1.gyroid.band.npy
9b179c5f089ef6c5aba42252b0658db2b13561201d7cf7a2aff61d85b8b99381  cpu.1.gyroid.simplices.npy
2c4acc8d003badbbc19af0b0caf74463dc409b5af6932b2fb8bfd0ee2fd3e374  cpu.1.gyroid.vertices.npy
4659cafd8f1a00eefe14d0b26a2c45e0e3e19162118b00db902ec0d3fae92d94  cpu.1.missing.vtu
f62fe0ee661707b2832fc62f0e3397d52e2d51a9c7c4867a93368de3b66029f7  cpu.1.raw.vtu
81ec2c9574ddfe8ac7bc59412c4cdd4601d94cc591f16257b581ace0746dd094  cpu.1.ring.band.npy
68e9f8889b18b1da9ff773c5c5e4541959aba93e51a4e7ecd5cb41015abf1a85  cpu.1.ring.off
2f13dd1b8de4b0398feae6004dd4d79bf3f81a37ef602bcef0aab7d51b4c8e95  cpu.1.ring.simplices.npy
a4770fbc84498742e147cf6ffd15b5227e1255de6edb86325282dd4f2b71f1bd  cpu.1.ring.vertices.npy
9e481b811ce3f72e074300a14b5273cf1f631318b5ddf35f4aa608f153a59bff  cpu.1.sphere.vtu
SUMS
echo "checksums unchanged"
