"""isohull: isosurfaces of numpy arrays in any dimension (1 to 6), from canonical convex-hull
tables (Bhaniramka, Wenger and Crawfis), on the CPU or with Vulkan compute.

Axis convention. numpy's last axis, the fastest in C order, is isohull's axis 0 (x): a
volume of shape (nz, ny, nx) is an isohull grid of nx * ny * nz vertices. `spacing` and `origin`
are given in numpy axis order (like `volume.shape`), but the columns of the vertices that
`extract` returns are in isohull axis order: column 0 is x (numpy's last axis), column d-1 is
numpy's axis 0. `vertices[:, ::-1]` gives numpy order (a view; reversing the columns of both
vertices and simplices keeps the orientation). `marching_cubes` follows scikit-image instead
(numpy order).

    vertices, simplices = isohull.extract(volume, level)
    verts, faces, normals, values = isohull.marching_cubes(volume, level)  # skimage's API
"""

import atexit as _atexit
import operator as _operator

import numpy as _np

from . import _isohull

__all__ = ["extract", "extract_each", "interval_volume", "slice_time", "marching_cubes", "table", "validate", "read_volume", "backend_in_use", "vulkan_built", "Table"]

Table = _isohull.Table

# Pooled extractors hold Vulkan devices: release them while the loader is still loaded.
_atexit.register(_isohull._clear_pool)


def _axis_values(values, ndim, name):
    if values is None:
        return None
    values = [float(v) for v in values]
    if len(values) != ndim:
        raise ValueError(f"{name} has {len(values)} values for a {ndim}-dimensional volume")
    return values


def _coordinates_of(coordinates, ndim):
    if coordinates is None:
        return None
    if len(coordinates) != ndim:
        raise ValueError(f"coordinates: {len(coordinates)} entries for {ndim} axes")
    return [None if c is None else [float(x) for x in _np.asarray(c, dtype=_np.float64).ravel()] for c in coordinates]


def _volume_arguments(volume, spacing, origin, coordinates):
    """The volume as an array and its axes' arguments checked against its dimensions, as the
    compiled functions take them: (volume, spacing, origin, coordinates)."""
    volume = volume if isinstance(volume, _np.ndarray) else _np.asarray(volume)
    return (volume, _axis_values(spacing, volume.ndim, "spacing"), _axis_values(origin, volume.ndim, "origin"),
            _coordinates_of(coordinates, volume.ndim))


def _threads(threads):
    return None if threads is None else _operator.index(threads)


def extract(volume, level, spacing=None, origin=None, backend="auto", threads=None, *, pure_hull=False, return_edges=False, coordinates=None):
    """The isosurface {volume == level} of a 1- to 6-dimensional array, as a simplicial mesh.

    volume: a numpy array of dtype uint8, int8, uint16, int16, uint32, int32, float32 or
        float64 in native byte order, any layout (C, Fortran, slices with any strides, negative
        and zero strides included): it is read in place, never copied. Strides that are not a
        multiple of the item size, unaligned data, other dtypes and non-native byte order raise
        ValueError (pass np.array(volume) or volume.astype(...)). Lists and other array-likes go
        through np.asarray.
    level: the isovalue; a grid vertex is inside (positive) when float64(value) >= level, NaN
        values are missing (no cell with a NaN corner produces anything). A sequence of
        isovalues gives a list of meshes, one each and each that level's alone (on Vulkan the
        volume is uploaded once for all of them).
    spacing, origin: per axis in numpy axis order (as volume.shape); default 1 and 0. A vertex at
        numpy index (i_0, ..., i_{d-1}) lies at origin[k] + spacing[k] * i_k on numpy axis k.
    coordinates: a rectilinear grid: per numpy axis None or that axis's vertex coordinates
        (volume.shape[k] values, strictly increasing or decreasing, uneven allowed), which
        replace origin and spacing on that axis (ValueError when they do not fit).
    backend: "auto" (Vulkan on a hardware GPU when this build has it, else the CPU), "cpu" or
        "vulkan" (RuntimeError when there is none). Every backend gives the same bytes.
    threads: CPU threads; None for every hardware thread. The output does not depend on it.
    pure_hull: the tables without the cube's opposite-corner exception.
    return_edges: also return each vertex's grid edge (what `validate` needs).

    Returns (vertices, simplices[, edges]):
      vertices: (V, d) float32, columns in ISOHULL AXIS ORDER: column j is numpy axis d-1-j
        (x, the last numpy axis, first).
      simplices: (S, d) uint64 vertex indices, oriented so that in these coordinates the
        normal points towards lower values (3D: (p1 - p0) x (p2 - p0) points to the side
        where volume < level).
      edges: (V,) uint64, vertex v on the grid edge lower_vertex * d + axis, with lower_vertex
        the isohull linear index (axis 0 fastest) and axis an isohull axis.
    The arrays own the library's output buffers (no copy): their .base is one capsule. The
    GIL is released while extracting.
    """
    volume, spacing, origin, coordinates = _volume_arguments(volume, spacing, origin, coordinates)
    one = _np.ndim(level) == 0
    levels = [float(level)] if one else [float(x) for x in level]
    meshes = _isohull._extract(volume, levels, spacing, origin, backend, _threads(threads), bool(pure_hull), bool(return_edges), coordinates)
    return meshes[0] if one else meshes


