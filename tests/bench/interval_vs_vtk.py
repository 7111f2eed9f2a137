#!/usr/bin/python3
"""interval_vs_vtk.py [--isohull build/isohull] [--sizes 32,64,128] [--repeat 3] [--threads 1]

The interval volume .05 <= f <= .07 of f = (x-.5)^2 + (y-.5)^2 + (z-.5)^2 on N^3 points over
[0, 1]^3 (a spherical shell inside the cube; exact volume 4 pi/3 (r_b^3 - r_a^3), r = sqrt(level))
by isohull and by what VTK users run, side by side:
- isohull: the CLI, `interval --range .05:.07 --backend cpu --stats --validate`; its "seconds"
  (the construction alone), its --stats volume (the sum of signed volumes) and
  "negative_volume" (inverted tetrahedra).
- vtkClipDataSet twice (at .05, then at .07 inside out) and vtkTableBasedClipDataSet twice, on a
  vtkImageData of the same field in float32; the time is the two filters' Update alone. Their
  cells are cut into tetrahedra (vtkDataSetTriangleFilter, untimed) for the tetrahedra, the
  inverted ones and the volume (the sum of |volume|: vtkClipDataSet's output has tetrahedra of
  negative volume, so vtkIntegrateAttributes' signed sum is wrong for it).
Each time is the best of --repeat runs. Needs Debian's python3-vtk9 and numpy: run it with
/usr/bin/python3.
"""
import argparse, json, math, subprocess, time
import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

ALPHA, BETA = 0.05, 0.07
EXACT = 4 * math.pi / 3 * (BETA ** 1.5 - ALPHA ** 1.5)
EXPR = "(x-.5)^2+(y-.5)^2+(z-.5)^2"


def image(n):
    c = np.linspace(0.0, 1.0, n)
    z, y, x = np.meshgrid(c, c, c, indexing="ij")  # x fastest in memory, as VTK's point order
    f = ((x - .5) ** 2 + (y - .5) ** 2 + (z - .5) ** 2).astype(np.float32)
    img = vtk.vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetSpacing(1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1))
    img.SetOrigin(0, 0, 0)
    a = numpy_to_vtk(f.ravel(), deep=1)
    a.SetName("f")
    img.GetPointData().SetScalars(a)
    return img


def volume(grid):
    """The grid's cells cut into tetrahedra: their count, those of negative volume
    (vtkClipDataSet's second clip turns some over: vtkIntegrateAttributes' signed sum is then
    wrong) and the sum of |volume|."""
    tf = vtk.vtkDataSetTriangleFilter()
    tf.SetInputData(grid)
    q = vtk.vtkMeshQuality()
    q.SetInputConnection(tf.GetOutputPort())
    q.SetTetQualityMeasureToVolume()
    q.Update()
    v = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality"))
    return len(v), int((v < 0).sum()), float(np.abs(v).sum())


def clip_twice(img, make):
    lo = make()
    lo.SetInputData(img)
    lo.SetValue(ALPHA)  # keeps f >= alpha
    hi = make()
    hi.SetInputConnection(lo.GetOutputPort())
    hi.SetValue(BETA)
    hi.InsideOutOn()  # keeps f <= beta
    t = time.perf_counter()
    hi.Update()
    return time.perf_counter() - t, hi.GetOutput()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--isohull", default="build/isohull")
    p.add_argument("--sizes", default="32,64,128")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--threads", type=int, default=1)
    a = p.parse_args()
    print(f"exact volume {EXACT:.9f}; isohull --threads {a.threads}, VTK {vtk.vtkVersion.GetVTKVersion()}, best of {a.repeat}")
    print(f"{'N':>4} {'method':<30} {'cells':>9} {'tetrahedra':>10} {'inverted':>9} {'volume':>12} {'rel. error':>11} {'seconds':>9}")
    for n in map(int, a.sizes.split(",")):
        best = None
        for _ in range(a.repeat):
            out = subprocess.run([a.isohull, "interval", "--expr", EXPR, "--dims", f"{n},{n},{n}", "--bounds", "0:1,0:1,0:1",
                                  "--range", f"{ALPHA}:{BETA}", "--backend", "cpu", "--threads", str(a.threads), "--stats", "--validate", "--quiet"],
                                 check=True, capture_output=True, text=True).stdout
            s = json.loads(out)
            if best is None or s["seconds"] < best["seconds"]:
                best = s
        rows = [("isohull interval", best["simplices"], best["simplices"], best["negative_volume"], best["volume"], best["seconds"])]
        img = image(n)
        for name, make in (("vtkClipDataSet x2", vtk.vtkClipDataSet), ("vtkTableBasedClipDataSet x2", vtk.vtkTableBasedClipDataSet)):
            times, grid = [], None
            for _ in range(a.repeat):
                t, grid = clip_twice(img, make)
                times.append(t)
            rows.append((name, grid.GetNumberOfCells(), *volume(grid), min(times)))
        for name, cells, tets, inverted, vol, sec in rows:
            print(f"{n:>4} {name:<30} {cells:>9} {tets:>10} {inverted:>9} {vol:>12.9f} {(vol - EXACT) / EXACT:>+11.2e} {sec:>9.4f}")


if __name__ == "__main__":
    main()
