import os

import numpy as np
import pytest

import isohull
from conftest import checked_extract, sphere


def test_cube3_table_in_full():
    t = isohull.table("cube", 3)
    assert (t.polytope, t.dim, t.pure_hull, t.full, t.num_entries) == ("cube", 3, False, True, 256)
    assert t.vertices.shape == (8, 3) and t.edges.shape == (12, 2)
    np.testing.assert_array_equal(t.vertices[7], [2, 2, 2])
    assert len(t.entry(0)) == 0 and len(t.entry(255)) == 0
    one = t.entry(1)  # vertex 0 alone positive: one triangle across its three edges
    assert one.shape == (1, 3)
    assert sorted(one[0]) == [e for e, (u, v) in enumerate(t.edges) if u == 0]
    assert t.offsets.shape == (257,) and t.offsets[-1] == len(t.simplices)
    for labeling in (1, 6, 0b10000001, 77, 254):
        np.testing.assert_array_equal(t.simplices[t.offsets[labeling]:t.offsets[labeling + 1]], t.entry(labeling))
    assert t.simplices.base is not None  # a view of the table


def test_pure_hull_changes_only_the_opposite_corner_entries():
    default, pure = isohull.table("cube", 3), isohull.table("cube", 3, pure_hull=True)
    assert pure.pure_hull
    opposite = 0b10000001  # vertices 0 and 7
    assert len(default.entry(opposite)) != len(pure.entry(opposite))
    np.testing.assert_array_equal(default.entry(0b00000011), pure.entry(0b00000011))


def test_large_polytopes_by_entry():
    t = isohull.table("cube", 6)
    assert not t.full and t.num_entries == 2 ** 64 and t.offsets is None and t.simplices is None
    assert t.entry(1).shape == (1, 6)  # one positive corner: one 5-simplex
    assert len(t.entry(2 ** 64 - 1)) == 0
    with pytest.raises(ValueError, match="vertex bits"):
        t.entry(2 ** 64)
    big = isohull.table("cube", 7)
    assert big.entry(1).shape == (1, 7) and big.entry(2 ** 127).shape == (1, 7)
    with pytest.raises(ValueError, match="too many to tabulate"):
        isohull.table("cube", 5, full=True)


@pytest.mark.parametrize("polytope, dim, vertices", [("simplex", 4, 5), ("pyramid", 3, 5), ("prism", 3, 6)])
def test_other_polytopes(polytope, dim, vertices):
    t = isohull.table(polytope, dim)
    assert t.full and t.num_entries == 2 ** vertices and t.vertices.shape == (vertices, dim)
    counts = np.diff(t.offsets)
    assert counts[0] == 0 and counts[-1] == 0 and counts[1:-1].min() >= 1


def test_custom_polytope_and_errors():
    t = isohull.table("custom", 2, vertices=[[0, 0], [4, 0], [4, 2], [0, 2], [2, 3]])
    assert t.vertices.shape == (5, 2) and t.num_entries == 32
    with pytest.raises(ValueError, match="cube"):
        isohull.table("sphere", 3)
    with pytest.raises(ValueError, match="needs vertices"):
        isohull.table("custom", 2)
    with pytest.raises(ValueError, match="out of range"):
        isohull.table("cube", 13)


def test_read_npy_without_a_copy_in_numpy_axis_order(tmp_path):
    volume = sphere((7, 8, 9)).astype(np.float32)
    for name, stored in (("c.npy", volume), ("f.npy", np.asfortranarray(volume))):
        np.save(tmp_path / name, stored)
        array, spacing, origin = isohull.read_volume(tmp_path / name)
        np.testing.assert_array_equal(array, volume)
        assert array.flags.f_contiguous == stored.flags.f_contiguous
        assert type(array.base).__name__ == "PyCapsule" and not array.flags.owndata
        assert spacing == (1.0, 1.0, 1.0) and origin == (0.0, 0.0, 0.0)
        np.testing.assert_array_equal(checked_extract(array, 0.5)[1], checked_extract(volume, 0.5)[1])


