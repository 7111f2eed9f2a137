#!/usr/bin/python3
"""A time slice of a 4D isosurface against what a user does without one: interpolating the two
stored frames around the time linearly and extracting the 3D isosurface of that field.

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/slice_vs_interpolate.py [--isohull build/isohull] [--repeat K (5)]

The field is a sphere of radius 0.6 moving along x, (x - c(t))^2 + y^2 + z^2 with c(t) = 0.8 t^2 -
0.4 (accelerating, so that frames and times between them differ), on 64^3 x 16 vertices over
[-1, 1]^3 x [0, 1]. For times between stored steps it prints the slice's time (`isohull slice
--stats`: its `seconds`, the slicing alone), the interpolation's (numpy, two
frames) plus its extraction (isohull.extract, 1 thread), the distance of each surface's vertices
from the true sphere at that time (max and mean), and the symmetric Hausdorff distance between
the two surfaces' vertex sets. Needs python3-numpy and python3-scipy (use /usr/bin/python3) and
the isohull Python module (PYTHONPATH).
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np
from scipy.spatial import cKDTree

import isohull

N, STEPS, RADIUS = 64, 16, 0.6
EXPR = "(x-(0.8*t^2-0.4))^2+y^2+z^2"


def centre(t):
    return 0.8 * t * t - 0.4


def frame(t):
    """The field at time t on the 64^3 grid, numpy order (z, y, x), float32 like --expr's."""
    g = np.linspace(-1.0, 1.0, N)
    z, y, x = np.meshgrid(g, g, g, indexing="ij")
    return ((x - centre(t)) ** 2 + y * y + z * z).astype(np.float32)


def sphere_error(points, t):
    d = np.abs(np.linalg.norm(points - np.array([centre(t), 0.0, 0.0]), axis=1) - RADIUS)
    return d.max(), d.mean()


def hausdorff(a, b):
    return max(cKDTree(b).query(a)[0].max(), cKDTree(a).query(b)[0].max())


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--isohull", default="build/isohull")
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    iso = RADIUS * RADIUS
    dt = 1.0 / (STEPS - 1)
    with tempfile.TemporaryDirectory() as d:
        mesh = os.path.join(d, "m.ihmesh")
        subprocess.run([a.isohull, "extract", "--expr", EXPR, "--dims", f"{N},{N},{N},{STEPS}", "--bounds", "-1:1,-1:1,-1:1,0:1",
                        "--iso", str(iso), "--threads", "1", "--quiet", "--out", mesh], check=True)
        frames = {k: frame(k * dt) for k in range(STEPS)}
        print(f"64^3 x {STEPS} steps, a sphere of radius {RADIUS} moving along x; medians of {a.repeat}")
        print("t      | slice ms | interp+extract ms | slice error max/mean | interp error max/mean | Hausdorff")
        for t in (0.31, 0.5, 0.77, 0.93):
            slice_s, interp_s = [], []
            for _ in range(a.repeat):
                out = subprocess.run([a.isohull, "slice", mesh, "--t", str(t), "--out", os.path.join(d, "s.npy"), "--stats", "--quiet"],
                                     check=True, stdout=subprocess.PIPE).stdout
                slice_s.append(json.loads(out)["seconds"])
                t0 = time.perf_counter()
                k = min(int(t / dt), STEPS - 2)
                w = t / dt - k
                field = (1 - w) * frames[k] + w * frames[k + 1]
                v, _ = isohull.extract(field.astype(np.float32), iso, spacing=(2 / (N - 1),) * 3, origin=(-1.0,) * 3, threads=1)
                interp_s.append(time.perf_counter() - t0)
            sliced = np.load(os.path.join(d, "s.vertices.npy")).astype(np.float64)
            interp = v.astype(np.float64)
            se, ie = sphere_error(sliced, t), sphere_error(interp, t)
            print(f"{t:<6} | {statistics.median(slice_s) * 1e3:8.2f} | {statistics.median(interp_s) * 1e3:17.2f} | "
                  f"{se[0]:.4f} / {se[1]:.5f}      | {ie[0]:.4f} / {ie[1]:.5f}       | {hausdorff(sliced, interp):.4f}")


if __name__ == "__main__":
    main()
