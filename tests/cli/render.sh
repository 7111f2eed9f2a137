#!/usr/bin/env bash
# render.sh ISOHULL WORKDIR: isohull render draws what it should, checked in the PNG itself
# (decoded here): a sphere covers the disk its silhouette cone predicts, is shaded brightest at
# its centre (the headlight) and darker towards its rim; a 4D volume drawn at two times gives two
# different pictures; the same run gives the same bytes; bad options are one-line errors that
# write nothing. Under the validation layer (ISOHULL_VULKAN_VALIDATION=1), any message failing.
set -eu
isohull=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
export ISOHULL_VULKAN_VALIDATION=1
sphere=(--expr "x^2+y^2+z^2" --dims 81,81,81 --bounds -1:1,-1:1,-1:1 --iso 0.36)
"$isohull" render "${sphere[@]}" --size 400x300 --camera 30,20,2.8 --png "$dir/sphere.png" --stats --quiet >"$dir/sphere.json"
"$isohull" render "${sphere[@]}" --size 400x300 --camera 30,20,2.8 --png "$dir/again.png" --quiet
cmp "$dir/sphere.png" "$dir/again.png"
moving_field=(--expr "x^2+y^2+z^2+0.6*t*x*y" --dims 40,40,40,5 --bounds -1:1,-1:1,-1:1,0:1)
moving=("${moving_field[@]}" --iso 0.3)
"$isohull" render "${moving[@]}" --t 0 --size 200x200 --png "$dir/t0.png" --quiet
"$isohull" render "${moving[@]}" --t 0.85 --size 200x200 --png "$dir/t085.png" --quiet
# An interval volume drawn as a volume: two bands of a spherical shell (blue inside, red outside).
shell_field=(--expr "x^2+y^2+z^2" --dims 48,48,48 --bounds -1:1,-1:1,-1:1)
shell=("${shell_field[@]}" --levels 0.02,0.05,0.12)
"$isohull" render "${shell[@]}" --size 240x200 --camera 30,20,2.8 --png "$dir/bands.png" --stats --quiet >"$dir/bands.json"
"$isohull" render "${shell[@]}" --size 240x200 --camera 30,20,2.8 --density 0.5 --png "$dir/thin.png" --quiet
/usr/bin/python3 - "$dir" "$(dirname "$0")" <<'PY'
import json, math, struct, sys, zlib
import numpy as np

sys.path.insert(0, sys.argv[2])
from png_read import read_png

d = sys.argv[1]
img = read_png(d + "/sphere.png")
h, w, _ = img.shape
background = img[0, 0]
covered = np.any(img != background, axis=2)
stats = json.load(open(d + "/sphere.json"))
assert abs(covered.sum() - stats["surface_pixels"]) <= stats["surface_pixels"] * 0.01, (covered.sum(), stats)
# The silhouette of a sphere of radius r seen from distance D is a disk of radius tan(asin(r/D)),
# over tan(fov/2) of half the image's height. The camera's distance is 2.8 bounding radii (the
# mesh's box: about the sphere's cube).
r = 0.6
bounding = 0.5 * math.sqrt(3) * 2 * r
D = 2.8 * bounding
disk = math.tan(math.asin(r / D)) / math.tan(math.radians(35) / 2) * h / 2
want = math.pi * disk * disk
assert abs(covered.sum() - want) < 0.04 * want, (covered.sum(), want)
ys, xs = np.nonzero(covered)
assert abs(xs.mean() - (w - 1) / 2) < 2 and abs(ys.mean() - (h - 1) / 2) < 2, (xs.mean(), ys.mean())
# Shading: brightest towards the centre, darker towards the rim.
lum = img.sum(axis=2)
radius = np.hypot(xs - xs.mean(), ys - ys.mean()) / disk
inner, outer = lum[ys[radius < 0.3], xs[radius < 0.3]].mean(), lum[ys[radius > 0.85], xs[radius > 0.85]].mean()
assert inner > 1.5 * outer, (inner, outer)
assert lum[covered].std() > 20, lum[covered].std()
a, b = read_png(d + "/t0.png"), read_png(d + "/t085.png")
for im in (a, b):
    assert np.any(im != im[0, 0], axis=2).mean() > 0.05
