#!/usr/bin/env bash
# view.sh ISOHULL WORKDIR: isohull view in a real window (Xvfb, lavapipe, the validation layer
# with synchronization validation on: any message fails the run). Scripted runs: frames are
# presented, a screenshot is the picture isohull render --frame grid makes of the same scene
# (pixel for pixel) for a surface, a 4D field at a time and an interval volume; the isovalue
# key, the time and playing change what is drawn; resizing gives screenshots of the new size;
# closing exits 0. Real input (xdotool through the X server): keys and a drag change the state,
# Q quits. Headless (no display) the same picture. No display without --headless: a one-line
# error and exit 1. Bad scripts: one-line errors.
set -eu
isohull=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir"
cd "$dir"
export ISOHULL_VULKAN_VALIDATION=1
sphere=(--expr "x^2+y^2+z^2" --dims 48,48,48 --bounds -1:1,-1:1,-1:1)
moving=(--expr "x^2+y^2+z^2+0.6*t*x*y" --dims 40,40,40,5 --bounds -1:1,-1:1,-1:1,0:1 --iso 0.3)
shell=("${sphere[@]}" --levels 0.02,0.05,0.12)

# No display: one line, exit 1, nothing drawn or left.
rc=0
env -u DISPLAY "$isohull" view "${sphere[@]}" --iso 0.36 2>err >out || rc=$?
[ "$rc" = 1 ] && [ "$(wc -l <err)" = 1 ] && grep -q "no window: .*isohull render draws without a window" err && [ ! -s out ] ||
  { echo "view with no display: exit $rc, $(cat err)" >&2; exit 1; }

# Bad scripts and options: refused before any window opens (no display needed).
bad() {  # bad PATTERN ARGS...
  local pattern=$1 rc=0
  shift
  env -u DISPLAY "$isohull" view "$@" 2>err >out || rc=$?
  [ "$rc" = 1 ] && [ "$(wc -l <err)" = 1 ] && grep -Eq -- "$pattern" err ||
    { echo "view $*: exit $rc, $(cat err)" >&2; exit 1; }
}
bad "--script: no command 'jump'" "${sphere[@]}" --iso 0.3 --script "frames 1; jump 3"
bad "--script: no key 'f5'" "${sphere[@]}" --iso 0.3 --script "key f5"
bad "--script: 'drag' needs a number, not 'left'" "${sphere[@]}" --iso 0.3 --script "drag left 3"
bad "--script: 'iso 1 2': 'iso' takes 1 argument" "${sphere[@]}" --iso 0.3 --script "iso 1 2"
bad "--iso: give the isovalue" "${sphere[@]}"
bad "--iso is for surfaces" "${shell[@]}" --iso 0.1
bad "--size 8x8: give WxH" "${sphere[@]}" --iso 0.3 --size 8x8
bad "--t is for 4D volumes" "${sphere[@]}" --iso 0.3 --t 0.5

in_x() { xvfb-run -a -s "-screen 0 1280x1024x24" "$@"; }

# A surface, extracted by the embedded extractor on the window's device (--backend vulkan; the
# default on lavapipe is the CPU, as below): screenshots before and after an orbit, the
# isovalue key, a resize.
in_x "$isohull" view "${sphere[@]}" --iso 0.36 --size 400x300 --quiet --stats --backend vulkan \
  --screenshots shot- --script "frames 2; screenshot a.png; key s; drag 60 -20; screenshot turned.png; scroll 3; pan 40 -30; screenshot moved.png; key r; key up; screenshot up.png; resize 320x240; screenshot small.png; print; close" >surface.json
"$isohull" render "${sphere[@]}" --iso 0.36 --size 400x300 --frame grid --png a_render.png --quiet
# The drag of 60, -20 pixels turns the camera by 0.3 degrees a pixel (controls.cpp).
"$isohull" render "${sphere[@]}" --iso 0.36 --size 400x300 --frame grid --camera 17,19,2.8 --png turned_render.png --quiet
# A 4D field at t = 0.35 (between stored steps), and played on.
in_x "$isohull" view "${moving[@]}" --t 0.35 --size 200x200 --quiet --stats \
  --script "screenshot t035.png; capture panel.png; key h; capture nopanel.png; t 0.85; screenshot t085.png; key space; frames 5; print; close" >moving.json
"$isohull" render "${moving[@]}" --t 0.35 --size 200x200 --frame grid --png t035_render.png --quiet
# Headless (no display), the CPU's extraction uploaded: the same picture.
env -u DISPLAY "$isohull" view "${sphere[@]}" --iso 0.36 --size 400x300 --headless --script "screenshot headless.png" >headless.json
# An interval volume.
in_x "$isohull" view "${shell[@]}" --size 240x200 --quiet --script "screenshot bands.png; close" >bands.json
"$isohull" render "${shell[@]}" --size 240x200 --frame grid --png bands_render.png --quiet

/usr/bin/python3 - "$here" <<'PY'
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from png_read import read_png

def lines(path): return [json.loads(l) for l in open(path)]