def extract_each(volumes, level, spacing=None, origin=None, backend="auto", threads=None, *, pure_hull=False, return_edges=False, coordinates=None):
    """The isosurfaces of a sequence of volumes (the steps of a simulation, a list of scans),
    one after the other, as a generator: for each volume what extract(volume, level, ...) returns
    for it, the same bytes. Every argument but volumes is extract's, the same for every volume;
    the volumes may differ in shape and dtype.

    On Vulkan the volumes are pipelined: the upload of volume k + 1 runs on a thread of its own
    while volume k is extracted, so the iterable is read one volume ahead of the mesh yielded.
    Each volume must then be an array of its own that stays unchanged until its mesh is
    yielded (an iterable that refills one buffer would overwrite volume k with volume k + 1
    before volume k is extracted: give it a copy, or use the CPU backend, which reads no volume
    ahead). Closing the generator early (break, or dropping it) waits for an upload still
    reading the next volume. Errors come as extract's, in the volume's turn: the meshes before
    it have been yielded.
    """
    one = _np.ndim(level) == 0
    levels = [float(level)] if one else [float(x) for x in level]
    spacing = None if spacing is None else list(spacing)
    origin = None if origin is None else list(origin)

    pipeline = _isohull._Pipeline(backend, _threads(threads), bool(pure_hull), bool(return_edges))
    ahead = pipeline.uploads_ahead
    items = iter(volumes)
    end = object()

    def look_ahead():  # the next volume's arguments, its upload started; or what went wrong, raised in its turn
        try:
            item = next(items, end)
            if item is end:
                return end
            following = _volume_arguments(item, spacing, origin, coordinates)
            if ahead:
                pipeline.prefetch(*following)
            return following
        except Exception as error:
            return error

    try:
        following = look_ahead()
        while following is not end:
            current = following
            if isinstance(current, Exception):
                raise current
            following = look_ahead() if ahead else None
            meshes = pipeline.extract(current[0], levels, *current[1:])
            yield meshes[0] if one else meshes
            if not ahead:
                following = look_ahead()
    finally:
        pipeline.close()


def interval_volume(volume, levels, spacing=None, origin=None, backend="auto", threads=None, *, hull_below=False, validate=False, coordinates=None):
    """The interval volume {levels[0] <= volume <= levels[-1]} of a 1- to 5-dimensional array,
    cut into the bands between consecutive levels, as one conforming mesh of full-dimensional
    simplices (triangles for a 2D array, tetrahedra for 3D, 4-simplices for 4D): the paper's
    Section 5.2, `isohull interval`. It is the isosurface of a (d+1)-dimensional field that runs
    from volume - levels[k] at layer k, projected back by dropping the added axis, so the mesh
    on its first and last levels is exactly extract's surface at those levels (pure_hull).

    volume, spacing, origin, coordinates, backend, threads: as for extract.
    levels: two or more finite, strictly increasing levels (ValueError otherwise); n levels give
        n - 1 bands. A level outside the data's range is not an error: the mesh is then the
        part of the region the data reaches (empty when it reaches none).
    hull_below: label the other side, as the paper's implementation does (its counts for the
        Section 5.2 example come from this side); the same vertices, another triangulation.
    validate: also return the library's checks of the mesh as a dict: validate's keys for the
        lifted surface (simplicial_complex, pseudo_manifold, vertex_links, checked up to 4D
        arrays, oriented, euler_characteristic, ...), with ok and problem (the first failure in
        words) the solid's, and volume (the sum of the simplices' volumes), negative_volume (a
        failure: a fold of the projection, which rough fields can give), zero_volume (grid
        values equal to a level), first_level_ridges, last_level_ridges, other_boundary_ridges
        (boundary on the grid's boundary or the missing data's).

    Returns (vertices, simplices, band[, report]):
      vertices: (V, d) float32, columns in ISOHULL AXIS ORDER as extract's.
      simplices: (S, d + 1) uint64 vertex indices, positively oriented in these coordinates
        (det[v1 - v0, ..., vd - v0] > 0; zero only where a grid value equals a level).
      band: (S,) int32, simplex s lies between levels[band[s]] and levels[band[s] + 1].
    The GIL is released while extracting and validating.
    """
    volume, spacing, origin, coordinates = _volume_arguments(volume, spacing, origin, coordinates)
    levels = [float(x) for x in levels]
    return _isohull._interval_volume(volume, levels, spacing, origin, backend, _threads(threads), bool(hull_below), bool(validate), coordinates)


