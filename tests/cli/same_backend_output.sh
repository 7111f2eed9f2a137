#!/usr/bin/env bash
# same_backend_output.sh ISOHULL WORKDIR: --backend vulkan and --backend cpu write byte-identical
# files (2D, 3D, 4D and 5D; .off prints every coordinate with %.9g, so positions are compared bit
# for bit), and --stats names the backend and device. So do `isohull slice` of a 4D mesh at
# times between and at stored steps, along an axis and by an oblique plane, and extract --at-t
# and --frames.
set -eu
isohull=$1 dir=$2
mkdir -p "$dir"
run() {  # run NAME ARGS...: both backends, compare
  local name=$1; shift
  for b in cpu vulkan; do
    "$isohull" extract "$@" --backend $b --quiet --out "$dir/$name.$b.off"
  done
  cmp "$dir/$name.cpu.off" "$dir/$name.vulkan.off"
}
run circle --expr "x^2+y^2" --dims 101,89 --iso 0.3
run gyroid --expr "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" --dims 45,41,37 --iso 0.1
run sphere4 --expr "x^2+y^2+z^2+t^2" --dims 13,11,12,9 --iso 0.6
run sphere5 --expr "x^2+y^2+z^2+t^2+u^2" --dims 7,6,5,6,5 --iso 0.7
run infinities --expr "x<0 ? 1/0 : (x>0.5 ? -1/0 : x^2+y^2+z^2)" --dims 20,20,20 --bounds -1:1,-1:1,-1:1 --iso 0.5
"$isohull" extract --expr "(x-0.4*t)^2+y^2+z^2" --dims 21,19,20,9 --iso 0.3 --quiet --out "$dir/moving.ihmesh"
slice() {  # slice NAME ARGS...: both backends, compare
  local name=$1; shift
  for b in cpu vulkan; do
    "$isohull" slice "$dir/moving.ihmesh" "$@" --backend $b --quiet --validate --out "$dir/$name.$b.off"
  done
  cmp "$dir/$name.cpu.off" "$dir/$name.vulkan.off"
}
slice between --t 0.37
slice stored --t 0.5
slice axis --axis 1 --at 0.1
slice oblique --hyperplane 1,0.5,0,1:0.2
for b in cpu vulkan; do  # extract --at-t and --frames slice on the backend they extract on
  "$isohull" extract --expr "(x-0.4*t)^2+y^2+z^2" --dims 21,19,20,9 --iso 0.3 --at-t 0.37 --backend $b --quiet --out "$dir/at.$b.off"
  "$isohull" extract --expr "(x-0.4*t)^2+y^2+z^2" --dims 21,19,20,9 --iso 0.3 --frames 3 --backend $b --quiet --out "$dir/f.$b.%d.off"
done
cmp "$dir/at.cpu.off" "$dir/at.vulkan.off"
for k in 0 1 2; do cmp "$dir/f.cpu.$k.off" "$dir/f.vulkan.$k.off"; done
"$isohull" slice "$dir/moving.ihmesh" --t 0.37 --backend vulkan --stats --out "$dir/s.off" | grep -q '"backend":"vulkan","device":"'
"$isohull" extract --expr "x^2+y^2+z^2" --dims 9,9,9 --iso 0.5 --backend vulkan --stats | grep -q '"backend":"vulkan","device":"'
echo "identical"