def same(a, b):  # the viewer's screenshot against isohull render's image
    x, y = read_png(a), read_png(b)
    assert x.shape == y.shape, (a, x.shape, y.shape)
    differ = np.abs(x - y).max(axis=2) > 2
    assert differ.mean() < 0.002, (a, b, differ.mean())
    return x

surface = lines("surface.json")
shots = {s["screenshot"]: s for s in surface if "screenshot" in s}
a = same("a.png", "a_render.png")
assert open("shot-0001.png", "rb").read() == open("a.png", "rb").read(), "key S: the same picture, numbered"
background = a[0, 0]
covered = np.any(a != background, axis=2)
assert 0.05 < covered.mean() < 0.5 and abs(covered.sum() - shots["a.png"]["covered_pixels"]) <= 0.01 * covered.sum(), covered.mean()
lum = a.sum(axis=2)[covered]
assert lum.std() > 20, lum.std()  # shaded by the normals, not flat
up = read_png("up.png")
assert shots["up.png"]["state"]["iso"] > shots["a.png"]["state"]["iso"] and shots["up.png"]["state"]["extractions"] == 2, shots["up.png"]
assert np.any(up != background, axis=2).sum() > covered.sum(), "a larger isovalue: a larger sphere"
assert read_png("small.png").shape == (240, 320, 3) and shots["small.png"]["width"] == 320
turned = shots["turned.png"]["state"]
assert (turned["azimuth"], turned["elevation"]) == (17, 19), turned
same("turned.png", "turned_render.png")
moved = shots["moved.png"]["state"]
assert abs(moved["distance"] - 2.8 * 0.9 ** 3) < 1e-9, moved  # the wheel: 0.9 a step closer
moved_img, turned_img = read_png("moved.png"), read_png("turned.png")
assert np.any(moved_img != background, axis=2).sum() > 1.2 * np.any(turned_img != background, axis=2).sum(), "closer: larger"
ys, xs = np.nonzero(np.any(moved_img != background, axis=2))
ty, tx = np.nonzero(np.any(turned_img != background, axis=2))
assert xs.mean() > tx.mean() + 10 and ys.mean() < ty.mean() - 5, ((xs.mean(), ys.mean()), (tx.mean(), ty.mean()))  # panned right and up: the sphere follows the drag
assert shots["up.png"]["state"]["azimuth"] == 35, "R puts the camera back"
final = surface[-1]
assert final["frames"] >= 8 and final["final"]["width"] == 320, final

same("headless.png", "a_render.png")

moving = lines("moving.json")
shots = {s["screenshot"]: s for s in moving if "screenshot" in s}
t035 = same("t035.png", "t035_render.png")
t085 = read_png("t085.png")
# capture: the window as shown, the panel drawn over the top left (dark and light text pixels);
# H hides it.
panel, nopanel = read_png("panel.png"), read_png("nopanel.png")
corner = (slice(0, 40), slice(0, 120))
assert np.abs(panel[corner] - t035[corner]).sum(axis=2).astype(bool).mean() > 0.3, "no panel drawn"
assert np.array_equal(nopanel, t035), "H: no panel"
assert np.abs(t035 - t085).sum(axis=2).astype(bool).mean() > 0.02, "two times look alike"
printed = [s for s in moving if "frame" in s and "screenshot" not in s and "frames" not in s][-1]
assert printed["playing"] and printed["t"] != 0.85, printed  # played on from 0.85 (and wrapped, maybe)

bands = same("bands.png", "bands_render.png")
print("view: screenshots equal isohull render's images (surface embedded and headless, 4D at t, interval volume); the isovalue key, time, play, resize and orbit change the picture")
PY
# Real input through the X server: the isovalue keys, a drag, then Q.
if command -v xdotool >/dev/null; then
  cat >input.sh <<EOF
set -eu
"$isohull" view ${sphere[*]} --iso 0.36 --size 400x300 --quiet --stats --script "frames 1; print; frames 100000000" >input.json &
pid=\$!
for i in \$(seq 600); do [ -s input.json ] && break; sleep 0.1; done
win=\$(xdotool search --sync --name "isohull view" | head -1)
xdotool mousemove --window "\$win" 300 220
xdotool key Up Up
xdotool mousedown 1 mousemove_relative 30 0 mousemove_relative 30 0 mouseup 1
xdotool key q
wait \$pid
EOF
  in_x bash input.sh
  /usr/bin/python3 - <<'PY'
import json
lines = [json.loads(l) for l in open("input.json")]
first, final = lines[0], lines[-1]["final"]
assert final["iso"] > first["iso"] and final["extractions"] >= 2, (first, final)
assert final["azimuth"] < first["azimuth"], (first, final)
print("view: real keys and a drag through X changed the isovalue (%g to %g) and the camera (%g to %g degrees); Q quit" %
      (first["iso"], final["iso"], first["azimuth"], final["azimuth"]))
PY
else
  echo "view: xdotool not installed: real input not tested" >&2
fi