def slice_time(volume, level, t, spacing=None, origin=None, backend="auto", threads=None, *, pure_hull=False, return_edges=False, coordinates=None):
    """The isosurface of a field over time at time t, between stored steps too: the paper's
    Section 5.1, `isohull extract --at-t`. The FIRST numpy axis of volume is time; the
    d-dimensional isosurface of the whole array is extracted once and sliced at each time.

    volume, level, spacing, origin, coordinates, backend, threads, pure_hull: as for extract
        (times are in the units of numpy axis 0's origin and spacing, or its coordinates).
    t: a time, or a sequence of times, within the volume's (a time within float rounding of a
        stored step is that step: its slice is then exactly that step's own pure_hull surface).
    Returns for one time (vertices, simplices[, edges]) of the (d-1)-dimensional slice, columns
    in isohull axis order without time (x, the last numpy axis, first), normals towards lower
    values; edges name faces of the grid without its time axis (what validate needs, with
    shape volume.shape[1:]). For a sequence of times, a list of those. ValueError for a time
    outside the volume's or fewer than 2 axes. The GIL is released while extracting and slicing.
    """
    volume, spacing, origin, coordinates = _volume_arguments(volume, spacing, origin, coordinates)
    one = _np.ndim(t) == 0
    times = [float(t)] if one else [float(x) for x in t]
    slices = _isohull._slice_time(volume, float(level), times, spacing, origin,
                                  backend, _threads(threads), bool(pure_hull), bool(return_edges), coordinates)
    return slices[0] if one else slices


def marching_cubes(volume, level=None, *, spacing=(1.0, 1.0, 1.0), gradient_direction="descent", step_size=1, allow_degenerate=True,
                   method="lewiner", mask=None, backend="cpu", threads=None):
    """A drop-in for skimage.measure.marching_cubes (scikit-image 0.19): the same arguments,
    checks, errors and return value, with isohull's extraction underneath.

    Returns (verts, faces, normals, values), as skimage:
      verts: (V, 3), numpy index order (M, N, P) scaled by spacing; float32 for unit spacing,
        float64 otherwise (skimage multiplies by a float64 array).
      faces: (F, 3) int32. With 'descent', (v1 - v0) x (v2 - v0) in verts' coordinates points
        towards higher values; 'ascent' turns every face over.
      normals: (V, 3) float32 unit vectors towards lower values (whatever gradient_direction),
        the negated gradient in index space: like skimage, spacing is not applied to them.
      values: (V,) float32, skimage's "maximum value of the data in the local region": the
        largest corner-value range (max - min) of the cells around each vertex.
    The vertices are skimage's: one on each grid edge that crosses the level (value > level on
    one end, as skimage labels), linearly interpolated. The triangles differ (isohull's tables
    resolve the ambiguous cubes their own way, and skimage's Lewiner cases add a vertex inside
    some cubes); both are closed, consistently oriented manifolds.
    The volume is read in place in its own dtype (any that extract takes); skimage converts it
    to float32 first, so float64 and large integer volumes can differ from skimage's in the
    last bits of the positions and values.
    Not supported, a ValueError: step_size other than 1, mask, allow_degenerate=False.
    method ('lewiner' or 'lorensen') is accepted and has no effect.
    Extra: backend and threads as in isohull.extract (default: the CPU, all threads).
    """
    if not isinstance(volume, _np.ndarray) or volume.ndim != 3:
        raise ValueError("Input volume should be a 3D numpy array.")
    if min(volume.shape) < 2:
        raise ValueError("Input array must be at least 2x2x2.")
    if method not in ("lewiner", "lorensen"):
        raise ValueError("method should be one of 'lewiner', 'lorensen' or '_lorensen'.")
    if step_size != 1 or mask is not None or not allow_degenerate:
        raise ValueError("isohull.marching_cubes supports step_size=1, mask=None and allow_degenerate=True only")
    if gradient_direction not in ("descent", "ascent"):
        raise ValueError("Incorrect input %s in `gradient_direction`, see docstring." % (gradient_direction,))
    if len(spacing) != 3:
        raise ValueError("`spacing` must consist of three floats.")
    if level is None:
        level = 0.5 * (float(volume.min()) + float(volume.max()))
    level = float(level)
    positions, faces, normals, values = _isohull._marching_cubes(volume, level, gradient_direction == "ascent", backend, _threads(threads))
    # A surface means min <= level < max: the range check, a pass over the volume, only
    # tells the two errors apart.
    if not len(positions):
        if level < volume.min() or level > volume.max():
            raise ValueError("Surface level must be within volume data range.")
        raise RuntimeError("No surface found at the given iso value.")
    verts = positions[:, ::-1]
    if not _np.array_equal(spacing, (1, 1, 1)):
        verts = verts * _np.r_[spacing]
    return verts, faces, normals[:, ::-1], values[:, 0]


