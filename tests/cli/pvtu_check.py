"""pvtu_check.py PVTU ONE.vtu [DIM]: VTK's own reader (python3-vtk9) reads the .pvtu's pieces,
and their simplices, each as the set of its vertices' coordinates (all DIM of them: the fourth
and on from the coordinateN point data), are exactly the single process's .vtu's, each once:
the seams' vertices are in both pieces and no simplex is lost or doubled."""
import sys
from collections import Counter

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def simplices(reader_class, path, dim):
    reader = reader_class()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData())[:, :min(dim, 3)]
    extra = [vtk_to_numpy(grid.GetPointData().GetArray("coordinate%d" % j)) for j in range(3, dim)]
    coords = [tuple(float(c) for c in p) + tuple(float(e[i]) for e in extra) for i, p in enumerate(points)]
    cells = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    return Counter(frozenset(coords[v] for v in cells[offsets[k]:offsets[k + 1]]) for k in range(len(offsets) - 1)), grid


pieces, grid = simplices(vtk.vtkXMLPUnstructuredGridReader, sys.argv[1], int(sys.argv[3]) if len(sys.argv) > 3 else 3)
one, _ = simplices(vtk.vtkXMLUnstructuredGridReader, sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 3)
assert sum(one.values()) > 0 and max(one.values()) == 1, "the single process's mesh repeats a simplex"
assert pieces == one, "the pieces' simplices are not the single process's: %d missing, %d extra" % (
    sum((one - pieces).values()), sum((pieces - one).values()))
print("pvtu: %d simplices in %d points, the single process's" % (sum(pieces.values()), grid.GetNumberOfPoints()))
