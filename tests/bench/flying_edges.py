#!/usr/bin/python3
"""isohull against VTK's vtkFlyingEdges3D, in one run, at the same thread count.

    /usr/bin/python3 tests/bench/flying_edges.py [--threads N] [--repeat K (5)] [--bench build/isohull-bench-extract]

Needs Debian's python3-vtk9 and python3-numpy (use /usr/bin/python3: a pyenv python does not see
them). The fields are the ones of tests/bench/bench_extract.cpp (256^3 float sphere, gyroid with
8 periods, Marschner-Lobb; the CT head from tests/data/fetch.sh when present), sampled the same
way. Two modes, each the best of K (--repeat) rounds in which FlyingEdges and isohull alternate:
"fresh", a process making one call, its output in memory it has not touched yet (a one-shot
run; a child process of this script, and isohull's Google Benchmark binary /T/0 with one
iteration); "reused", repeated calls into output memory of earlier calls (a renderer's case;
the mean of 5 FlyingEdges calls after its first, and of isohull's /T/1 iterations). Ratios are throughputs, isohull over
FlyingEdges: above 1 means isohull is faster.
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
    if os.path.exists(raw):  # the header of tests/data/fetch.sh: 256 x 256 x 108 int16, little endian
        volume = np.fromfile(raw, dtype="<i2").reshape(108, 256, 256)
        yield "ct_head_bone", 226.0, volume, (0.9570312, 0.9570312, 1.5)


def flying_edges_filter(volume, spacing, iso):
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
    fe._keep = (image, array)
    return fe


def timed_update(fe):
    fe.Modified()
    t0 = time.perf_counter()
    fe.Update()
    return time.perf_counter() - t0


def one_shot(name, threads):
    """Child process: one FlyingEdges call on case `name`, its output in fresh memory."""
    vtk.vtkSMPTools.Initialize(threads)
    for n, iso, volume, spacing in fields():
        if n == name:
            fe = flying_edges_filter(volume, spacing, iso)
            t = timed_update(fe)
            print(json.dumps({"seconds": t, "cells": fe.GetOutput().GetNumberOfCells()}))


def flying_edges_round(name, fe, threads):
    """One round of FlyingEdges: a process making one call (fresh), and the mean of 5 calls of
    a filter that has run before (reused)."""
    out = subprocess.run([sys.executable, __file__, "--one-shot", name, "--threads", str(threads)],
                         capture_output=True, text=True, check=True).stdout
    fresh = json.loads(out)["seconds"]
    return fresh, sum(timed_update(fe) for _ in range(5)) / 5


def isohull_round(bench, name, threads):
    """One round of isohull's benchmark binary in the same modes, in seconds: a process making
    one call (/T/0, one iteration), and the mean of /T/1's iterations."""
    def run(mode, extra):
        out = subprocess.run([bench, f"--benchmark_filter=^extract/{name}/{threads}/{mode}$", "--benchmark_format=json"] + extra,
                             capture_output=True, text=True, check=True).stdout
        b = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"][0]
        return b["real_time"] / 1e3, b.get("simplices", 0)  # ms -> s

    fresh, _ = run(0, ["--benchmark_min_time=0"])
    reused, simplices = run(1, [])
    return fresh, reused, simplices


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--bench", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "isohull-bench-extract"))
    p.add_argument("--one-shot", help=argparse.SUPPRESS)
    a = p.parse_args()
    if a.one_shot:
        return one_shot(a.one_shot, a.threads)
    vtk.vtkSMPTools.Initialize(a.threads)
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()} ({vtk.vtkSMPTools.GetBackend()} backend), {a.threads} thread(s)", file=sys.stderr)
    print("| case | FlyingEdges fresh / reused | triangles | isohull fresh / reused | simplices | ratio fresh / reused |")
    print("|---|---|---|---|---|---|")
    for name, iso, volume, spacing in fields():
        fe = flying_edges_filter(volume, spacing, iso)
        timed_update(fe)
        rounds = []  # the two programs alternate, so that both see the VM's slow and fast spells
        for _ in range(a.repeat):
            rounds.append(flying_edges_round(name, fe, a.threads) + isohull_round(a.bench, name, a.threads))
        fresh, reused, i0, i1 = (min(r[k] for r in rounds) for k in range(4))
        cells, s = fe.GetOutput().GetNumberOfCells(), rounds[0][4]
        print(f"| {name} | {fresh * 1e3:.0f} / {reused * 1e3:.0f} ms | {cells:,} | {i0 * 1e3:.0f} / {i1 * 1e3:.0f} ms | {int(s):,} | "
              f"{fresh / i0:.2f} / {reused / i1:.2f} |", flush=True)

if __name__ == "__main__":
    main()