def table(polytope, dim, *, pure_hull=False, full=None, threads=None, vertices=None):
    """The isosurface table of a convex polytope, as `isohull table` makes it.

    polytope: "cube" ([0,2]^dim), "simplex", "pyramid", "prism", or "custom" with `vertices`, an
        (n, dim) integer array of the polytope's vertices.
    full: tabulate every labeling now (True), or compute entries on demand (False); None: full up
        to 16 vertices (cube 4). Full tables hold at most 2^20 entries.
    Returns a Table: .polytope, .dim, .pure_hull, .full, .num_entries (2^vertices, an int),
    .vertices (n, dim) int64 coordinates, .edges (E, 2) uint32 vertex pairs; .entry(L) for
    labeling L (an int, bit v set: vertex v positive) gives that patch's simplices as an (k, dim)
    uint32 array of edge indices, oriented towards the negative vertices; full tables also have
    .offsets (entries + 1,) and .simplices (all entries' simplices, stored width), entry L being
    simplices[offsets[L]:offsets[L + 1]] (views of the table, no copy).
    """
    if vertices is not None:
        vertices = _np.asarray(vertices)
    return _isohull._table(polytope, _operator.index(dim), bool(pure_hull), full if full is None else bool(full), _threads(threads), vertices)


def validate(vertices, simplices, edges, shape, missing=None):
    """The library's checks of an extracted mesh (the paper's theorems), as a dict: ok,
    simplicial_complex, pseudo_manifold, vertex_links (checked up to 4D), boundary_on_grid_boundary,
    oriented, in_complete_cells (with missing), boundary_ridges, euler_characteristic, problem (the
    first failure in words, '' if ok).

    vertices, simplices, edges: what extract(..., return_edges=True) returns; shape: the volume's
    numpy shape; missing: for a volume with NaN, np.isnan(volume), so that the surface may end
    (and pinch) where the missing values begin.
    """
    shape = [int(n) for n in shape]
    if missing is not None:
        missing = _np.asarray(missing, dtype=bool)
    return _isohull._validate(vertices, simplices, edges, shape, missing)


def read_volume(path, shape=None, dtype=None, variable=None, return_coordinates=False):
    """A volume file as (array, spacing, origin), spacing and origin in numpy axis order; with
    return_coordinates=True also a tuple of each axis's coordinates in numpy order (a float64
    array where the file gives them, may be uneven or decreasing; else None).

    .nrrd/.nhdr, .npy (C or Fortran order, kept as stored), NetCDF (.nc, .nc4, .cdf, .netcdf:
    `variable` names the one to read, needed when the file has several; its dimensions in file
    order are the array's axes; _FillValue and missing_value become NaN, scale_factor and
    add_offset are applied, which makes the array float32 or float64), or raw samples (any
    other extension: give the numpy shape and dtype; x, the last numpy axis, fastest). A NetCDF
    axis whose coordinates increase evenly gets them as its origin and spacing; the others
    spacing 1 (origin: the first coordinate if they increase, else 0). The array is the
    reader's buffer (no copy): raw samples in native byte order are a read-only mapping of
    the file, like np.load(path, mmap_mode="r") (take .copy() to modify them); byte-swapped,
    gzip-encoded or NetCDF data is decoded into a writable array. Should a mapped file shrink
    while it is in use, its lost samples read as zeros and extract() and marching_cubes() raise
    OSError. Errors reading or parsing the file raise OSError with the reader's one-line message
    naming the file.
    """
    if dtype is not None:
        dtype = _np.dtype(dtype)
    return _isohull._read_volume(str(path), None if shape is None else [int(n) for n in shape], dtype,
                                 "" if variable is None else str(variable), bool(return_coordinates))


def backend_in_use(backend="auto", threads=None):
    """(backend, device): what extract(..., backend=backend) runs on, "cpu" or "vulkan", and the
    Vulkan device's name ('' on the CPU)."""
    return _isohull._backend_in_use(backend, _threads(threads))


def vulkan_built():
    """Whether this build has the Vulkan backend."""
    return _isohull._vulkan_built()
