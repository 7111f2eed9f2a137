#!/usr/bin/python3
"""isohull against VTK's vtkFlyingEdges3D, in one run, at the same thread count.

    /usr/bin/python3 tests/bench/flying_edges.py [--threads N] [--repeat K] [--bench build/isohull-bench-extract]

Needs Debian's python3-vtk9 and python3-numpy (use /usr/bin/python3: a pyenv python does not see
them). The fields are the ones of tests/bench/bench_extract.cpp (256^3 float sphere, gyroid with
8 periods, Marschner-Lobb; the CT head from shared/data/fetch.sh when present), sampled the same
way. FlyingEdges runs in this process: "fresh" is its first call, "reused" the best of K more
(freed memory is reused, as a renderer's repeated calls would); isohull's figures come from its
Google Benchmark binary in the same two modes (/T/0 fresh mesh and buffers each call, /T/1
reused). Ratios are throughputs, isohull over FlyingEdges: above 1 means isohull is faster.
Normals, gradients and scalars are off in FlyingEdges, as isohull computes none by default.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import vtk
from vtk.util import numpy_support


def sampled(n, f):
    t = np.linspace(-1.0, 1.0, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")  # axis 0 (x) fastest in memory
    return f(x, y, z).astype(np.float32), (2.0 / (n - 1),) * 3


def fields():
    k = 8 * math.pi
    yield "sphere", 0.5, *sampled(256, lambda x, y, z: x * x + y * y + z * z)
    yield "gyroid", 0.0, *sampled(256, lambda x, y, z: np.sin(k * x) * np.cos(k * y) + np.sin(k * y) * np.cos(k * z) + np.sin(k * z) * np.cos(k * x))

    def ml(x, y, z):
        r = np.sqrt(x * x + y * y)
        return (1 - np.sin(math.pi * z / 2) + 0.25 * (1 + np.cos(2 * math.pi * 6 * np.cos(math.pi * r / 2)))) / (2 * 1.25)

    yield "marschner_lobb", 0.5, *sampled(256, ml)
    data = os.environ.get("ISOHULL_DATA", os.path.expanduser("~/.cache/isohull-data"))
    raw = os.path.join(data, "ct-head", "ct_head.raw")
    if os.path.exists(raw):  # the header of shared/data/fetch.sh: 256 x 256 x 108 int16, little endian
        volume = np.fromfile(raw, dtype="<i2").reshape(108, 256, 256)
        yield "ct_head_bone", 226.0, volume, (0.9570312, 0.9570312, 1.5)


def flying_edges(volume, spacing, iso, repeat):
    image = vtk.vtkImageData()
    image.SetDimensions(volume.shape[2], volume.shape[1], volume.shape[0])
    image.SetSpacing(*spacing)
    array = numpy_support.numpy_to_vtk(volume.ravel(), deep=True)
    image.GetPointData().SetScalars(array)
    fe = vtk.vtkFlyingEdges3D()
    fe.SetInputData(image)
    fe.SetValue(0, iso)
    fe.ComputeNormalsOff()
    fe.ComputeGradientsOff()
    fe.ComputeScalarsOff()
    times = []
    for _ in range(repeat + 1):
        fe.Modified()
        t0 = time.perf_counter()
        fe.Update()
        times.append(time.perf_counter() - t0)
    return times[0], min(times[1:]), fe.GetOutput().GetNumberOfCells()


def isohull_times(bench, threads):
    out = subprocess.run([bench, f"--benchmark_filter=^extract/.*/{threads}/[01]$", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    result = {}
    for b in json.loads(out)["benchmarks"]:
        _, name, t, reuse = b["name"].split("/")
        result[(name, int(reuse))] = (b["real_time"] / 1e3, b.get("simplices", 0))  # ms -> s
    return result


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--bench", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "isohull-bench-extract"))
    a = p.parse_args()
    vtk.vtkSMPTools.Initialize(a.threads)
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()} ({vtk.vtkSMPTools.GetBackend()} backend), {a.threads} thread(s)", file=sys.stderr)
    fe = {}
    for name, iso, volume, spacing in fields():
        fe[name] = flying_edges(volume, spacing, iso, a.repeat)
    iso = isohull_times(a.bench, a.threads)
    print("| case | FlyingEdges fresh / reused | triangles | isohull fresh / reused | simplices | ratio fresh / reused |")
    print("|---|---|---|---|---|---|")
    for name, (fresh, reused, cells) in fe.items():
        i0, s = iso.get((name, 0), (float("nan"), 0))
        i1, _ = iso.get((name, 1), (float("nan"), 0))
        print(f"| {name} | {fresh * 1e3:.0f} / {reused * 1e3:.0f} ms | {cells:,} | {i0 * 1e3:.0f} / {i1 * 1e3:.0f} ms | {int(s):,} | "
              f"{fresh / i0:.2f} / {reused / i1:.2f} |")


if __name__ == "__main__":
    main()
