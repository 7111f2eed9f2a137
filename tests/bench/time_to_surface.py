#!/usr/bin/python3
"""A user's one-shot runs of `isohull extract`, beside the floors they are measured against, in
one run, alternating round by round (the machine is noisy: read the ratios).

    /usr/bin/python3 tests/bench/time_to_surface.py [--isohull build/isohull] [--repeat K (7)] [--dir D]

Cases (medians of K rounds; every round runs each command once, in turn):
  read      the 256^3 float sphere .npy (64 MB) and the CT head NRRD + raw from the page cache:
            isohull's read_seconds against the wall time of `cat FILE > /dev/null`;
  gzip      the CT head's gzip NRRD: isohull's read_seconds against zlib decoding the same
            stream (Python's zlib.decompress, the C library of isohull's previous reader)
            after the file is in memory;
  one-shot  `isohull extract sph256.npy --iso 0.5 --out s.ply --threads 1`: its wall time
            (outside the process) against read floor + extraction + write floor (writing the
            same PLY bytes with one write), and against the VTK user's equivalent: a Python
            script doing np.load + vtkFlyingEdges3D (one thread, no normals) + vtkPLYWriter;
  writers   the 5 M-triangle gyroid (8 periods, 256^3, iso 0) written as .ply, .off and .vtu:
            write_seconds against writing the same bytes with one write;
  expr      --expr sampling of the sphere and the gyroid on 256^3 with 2 threads: read_seconds.
The CT head cases need tests/data/fetch.sh's files (~/.cache/isohull-data, or ISOHULL_DATA);
the VTK case needs Debian's python3-vtk9 (use /usr/bin/python3).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

GYROID = "sin(8*_pi*x)*cos(8*_pi*y)+sin(8*_pi*y)*cos(8*_pi*z)+sin(8*_pi*z)*cos(8*_pi*x)"

VTK_SCRIPT = r"""
import sys, numpy as np, vtk
from vtk.util import numpy_support
vtk.vtkSMPTools.Initialize(1)
a = np.load(sys.argv[1])
image = vtk.vtkImageData()
image.SetDimensions(a.shape[2], a.shape[1], a.shape[0])
image.SetSpacing(*(2.0 / (n - 1) for n in a.shape[::-1]))
image.SetOrigin(-1, -1, -1)
image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(a.ravel(), deep=False))
fe = vtk.vtkFlyingEdges3D()
fe.SetInputData(image)
fe.SetValue(0, float(sys.argv[2]))
fe.ComputeNormalsOff(); fe.ComputeGradientsOff(); fe.ComputeScalarsOff()
w = vtk.vtkPLYWriter()
w.SetFileName(sys.argv[3])
w.SetFileTypeToBinary()
w.SetInputConnection(fe.GetOutputPort())
w.Write()
"""


def wall(cmd, **kw):
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, **kw).stdout
    return time.perf_counter() - t0, out


def stats_of(isohull, args):
    seconds, out = wall([isohull, "extract", *args, "--stats", "--quiet"])
    s = json.loads(out)
    s["outside_wall_seconds"] = seconds
    return s


def one_write(path, data):
    """Seconds to write `data` with one write the way isohull writes its files: into a new
    temporary file, then renamed over the old one. (Truncating the old file first would hand
    its just-freed pages to the write, which on this VM is several times faster than pages
    that have been free for a while; isohull's writes do not get that.)"""
    t0 = time.perf_counter()
    fd = os.open(path + ".tmp", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.write(fd, data)
    os.close(fd)
    os.replace(path + ".tmp", path)
    return time.perf_counter() - t0


def sphere_npy(path, n=256):
    t = np.linspace(-1.0, 1.0, n)
    z, y, x = np.meshgrid(t, t, t, indexing="ij")
    np.save(path, (x * x + y * y + z * z).astype(np.float32))


def ct_head():
    data = os.environ.get("ISOHULL_DATA", os.path.expanduser("~/.cache/isohull-data"))
    d = os.path.join(data, "ct-head")
    return d if os.path.exists(os.path.join(d, "ct_head_gzip.nhdr")) else None


def vtk_present():
    return subprocess.run([sys.executable, "-c", "import vtk"], capture_output=True).returncode == 0


def rounds(a, d):
    """Each round: every case once. Returns {name: [values...]}."""
    got = {}
    put = lambda k, v: got.setdefault(k, []).append(v)
    npy, ply = os.path.join(d, "sph256.npy"), os.path.join(d, "s.ply")
    head = ct_head()
    have_vtk = vtk_present()
    gyroid = {ext: os.path.join(d, "g" + ext) for ext in (".ply", ".off", ".vtu")}
    for _ in range(a.repeat):
        put("cat npy", wall(["sh", "-c", f"cat '{npy}' > /dev/null"])[0])
        s = stats_of(a.isohull, [npy, "--iso", "0.5", "--out", ply, "--threads", "1", "--backend", "cpu"])
        put("isohull read npy", s["read_seconds"])
        put("one-shot extraction", s["seconds"])
        put("one-shot wall", s["outside_wall_seconds"])
        with open(ply, "rb") as f:
            put("ply write floor", one_write(os.path.join(d, "floor.ply"), f.read()))
        if have_vtk:
            put("vtk one-shot wall", wall([sys.executable, "-c", VTK_SCRIPT, npy, "0.5", os.path.join(d, "vtk.ply")])[0])
        if head:
            put("cat ct raw", wall(["sh", "-c", f"cat '{head}/ct_head.raw' > /dev/null"])[0])
            put("isohull read ct nhdr", stats_of(a.isohull, [f"{head}/ct_head.nhdr", "--iso", "226", "--threads", "1"])["read_seconds"])
            put("isohull read ct gzip", stats_of(a.isohull, [f"{head}/ct_head_gzip.nhdr", "--iso", "226", "--threads", "1"])["read_seconds"])
            with open(f"{head}/ct_head.raw.gz", "rb") as f:
                packed = f.read()
            t0 = time.perf_counter()
            zlib.decompress(packed, 31)
            put("zlib decode ct gzip", time.perf_counter() - t0)
        for name, expr in (("sphere", "x^2+y^2+z^2"), ("gyroid", GYROID)):
            put(f"expr {name} 2 threads", stats_of(a.isohull, ["--expr", expr, "--dims", "256,256,256", "--iso", "0.5", "--threads", "2"])["read_seconds"])
        for ext, path in gyroid.items():
            s = stats_of(a.isohull, ["--expr", GYROID, "--dims", "256,256,256", "--iso", "0", "--threads", "2", "--out", path])
            put("gyroid simplices", s["simplices"])
            put(f"write {ext}", s["write_seconds"])
            with open(path, "rb") as f:
                data = f.read()
            put(f"write {ext} floor", one_write(os.path.join(d, "floor" + ext), data))
            put(f"size {ext} MB", len(data) / 1e6)
    return got


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--isohull", default="build/isohull")
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--dir", default=None, help="where the files go (default: a temporary folder)")
    a = p.parse_args()
    with tempfile.TemporaryDirectory(dir=a.dir) as d:
        sphere_npy(os.path.join(d, "sph256.npy"))
        got = rounds(a, d)
    med = {k: statistics.median(v) for k, v in got.items()}
    ms = lambda k: f"{med[k] * 1e3:.1f} ms" if k in med else "-"
    ratio = lambda a_, b_: f"{med[a_] / med[b_]:.2f}" if a_ in med and b_ in med else "-"
    print(f"median of {a.repeat} rounds")
    print(f"read npy 64 MB: isohull {ms('isohull read npy')}, cat {ms('cat npy')} (ratio {ratio('isohull read npy', 'cat npy')})")
    print(f"read CT head: isohull {ms('isohull read ct nhdr')}, cat {ms('cat ct raw')} (ratio {ratio('isohull read ct nhdr', 'cat ct raw')})")
    print(f"gzip CT head: isohull {ms('isohull read ct gzip')}, zlib decode alone {ms('zlib decode ct gzip')} "
          f"(zlib / isohull {ratio('zlib decode ct gzip', 'isohull read ct gzip')})")
    if "one-shot wall" in med:
        floor = med["cat npy"] + med["one-shot extraction"] + med["ply write floor"]
        print(f"one-shot sph256 -> s.ply: wall {ms('one-shot wall')}; read floor + extraction + write floor {floor * 1e3:.1f} ms "
              f"(ratio {med['one-shot wall'] / floor:.2f}); VTK script {ms('vtk one-shot wall')} (VTK / isohull {ratio('vtk one-shot wall', 'one-shot wall')})")
    for name in ("sphere", "gyroid"):
        print(f"--expr {name} 256^3, 2 threads: {ms(f'expr {name} 2 threads')}")
    print(f"gyroid mesh: {int(med['gyroid simplices']):,} triangles")
    for ext in (".ply", ".off", ".vtu"):
        print(f"write {ext} ({med[f'size {ext} MB']:.0f} MB): {ms(f'write {ext}')}, one write {ms(f'write {ext} floor')} "
              f"(ratio {ratio(f'write {ext}', f'write {ext} floor')})")


if __name__ == "__main__":
    main()
