import numpy as np
import pytest

import isohull


def checked_extract(volume, level, **kwargs):
    """isohull.extract, with the mesh checked by the library's validator (simplicial complex,
    manifold with boundary on the grid's boundary or the missing values', oriented) and equal to
    the mesh extracted without edges."""
    vertices, simplices, edges = isohull.extract(volume, level, return_edges=True, **kwargs)
    missing = np.isnan(volume) if np.issubdtype(np.asarray(volume).dtype, np.floating) else None
    report = isohull.validate(vertices, simplices, edges, np.shape(volume), missing)
    assert report["ok"], report["problem"]
    assert all(report[k] for k in ("simplicial_complex", "pseudo_manifold", "vertex_links", "boundary_on_grid_boundary", "oriented"))
    plain_vertices, plain_simplices = isohull.extract(volume, level, **kwargs)
    np.testing.assert_array_equal(plain_vertices, vertices)
    np.testing.assert_array_equal(plain_simplices, simplices)
    return vertices, simplices, report


def grid(shape, lo=-1.0, hi=1.0):
    """Coordinates of a grid in numpy axis order, each axis from lo to hi."""
    return np.meshgrid(*[np.linspace(lo, hi, n) for n in shape], indexing="ij")


def sphere(shape):
    return sum(x * x for x in grid(shape))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
