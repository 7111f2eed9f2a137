import sys
import threading
import time
import tracemalloc

import numpy as np
import pytest

import isohull
from conftest import checked_extract, grid, sphere

DTYPES = ["u1", "i1", "u2", "i2", "u4", "i4", "f4", "f8"]


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_columns_are_isohull_axes_and_normals_face_lower_values(axis):
    shape, spacing, origin = (5, 6, 7), (1.0, 2.0, 3.0), (10.0, 20.0, 30.0)
    volume = np.broadcast_to(np.arange(shape[axis], dtype=np.float32).reshape([-1 if k == axis else 1 for k in range(3)]), shape).copy()
    vertices, simplices, report = checked_extract(volume, 2.5, spacing=spacing, origin=origin)
    column = 2 - axis  # numpy axis k is column d-1-k
    assert len(vertices) > 0 and report["boundary_ridges"] > 0
    np.testing.assert_allclose(vertices[:, column], origin[axis] + spacing[axis] * 2.5, rtol=1e-6)
    for other in set(range(3)) - {column}:
        assert np.ptp(vertices[:, other]) > 0
    p = vertices[simplices.astype(np.int64)]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert np.all(normal[:, column] < 0), "triangles must face the lower values (smaller index on this axis)"


@pytest.mark.parametrize("shape", [(30,), (16, 17), (12, 13, 14), (8, 9, 8, 7), (6, 6, 7, 6, 6), (5, 5, 5, 5, 5, 5)])
def test_spheres_in_every_dimension_are_closed_spheres(shape):
    d = len(shape)
    vertices, simplices, report = checked_extract(sphere(shape), 0.5)
    assert vertices.shape[1] == d and simplices.shape[1] == d and len(simplices) > 0
    assert report["boundary_ridges"] == 0
    assert report["euler_characteristic"] == 1 + (-1) ** (d - 1)
    # Columns are isohull axes: scale back with the reversed numpy spacing.
    step = np.array([2.0 / (n - 1) for n in shape[::-1]])
    radius = np.linalg.norm(vertices * step - 1.0, axis=1)
    assert np.all(np.abs(radius - np.sqrt(0.5)) < step.max())


@pytest.mark.parametrize("dtype", DTYPES)
def test_every_dtype_gives_the_mesh_of_its_float64_values(dtype):
    volume = np.round(40 * sphere((11, 12, 13))).astype(dtype)
    vertices, simplices, _ = checked_extract(volume, 20.5)
    ref_vertices, ref_simplices, _ = checked_extract(volume.astype(np.float64), 20.5)
    assert len(simplices) > 0
    np.testing.assert_array_equal(vertices, ref_vertices)
    np.testing.assert_array_equal(simplices, ref_simplices)


@pytest.mark.parametrize("dtype", ["i8", "u8", "f2", "c8", "?", ">f4" if sys.byteorder == "little" else "<f4"])
def test_unsupported_dtypes_and_byte_orders_are_value_errors(dtype):
    with pytest.raises(ValueError, match="dtype"):
        isohull.extract(np.zeros((3, 3), dtype=dtype), 0.5)


def views(volume):
    """Non-contiguous views of a volume: Fortran order, steps, negative and zero strides, a transpose."""
    yield "fortran", np.asfortranarray(volume)
    yield "steps", volume[::2, 1::3, ::2]
    yield "reversed", volume[::-1, :, ::-1]
    yield "transposed", volume.transpose(2, 0, 1)
    yield "zero stride", np.broadcast_to(volume[:, 10:11, :], volume.shape)


@pytest.mark.parametrize("name", ["fortran", "steps", "reversed", "transposed", "zero stride"])
def test_views_give_the_mesh_of_their_contiguous_copy(name):
    volume = dict(views(sphere((21, 22, 23)).astype(np.float32) + 0.01 * np.arange(23, dtype=np.float32)))[name]
    assert not volume.flags.c_contiguous
    vertices, simplices, _ = checked_extract(volume, 0.5, spacing=(0.5, 1.0, 2.0))
    copy_vertices, copy_simplices, _ = checked_extract(np.ascontiguousarray(volume), 0.5, spacing=(0.5, 1.0, 2.0))
    assert len(simplices) > 0
    np.testing.assert_array_equal(vertices, copy_vertices)
    np.testing.assert_array_equal(simplices, copy_simplices)


