import math

import numpy as np
import pytest

import isohull
from conftest import grid, sphere

BACKENDS = ["cpu"] + (["vulkan"] if isohull.vulkan_built() else [])


def paper_field(n=14):
    """The paper's Section 5.2 example: the squared distance from the centre of [0, 1]^3, n^3 points."""
    z, y, x = np.meshgrid(*[np.linspace(0, 1, n)] * 3, indexing="ij")
    return (x - 0.5) ** 2 + (y - 0.5) ** 2 + (z - 0.5) ** 2


def volumes_of(vertices, simplices):
    corners = vertices[simplices].astype(np.float64)
    frames = corners[:, 1:] - corners[:, :1]
    return np.linalg.det(frames) / math.factorial(vertices.shape[1])


def oriented_set(vertices, simplices):
    """Each simplex as its sorted corner coordinates and the sign of its volume."""
    signs = np.sign(volumes_of(vertices, simplices))
    return {(tuple(sorted(map(tuple, vertices[s].tolist()))), sign) for s, sign in zip(simplices, signs)}


def test_the_papers_example_gives_its_counts_and_a_valid_solid():
    f = paper_field()
    vertices, simplices, band = isohull.interval_volume(f, [0.35, 0.37], spacing=[1 / 13] * 3, hull_below=True)
    assert (len(vertices), len(simplices)) == (1496, 4204)  # the paper's figures, from its side of the hull
    vertices, simplices, band, report = isohull.interval_volume(f, [0.35, 0.37], spacing=[1 / 13] * 3, validate=True)
    assert (len(vertices), len(simplices)) == (1496, 4184)
    assert report["ok"], report["problem"]
    assert all(report[k] for k in ("simplicial_complex", "pseudo_manifold", "vertex_links", "oriented"))
    assert vertices.dtype == np.float32 and simplices.dtype == np.uint64 and band.dtype == np.int32
    assert simplices.shape == (4184, 4) and not band.any()
    assert (volumes_of(vertices, simplices) > 0).all()
    assert report["volume"] == pytest.approx(volumes_of(vertices, simplices).sum(), rel=1e-9)
    # Lemma 2: the boundary on the first and last levels is the surface of each level.
    for level, key in ((0.35, "first_level_ridges"), (0.37, "last_level_ridges")):
        surface, triangles = isohull.extract(f, level, spacing=[1 / 13] * 3, pure_hull=True)
        assert report[key] == len(triangles)
        assert {tuple(v) for v in surface.tolist()} <= {tuple(v) for v in vertices.tolist()}


def test_bands_are_the_two_level_interval_volumes_and_conform():
    f = sphere((20, 21, 22))
    levels = [0.2, 0.45, 0.7, 1.1]
    vertices, simplices, band, report = isohull.interval_volume(f, levels, validate=True)
    assert report["ok"], report["problem"]
    assert sorted(set(band.tolist())) == [0, 1, 2]
    for k in range(3):
        v, s, b = isohull.interval_volume(f, levels[k:k + 2])
        assert not b.any()
        assert oriented_set(vertices, simplices[band == k]) == oriented_set(v, s)


def test_backends_give_the_same_bytes_and_the_volume_converges():
    for n in (32, 64):
        f = sphere((n, n, n)).astype(np.float32)  # over [-1, 1]^3
        spacing = [2 / (n - 1)] * 3
        meshes = [isohull.interval_volume(f, [0.2, 0.3], spacing=spacing, origin=[-1] * 3, backend=b, validate=True) for b in BACKENDS]
        for other in meshes[1:]:
            for a, b in zip(meshes[0][:3], other[:3]):
                np.testing.assert_array_equal(a, b)
        report = meshes[0][3]
        assert report["ok"], report["problem"]
        exact = 4 * math.pi / 3 * (0.3 ** 1.5 - 0.2 ** 1.5)
        assert abs(report["volume"] - exact) / exact < (0.02 if n == 32 else 0.006)


@pytest.mark.parametrize("shape", [(40,), (17, 19), (10, 10, 10, 10), (6, 7, 6, 5, 6)])
def test_other_dimensions_give_valid_solids(shape):
    f = sphere(shape)
    vertices, simplices, band, report = isohull.interval_volume(f, [0.3, 0.6, 0.9], validate=True)
    if len(shape) == 5:  # a 6D extraction with lazy table entries, on every backend
        for backend in BACKENDS[1:]:
            for a, b in zip((vertices, simplices, band), isohull.interval_volume(f, [0.3, 0.6, 0.9], backend=backend)):
                np.testing.assert_array_equal(a, b)
    assert all(report[k] for k in ("simplicial_complex", "pseudo_manifold", "vertex_links", "oriented")), report["problem"]
    assert vertices.shape[1] == len(shape) and simplices.shape[1] == len(shape) + 1
    assert len(simplices) > 0 and set(band.tolist()) == {0, 1}
    volumes = volumes_of(vertices, simplices)
    assert report["volume"] == pytest.approx(volumes.sum(), rel=1e-9)
    if len(shape) < 4:
        assert report["ok"], report["problem"]
        assert (volumes > 0).all()
    else:
        # In 4D and 5D the interpolated vertices fold a few slivers over even on this smooth field
        # (interval_volume.hpp, "Folds"): reported as a failure, and rare.
        assert report["negative_volume"] < 5e-3 * len(simplices)
        assert report["problem"] == (f"{report['negative_volume']} simplices of negative volume" if report["negative_volume"] else "")


def test_missing_values_end_the_solid_and_it_still_validates():
    f = sphere((16, 17, 18)).astype(np.float32)
    f[4:9, 5:8, :] = np.nan
    vertices, simplices, band, report = isohull.interval_volume(f, [0.2, 0.6], validate=True)
    assert report["ok"], report["problem"]
    assert report["other_boundary_ridges"] > 0
    nan_free, _, _ = isohull.interval_volume(sphere((16, 17, 18)).astype(np.float32), [0.2, 0.6])
    assert len(vertices) < len(nan_free)


@pytest.mark.parametrize("levels, message", [
    ([0.5, 0.4], "levels must increase strictly"),
    ([0.5, 0.5], "levels must increase strictly"),
    ([0.5], "two levels or more"),
    ([0.1, float("nan")], "finite"),
])
def test_bad_levels_are_value_errors(levels, message):
    with pytest.raises(ValueError, match=message):
        isohull.interval_volume(sphere((5, 5, 5)), levels)


def test_a_range_outside_the_data_is_an_empty_solid_and_six_axes_an_error():
    vertices, simplices, band = isohull.interval_volume(sphere((6, 6, 6)), [10, 11])
    assert vertices.shape == (0, 3) and simplices.shape == (0, 4) and band.shape == (0,)
    with pytest.raises(ValueError):
        isohull.interval_volume(np.zeros((3,) * 6, np.float32), [0.1, 0.2])