def test_read_nrrd_spacing_in_numpy_order_and_raw(tmp_path):
    data = np.arange(24, dtype="<f4").reshape(2, 3, 4)  # NRRD sizes are x first: 4 3 2
    header = b"NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nspacings: 1 2 3\nencoding: raw\nendian: little\n\n"
    (tmp_path / "v.nrrd").write_bytes(header + data.tobytes())
    array, spacing, _ = isohull.read_volume(tmp_path / "v.nrrd")
    np.testing.assert_array_equal(array, data)
    assert spacing == (3.0, 2.0, 1.0)
    data.astype("<u2").tofile(tmp_path / "v.raw")
    array, _, _ = isohull.read_volume(tmp_path / "v.raw", shape=(2, 3, 4), dtype=np.uint16)
    np.testing.assert_array_equal(array, data.astype(np.uint16))


def test_read_netcdf_variable_and_coordinates_in_numpy_order(tmp_path):
    netcdf = pytest.importorskip("scipy.io").netcdf_file  # writes the classic format
    volume = sphere((4, 5, 6)).astype(np.float32)
    volume[1, 2, 3] = -1e34
    path = tmp_path / "t.nc"
    with netcdf(path, "w") as f:
        for name, n in zip("zyx", volume.shape):
            f.createDimension(name, n)
        f.createVariable("z", "f8", ("z",))[:] = [0, 10, 30, 60]  # uneven
        f.createVariable("x", "f8", ("x",))[:] = np.arange(6) * 0.5 + 1  # even
        t = f.createVariable("t", "f4", ("z", "y", "x"))
        t[:] = volume
        t._FillValue = np.float32(-1e34)
        f.createVariable("u", "f4", ("z", "y", "x"))[:] = volume
    array, spacing, origin, coordinates = isohull.read_volume(path, variable="t", return_coordinates=True)
    assert array.shape == volume.shape and array.dtype == np.float32 and np.isnan(array[1, 2, 3])
    np.testing.assert_array_equal(np.nan_to_num(array, nan=-1e34), volume)
    assert spacing == (1.0, 1.0, 0.5) and origin == (0.0, 0.0, 1.0)
    np.testing.assert_array_equal(coordinates[0], [0, 10, 30, 60])
    assert coordinates[1] is None
    np.testing.assert_array_equal(coordinates[2], np.arange(6) * 0.5 + 1)
    assert len(isohull.extract(array, 0.5)[1]) < len(checked_extract(isohull.read_volume(path, variable="u")[0], 0.5)[1])
    with pytest.raises(OSError, match="t.nc: 2 variables, give the one to read .*: t, u"):
        isohull.read_volume(path)
    with pytest.raises(OSError, match="no variable 'w'"):
        isohull.read_volume(path, variable="w")


def test_mapped_volumes_are_read_only_and_a_shrunk_file_raises(tmp_path):
    volume = sphere((16, 32, 64)).astype(np.float32)
    np.save(tmp_path / "m.npy", volume)
    array, _, _ = isohull.read_volume(tmp_path / "m.npy")
    assert not array.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        array[0, 0, 0] = 1
    swapped, _, _ = isohull.read_volume(_saved(tmp_path / "b.npy", volume.astype(">f4")))
    assert swapped.flags.writeable and swapped.dtype == np.float32
    np.testing.assert_array_equal(swapped, volume)
    isohull.extract(array, 0.5)
    os.truncate(tmp_path / "m.npy", 4096)
    with pytest.raises(OSError, match="shrank"):
        isohull.extract(array, 0.5)


def _saved(path, array):
    np.save(path, array)
    return path


def test_read_errors_are_oserrors_naming_the_file(tmp_path):
    missing = tmp_path / "missing.npy"
    with pytest.raises(OSError, match="missing.npy"):
        isohull.read_volume(missing)
    bad = tmp_path / "bad.npy"
    bad.write_bytes(b"not a numpy file at all")
    with pytest.raises(OSError, match="bad.npy"):
        isohull.read_volume(bad)
    with pytest.raises(ValueError, match="both shape and dtype"):
        isohull.read_volume(tmp_path / "v.raw", shape=(2, 3))