def test_strides_that_are_not_whole_items_and_unaligned_data_are_value_errors():
    packed = np.zeros((4, 5), dtype=np.dtype([("tag", "u1"), ("value", "f4")]))["value"]  # 5-byte strides
    with pytest.raises(ValueError, match="not a multiple of the item size"):
        isohull.extract(packed, 0.5)
    unaligned = np.frombuffer(bytes(4 * 20 + 1), dtype=np.float32, offset=1).reshape(4, 5)
    with pytest.raises(ValueError, match="not aligned"):
        isohull.extract(unaligned, 0.5)


def test_input_is_not_copied_and_output_owns_the_library_buffers():
    volume = sphere((96, 96, 96)).astype(np.float32)[:, ::-1, :]  # a view: a copy would show
    tracemalloc.start()
    vertices, simplices = isohull.extract(volume, 0.5, threads=1)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    # numpy's allocations are traced: no copy of the input, none of the output arrays.
    assert peak < min(volume.nbytes, vertices.nbytes + simplices.nbytes) / 20
    assert type(vertices.base).__name__ == "PyCapsule" and vertices.base is simplices.base
    assert not vertices.flags.owndata and not simplices.flags.owndata
    assert vertices.flags.c_contiguous and simplices.flags.c_contiguous
    assert vertices.dtype == np.float32 and simplices.dtype == np.uint64
    del simplices
    assert float(vertices.sum()) > 0  # the capsule lives as long as either array


def test_the_gil_is_released_while_extracting():
    k = 8 * np.pi
    x, y, z = grid((200, 200, 200))
    volume = (np.sin(k * x) * np.cos(k * y) + np.sin(k * y) * np.cos(k * z) + np.sin(k * z) * np.cos(k * x)).astype(np.float32)

    def longest_stall():
        """The main thread's longest pause while a worker extracts, and the extraction's own time."""
        took = []

        def work():
            start = time.perf_counter()
            isohull.extract(volume, 0.0, threads=1)
            took.append(time.perf_counter() - start)

        worker = threading.Thread(target=work)
        gaps, last = [0.0], time.perf_counter()
        worker.start()
        while worker.is_alive():
            now = time.perf_counter()
            gaps.append(now - last)
            last = now
        worker.join()
        return max(gaps), took[0]

    # A held GIL stalls the main thread for the whole extraction, every time. A released one can
    # still stall it when the shared machine deschedules this process (ctest runs tests side by
    # side), so one attempt in several that runs freely is the evidence.
    attempts = []
    while len(attempts) < 5:
        stall, took = longest_stall()
        assert took > 0.02, "the field is too small to tell"
        if stall < took / 2:
            return
        attempts.append(f"{stall:.3f} s of {took:.3f} s")
    pytest.fail(f"the main thread stopped for most of each extraction: {attempts}")


def test_threads_and_backends_give_the_same_bytes():
    volume = sphere((30, 31, 32)).astype(np.float32)
    ref_vertices, ref_simplices, _ = checked_extract(volume, 0.5, backend="cpu", threads=1)
    for kwargs in ({"threads": 2}, {"threads": None}, {"backend": "auto"}):
        vertices, simplices, _ = checked_extract(volume, 0.5, **kwargs)
        np.testing.assert_array_equal(vertices, ref_vertices)
        np.testing.assert_array_equal(simplices, ref_simplices)
    results = [None] * 4
    def run(i):
        results[i] = isohull.extract(volume, 0.5, threads=1)
    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(results))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for vertices, simplices in results:
        np.testing.assert_array_equal(vertices, ref_vertices)
        np.testing.assert_array_equal(simplices, ref_simplices)