assert np.abs(a - b).sum(axis=2).astype(bool).mean() > 0.02, "the two times look alike"
# The shell: covers the outer sphere's disk; red (the outer band) at the rim, where the ray grazes
# it alone, more blue towards the centre, where it crosses the inner band too; a lower density
# lets more of the background through.
sphere_pixels = covered.sum()
img, thin = read_png(d + "/bands.png"), read_png(d + "/thin.png")
h, w, _ = img.shape
covered = np.any(img != background, axis=2)
stats = json.load(open(d + "/bands.json"))
assert stats["bands"] == 2 and stats["tetrahedra"] > 0 and abs(covered.sum() - stats["covered_pixels"]) <= 0.01 * stats["covered_pixels"], stats
r = math.sqrt(0.12)
D = 2.8 * math.sqrt(3) * r
disk = math.tan(math.asin(r / D)) / math.tan(math.radians(35) / 2) * h / 2
assert abs(covered.sum() - math.pi * disk * disk) < 0.06 * math.pi * disk * disk, (covered.sum(), math.pi * disk * disk)
ys, xs = np.nonzero(covered)
radius = np.hypot(xs - xs.mean(), ys - ys.mean()) / disk
def mean_colour(im, sel): return im[ys[sel], xs[sel]].astype(float).mean(axis=0)
rim, centre = mean_colour(img, (radius > 0.8) & (radius < 0.95)), mean_colour(img, radius < 0.25)
assert rim[0] > 1.5 * rim[2], rim  # red
assert centre[2] / centre[0] > 1.3 * rim[2] / rim[0], (centre, rim)  # more blue inside
def strength(im): return np.abs(im[covered].astype(float) - background).sum(axis=1).mean()
assert strength(thin) < 0.8 * strength(img), (strength(thin), strength(img))
print("render: sphere covers %d pixels (%d predicted), centre %.0f rim %.0f; two times differ; bands: rim %s centre %s" %
      (sphere_pixels, want, inner, outer, rim.round(), centre.round()))
PY
# Bad options: one line, exit 1, no image.
bad() {  # bad PATTERN ARGS...
  local pattern=$1 rc=0
  shift
  "$isohull" render "$@" --png "$dir/bad.png" 2>"$dir/err" || rc=$?
  [ "$rc" = 1 ] && [ "$(wc -l <"$dir/err")" = 1 ] && grep -Eq -- "$pattern" "$dir/err" && [ ! -e "$dir/bad.png" ] ||
    { echo "render $*: exit $rc, $(cat "$dir/err")" >&2; exit 1; }
}
bad "a 3D volume, or a 4D one with --t, not a 2D one" --expr "x^2+y^2" --dims 20,20 --iso 0.3
bad "a 4D volume is drawn at one time: give --t" "${moving[@]}"
bad "--t is for 4D volumes" "${sphere[@]}" --t 0.5
bad "--t 3 is outside the time range" "${moving[@]}" --t 3
bad "--size 8x8: give WxH, each a whole number of pixels from 16 to 8192" "${sphere[@]}" --size 8x8
bad "--size 400: give WxH" "${sphere[@]}" --size 400
bad "--camera 0,0,1: the distance is in radii" "${sphere[@]}" --camera 0,0,1
bad "--camera 0,0: give AZIMUTH,ELEVATION,DISTANCE" "${sphere[@]}" --camera 0,0
bad "--iso: give the isovalue" --expr "x^2+y^2+z^2" --dims 8,8,8
bad "--scale 1,0,1: each factor finite and not 0" "${sphere[@]}" --scale 1,0,1
bad "--scale 1,2: give SX,SY,SZ" "${sphere[@]}" --scale 1,2
bad "--iso and --t are for surfaces" "${shell[@]}" --iso 0.1
bad "interval volumes of 3D volumes are drawn, not of a 4D one" "${moving_field[@]}" --range 0.2:0.4
bad "--density: a positive number" "${shell[@]}" --density 0
bad "--range 0.4:0.2: A must be below B" "${shell_field[@]}" --range 0.4:0.2
bad "give --range A:B or --levels L1,L2,... \(one of them\)" "${shell[@]}" --range 0.1:0.2
echo "render: bad options refused"
