#!/usr/bin/python3
"""The Python module's overhead and its speed against scikit-image, on one thread, in one run.

    /usr/bin/python3 tests/bench/python_vs.py --build build [--repeat K (7)] [--n 256]

On an n^3 float32 sphere (x^2 + y^2 + z^2 on [-1, 1]^3, level 0.5, sampled as
tests/bench/bench_extract.cpp samples it):
  (a) isohull.extract against the library call it makes, isohull::Extractor::extract from C++
      (build/isohull-bench-python-baseline, a process reading the same array from a .npy),
      both with scratch buffers kept between calls and a fresh output mesh each call;
  (b) isohull.marching_cubes against skimage.measure.marching_cubes on the same array.
K rounds (--repeat) alternate the contenders, so that load from elsewhere falls on both: in
(a) each round is the best of 3 calls of each side (the C++ side a process of its own, the
first call of which warms its scratch buffers), in (b) one call of each. The best and the
median over the rounds are printed, with the ratios of the medians and of the bests (the
machine's noise moves the medians most).
Needs a build with -DISOHULL_BUILD_PYTHON=ON and the benchmarks (the default), and Debian's
python3-numpy and python3-skimage (use /usr/bin/python3: a pyenv python does not see them).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def sphere(n):
    t = np.linspace(-1.0, 1.0, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")  # x, isohull's axis 0, is numpy's last axis
    return (x * x + y * y + z * z).astype(np.float32)


def timed(call, repeat):
    """Seconds of each call; the previous result is freed before the clock starts."""
    seconds = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = call()
        seconds.append(time.perf_counter() - t0)
        del result
    return seconds


def summary(name, seconds):
    print(f"  {name:<34} best {min(seconds) * 1e3:9.2f} ms   median {statistics.median(seconds) * 1e3:9.2f} ms   ({len(seconds)} runs)")
    return statistics.median(seconds)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default="build", help="the CMake build directory")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--n", type=int, default=256, help="vertices per axis")
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.build, "python"))
    import isohull
    from skimage import measure

    baseline = os.path.join(args.build, "isohull-bench-python-baseline")
    volume = sphere(args.n)
    level = 0.5
    print(f"{args.n}^3 float32 sphere, level {level}, one thread, {os.cpu_count()} CPUs here")
    print("(a) extract")
    extract = lambda: isohull.extract(volume, level, backend="cpu", threads=1)
    cpp_rounds, py_rounds = [], []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "sphere.npy")
        np.save(path, volume)
        for _ in range(args.repeat):
            out = json.loads(subprocess.run([baseline, path, str(level), "3"], check=True, capture_output=True, text=True).stdout)
            cpp_rounds.append(min(out["seconds"]))
            # The C++ side has just read its volume from the file (in cache when it extracts);
            # the child evicted ours, so it is read once here too.
            volume.max()
            py_rounds.append(min(timed(extract, 3)))
    vertices, simplices = extract()
    assert (len(vertices), len(simplices)) == (out["vertices"], out["simplices"]), "not the same mesh as the C++ call"
    del vertices, simplices
    if os.environ.get("PYTHON_VS_DEBUG"): print("  rounds:", [round(x * 1e3, 1) for x in cpp_rounds], [round(x * 1e3, 1) for x in py_rounds])
    c = summary("C++ Extractor::extract", cpp_rounds)
    p = summary("isohull.extract", py_rounds)
    print(f"  Python / C++ (medians): {p / c:.3f}, (bests): {min(py_rounds) / min(cpp_rounds):.3f}  (goal: at most 1.1)")

    print("(b) marching_cubes")
    ours, theirs = [], []
    for _ in range(args.repeat):
        ours += timed(lambda: isohull.marching_cubes(volume, level, threads=1), 1)
        theirs += timed(lambda: measure.marching_cubes(volume, level), 1)
    o = summary("isohull.marching_cubes", ours)
    t = summary("skimage.measure.marching_cubes", theirs)
    print(f"  skimage / isohull (medians): {t / o:.1f}x, (bests): {min(theirs) / min(ours):.1f}x  (goal: at least 5)")

if __name__ == "__main__":
    main()