def test_vulkan_backend_gives_the_cpu_bytes_or_a_runtime_error():
    volume = sphere((20, 21, 22)).astype(np.float32)
    if not isohull.vulkan_built():
        with pytest.raises(RuntimeError, match="without it"):
            isohull.extract(volume, 0.5, backend="vulkan")
        return
    try:
        backend, device = isohull.backend_in_use("vulkan")
    except RuntimeError as e:
        assert str(e).startswith("Vulkan backend:")
        pytest.skip(f"no Vulkan device: {e}")
    assert backend == "vulkan" and device
    vertices, simplices, _ = checked_extract(volume, 0.5, backend="vulkan")
    ref_vertices, ref_simplices = isohull.extract(volume, 0.5, backend="cpu")
    np.testing.assert_array_equal(vertices, ref_vertices)
    np.testing.assert_array_equal(simplices, ref_simplices)


def test_a_sequence_of_levels_gives_each_levels_own_mesh():
    volume = sphere((20, 21, 22)).astype(np.float32)
    volume[3:6, 4:9, 5:7] = np.nan
    levels = [0.3, 0.5, 0.3, 9.0]  # a repeat, and a level above every value
    backends = ["cpu"] + (["vulkan"] if isohull.vulkan_built() else [])
    for backend in backends:
        meshes = isohull.extract(volume, np.array(levels), backend=backend, return_edges=True)
        assert isinstance(meshes, list) and len(meshes) == len(levels)
        for level, (vertices, simplices, edges) in zip(levels, meshes):
            ref_vertices, ref_simplices, _ = checked_extract(volume, level, backend="cpu")
            np.testing.assert_array_equal(vertices, ref_vertices)
            np.testing.assert_array_equal(simplices, ref_simplices)
        assert len(meshes[3][1]) == 0 and len(meshes[1][1]) > len(meshes[0][1]) > 0
    assert isohull.extract(volume, []) == []
    with pytest.raises(ValueError):
        isohull.extract(volume, [0.5, "x"])


BACKENDS = ["cpu"] + (["vulkan"] if isohull.vulkan_built() else [])


def a_list_of_volumes():
    """Volumes of different shapes, dtypes and layouts, one repeated, as a simulation's steps might come."""
    steps = [(sphere((18, 19, 20)) + 0.05 * k * grid((18, 19, 20))[0]).astype(np.float32) for k in range(3)]
    four = sphere((7, 8, 9, 6))
    ints = np.round(sphere((12, 13, 14)) - 0.5).astype(np.int16)  # -1, 0, 1 and 2: a surface at 0.5
    return [steps[0], steps[1], steps[1][::-1, :, ::-1], four, ints, steps[2], steps[0]]


@pytest.mark.parametrize("backend", BACKENDS)
def test_extract_each_yields_each_volumes_extract(backend):
    volumes = a_list_of_volumes()
    got = list(isohull.extract_each(volumes, 0.5, backend=backend, return_edges=True))
    assert len(got) == len(volumes)
    for volume, (vertices, simplices, edges) in zip(volumes, got):
        ref_vertices, ref_simplices, _ = checked_extract(volume, 0.5, backend="cpu")
        assert len(simplices) > 0
        np.testing.assert_array_equal(vertices, ref_vertices)
        np.testing.assert_array_equal(simplices, ref_simplices)
        np.testing.assert_array_equal(edges, isohull.extract(volume, 0.5, backend="cpu", return_edges=True)[2])
    # A sequence of levels gives extract's list for each volume.
    for volume, meshes in zip(volumes, isohull.extract_each(iter(volumes), [0.3, 50.0], backend=backend)):
        assert isinstance(meshes, list) and len(meshes) == 2
        for level, (vertices, simplices) in zip([0.3, 50.0], meshes):
            ref_vertices, ref_simplices = isohull.extract(volume, level, backend="cpu")
            np.testing.assert_array_equal(vertices, ref_vertices)
            np.testing.assert_array_equal(simplices, ref_simplices)
    assert list(isohull.extract_each([], 0.5, backend=backend)) == []


@pytest.mark.skipif(not isohull.vulkan_built(), reason="no Vulkan backend in this build")
def test_extract_each_uploads_ahead_and_lets_the_volumes_go():
    volume = sphere((20, 21, 22)).astype(np.float32)
    pipeline = isohull._isohull._Pipeline("vulkan", None, False, False)
    before = sys.getrefcount(volume)
    assert pipeline.prefetch(volume, None, None, None)  # one slab: its upload starts now
    assert sys.getrefcount(volume) == before + 1  # held until its extraction
    (vertices, simplices), = pipeline.extract(volume, [0.5], None, None, None)
    assert sys.getrefcount(volume) == before
    np.testing.assert_array_equal(simplices, isohull.extract(volume, 0.5, backend="cpu")[1])
    assert pipeline.prefetch(volume, None, None, None)
    pipeline.close()  # an upload never extracted: waited for, then the volume let go
    assert sys.getrefcount(volume) == before
    # A generator left after its first mesh closes its pipeline the same way.
    following = sphere((20, 21, 22)).astype(np.float32) * 2
    held = sys.getrefcount(following)
    meshes = isohull.extract_each([volume, following], 0.5, backend="vulkan")
    next(meshes)
    meshes.close()
    assert sys.getrefcount(following) == held


def test_extract_each_on_the_cpu_reads_no_volume_ahead():
    shape = (20, 21, 22)
    buffer = np.empty(shape, np.float32)

    def refilled():  # one buffer, overwritten for each step: a reader's usual loop
        for k in range(4):
            buffer[...] = sphere(shape) * (1 + 0.2 * k)
            yield buffer

    counts = [len(s) for _, s in isohull.extract_each(refilled(), 0.5, backend="cpu")]
    expected = [len(isohull.extract((sphere(shape) * (1 + 0.2 * k)).astype(np.float32), 0.5)[1]) for k in range(4)]
    assert counts == expected and len(set(counts)) == 4


@pytest.mark.parametrize("backend", BACKENDS)
def test_extract_each_tells_a_shrunk_file_in_its_own_turn(backend, tmp_path):
    volume = sphere((40, 41, 42)).astype(np.float32)
    for name in ("a.npy", "b.npy"):
        np.save(tmp_path / name, volume)
    a = isohull.read_volume(str(tmp_path / "a.npy"))[0]
    b = isohull.read_volume(str(tmp_path / "b.npy"))[0]
    with open(tmp_path / "b.npy", "r+b") as f:
        f.truncate(4096)  # b's upload, under way while a is extracted, finds its pages gone
    meshes = isohull.extract_each([a, b], 0.5, backend=backend)
    np.testing.assert_array_equal(next(meshes)[1], isohull.extract(volume, 0.5)[1])
    with pytest.raises(OSError, match="shrank while it was read"):
        next(meshes)


@pytest.mark.parametrize("backend", BACKENDS)
def test_extract_each_raises_in_the_bad_volumes_turn(backend):
    good = sphere((10, 11, 12))

    def volumes():
        yield good
        yield good.astype(np.complex64)
        yield good

    meshes = isohull.extract_each(volumes(), 0.5, backend=backend)
    np.testing.assert_array_equal(next(meshes)[1], isohull.extract(good, 0.5)[1])
    with pytest.raises(ValueError):
        next(meshes)
    with pytest.raises(StopIteration):
        next(meshes)

    def failing():
        yield good
        raise OSError("step 2 is missing")

    meshes = isohull.extract_each(failing(), 0.5, backend=backend)
    assert len(next(meshes)[1]) > 0
    with pytest.raises(OSError, match="step 2 is missing"):
        next(meshes)
    meshes = isohull.extract_each([good, good[0]], 0.5, spacing=(1, 2, 3), backend=backend)  # the second has 2 axes
    assert len(next(meshes)[1]) > 0
    with pytest.raises(ValueError, match="spacing has 3 values"):
        next(meshes)
    with pytest.raises(ValueError, match="backend must be"):
        next(isohull.extract_each([good], 0.5, backend="gpu"))


def test_nan_cells_produce_nothing():
    volume = sphere((15, 16, 17))
    vertices, simplices, _ = checked_extract(volume, 0.5)
    volume[:, :, :8] = np.nan
    cut_vertices, cut_simplices, edges = isohull.extract(volume, 0.5, return_edges=True)
    report = isohull.validate(cut_vertices, cut_simplices, edges, volume.shape)
    # Open where the NaN cells begin, which is not the grid's boundary.
    assert report["simplicial_complex"] and report["pseudo_manifold"] and report["oriented"]
    assert not report["boundary_on_grid_boundary"]
    assert 0 < len(cut_simplices) < len(simplices)
    assert cut_vertices[:, 0].min() >= 8  # column 0 is the last numpy axis
    # Given the missing values, that rim is where the surface may end: valid.
    report = isohull.validate(cut_vertices, cut_simplices, edges, volume.shape, np.isnan(volume))
    assert report["ok"], report["problem"]
    # Missing values in the wrong axis order are not the mesh's: it lies in their cells.
    report = isohull.validate(cut_vertices, cut_simplices, edges, volume.shape, np.isnan(volume[::-1, ::-1, ::-1]))
    assert not report["in_complete_cells"] and "free of missing values" in report["problem"]
    with pytest.raises(ValueError, match="missing must have the volume's shape"):
        isohull.validate(cut_vertices, cut_simplices, edges, volume.shape, np.isnan(volume)[:, :, 1:])


def test_random_holes_validate_given_the_missing_values():
    rng = np.random.default_rng(5)
    for shape in [(30, 40), (10, 11, 12), (5, 6, 6, 7)]:
        volume = rng.uniform(-1, 1, shape)
        volume[rng.uniform(size=shape) < 0.1] = np.nan
        vertices, simplices, edges = isohull.extract(volume, 0.0, return_edges=True)
        assert len(simplices) > 0
        assert not isohull.validate(vertices, simplices, edges, shape)["ok"]
        report = isohull.validate(vertices, simplices, edges, shape, np.isnan(volume))
        assert report["ok"], report["problem"]


@pytest.mark.parametrize("call, message", [
    (lambda: isohull.extract(np.float32(1.0), 0.5), "0 dimensions"),
    (lambda: isohull.extract(np.zeros((2,) * 7, np.float32), 0.5), "7 dimensions"),
    (lambda: isohull.extract(np.zeros((0, 3), np.float32), 0.5), "axis"),
    (lambda: isohull.extract(np.zeros((3, 3), np.float32), 0.5, spacing=(1, 2, 3)), "spacing has 3 values"),
    (lambda: isohull.extract(np.zeros((3, 3), np.float32), 0.5, backend="gpu"), "backend must be cpu, vulkan or auto"),
    (lambda: isohull.extract(np.zeros((3, 3), np.float32), 0.5, threads=0), "threads must be"),
])
def test_bad_arguments_are_value_errors_with_the_library_message(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_validate_finds_a_flipped_simplex_and_a_crack():
    vertices, simplices, edges = isohull.extract(sphere((12, 12, 12)), 0.5, return_edges=True)
    flipped = simplices.copy()
    flipped[0, [1, 2]] = flipped[0, [2, 1]]
    report = isohull.validate(vertices, flipped, edges, (12, 12, 12))
    assert not report["ok"] and not report["oriented"] and "orientation" in report["problem"]
    report = isohull.validate(vertices, simplices[1:], edges, (12, 12, 12))
    assert not report["boundary_on_grid_boundary"] and "crack" in report["problem"]
    with pytest.raises(ValueError, match="shape"):
        isohull.validate(vertices, simplices, edges, (12, 12))


def test_rectilinear_coordinates_place_vertices_and_keep_topology():
    volume = sphere((9, 10, 11)).astype(np.float32)
    depth = np.array([0, 1, 3, 6, 10, 15, 21, 28, 36], dtype=np.float64)  # numpy axis 0, uneven
    plain = isohull.extract(volume, 0.5, return_edges=True)
    v, s, e = isohull.extract(volume, 0.5, coordinates=[depth, None, None], return_edges=True)
    np.testing.assert_array_equal(s, plain[1])
    np.testing.assert_array_equal(e, plain[2])
    np.testing.assert_array_equal(v[:, :2], plain[0][:, :2])  # isohull axes 0, 1: numpy axes 2, 1
    assert v[:, 2].min() >= 0 and v[:, 2].max() <= 36 and not np.array_equal(v[:, 2], plain[0][:, 2])
    with pytest.raises(ValueError, match="strictly monotonic"):
        isohull.extract(volume, 0.5, coordinates=[np.zeros(9), None, None])
    with pytest.raises(ValueError, match="entries for 3 axes"):
        isohull.extract(volume, 0.5, coordinates=[depth])
