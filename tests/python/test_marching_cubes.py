"""isohull.marching_cubes against skimage.measure.marching_cubes (scikit-image 0.19) on the
same arrays: the same vertices, values and conventions, consistently oriented faces."""
import numpy as np
import pytest
from scipy.spatial import cKDTree
from skimage import measure

import isohull
from conftest import checked_extract, grid, sphere


def ellipsoid(shape):
    x, y, z = grid(shape)
    return (x * x + 2 * y * y + 3 * z * z).astype(np.float32)


def random_field(shape):
    return np.random.default_rng(7).random(shape, dtype=np.float32)


def integer_field(shape):
    """Many samples equal to the level: skimage's value > level rule must be followed."""
    return np.random.default_rng(8).integers(0, 10, shape).astype(np.uint8)


CASES = {
    "sphere": (lambda: sphere((40, 40, 40)).astype(np.float32), 0.5, (1.0, 1.0, 1.0)),
    "ellipsoid anisotropic": (lambda: ellipsoid((30, 20, 25)), 0.5, (1.0, 2.0, 0.5)),
    "random": (lambda: random_field((20, 22, 24)), 0.5, (1.0, 1.0, 1.0)),
    "integers": (lambda: integer_field((16, 17, 18)), 5.0, (1.0, 1.0, 1.0)),
}


def on_grid_edge(verts, spacing):
    """skimage's vertices on grid edges: at most one coordinate off the grid (Lewiner's cases
    add vertices inside some cubes, which isohull does not)."""
    index = verts / np.asarray(spacing)
    return np.sum(np.abs(index - np.round(index)) > 1e-6, axis=1) <= 1


def matched(ours, theirs, spacing, degenerate=False):
    """Checks that our vertices are skimage's edge vertices and returns the indices of the
    vertices at distinct positions in both: (ours, skimage's). Degenerate fields (samples equal
    to the level) repeat vertices where several edges meet at a grid vertex, and there Lewiner's
    inner vertices can land on cube faces and edges: only our positions being skimage's is
    checked then."""
    tolerance = 1e-4 * max(spacing)
    theirs_on_edges = np.flatnonzero(on_grid_edge(theirs, spacing))
    if not degenerate:
        assert len(ours) == len(theirs_on_edges), "the vertex sets differ in size"
        a = ours[np.lexsort(np.round(ours / tolerance).T)]
        b = theirs[theirs_on_edges][np.lexsort(np.round(theirs[theirs_on_edges] / tolerance).T)]
        np.testing.assert_allclose(a, b, rtol=0, atol=tolerance)
    distance, nearest = cKDTree(theirs).query(ours, k=2)
    assert np.all(distance[:, 0] < tolerance), "a vertex is not skimage's"
    own, _ = cKDTree(ours).query(ours, k=2)
    distinct = (distance[:, 1] > 10 * tolerance) & (own[:, 1] > 10 * tolerance)
    assert distinct.mean() > 0.5
    return np.flatnonzero(distinct), nearest[distinct, 0]


def towards_normals(verts, faces, normals, spacing):
    """Per face: the sign of (v1 - v0) x (v2 - v0) against the vertex normals (skimage's are
    index-space gradients: divided by the spacing, they are world-space directions)."""
    p = verts[faces]
    face_normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    direction = normals[faces].sum(axis=1) / np.asarray(spacing)
    return np.sign(np.einsum("ij,ij->i", face_normal, direction))


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("gradient_direction", ["descent", "ascent"])
def test_same_vertices_values_and_orientation_as_skimage(case, gradient_direction):
    make, level, spacing = CASES[case]
    volume = make()
    ours = isohull.marching_cubes(volume, level, spacing=spacing, gradient_direction=gradient_direction)
    theirs = measure.marching_cubes(volume, level, spacing=spacing, gradient_direction=gradient_direction)
    for a, b in zip(ours, theirs):
        assert a.dtype == b.dtype and a.shape[1:] == b.shape[1:]
    verts, faces, normals, values = ours
    mine, match = matched(verts, theirs[0], spacing, degenerate=case == "integers")
    np.testing.assert_allclose(values[mine], theirs[3][match], rtol=1e-6)
    # The normals: both the negated gradient, estimated differently.
    agree = np.einsum("ij,ij->i", normals[mine], theirs[2][match]) > 0
    assert agree.mean() > (0.999 if case in ("sphere", "ellipsoid anisotropic") else 0.9)
    # Orientation: skimage's faces and ours lie on the same side of the normals, for all faces
    # on smooth fields; turning our faces over would make the fractions disagree.
    # Zero-area faces (where samples equal the level) have no side.
    wanted = -1 if gradient_direction == "descent" else 1
    side = towards_normals(verts, faces, normals, spacing)
    our_side = np.mean(side[side != 0] == wanted)
    side = towards_normals(*theirs[:3], spacing)
    their_side = np.mean(side[side != 0] == wanted)
    assert their_side > 0.9
    assert our_side == 1.0 if case in ("sphere", "ellipsoid anisotropic") else our_side > 0.9


@pytest.mark.parametrize("case", list(CASES))
def test_faces_are_the_validated_isohull_mesh(case):
    make, level, spacing = CASES[case]
    volume = make()
    # isohull.extract labels value >= level: the next double up is skimage's value > level.
    vertices, simplices, _ = checked_extract(volume, np.nextafter(level, np.inf))
    verts, faces, _, _ = isohull.marching_cubes(volume, level)
    np.testing.assert_array_equal(verts, vertices[:, ::-1])
    np.testing.assert_array_equal(faces, simplices.astype(np.int32))
    _, up, _, _ = isohull.marching_cubes(volume, level, gradient_direction="ascent")
    np.testing.assert_array_equal(up, faces[:, [0, 2, 1]])


def test_surface_area_matches_skimage():
    volume = sphere((64, 64, 64)).astype(np.float32)
    ours = isohull.marching_cubes(volume, 0.5, spacing=(0.5, 1.0, 2.0))
    theirs = measure.marching_cubes(volume, 0.5, spacing=(0.5, 1.0, 2.0))
    area = measure.mesh_surface_area(ours[0], ours[1])
    assert area == pytest.approx(measure.mesh_surface_area(theirs[0], theirs[1]), rel=2e-3)


def test_level_none_is_the_middle_of_the_range_as_in_skimage():
    volume = ellipsoid((12, 13, 14))
    ours, theirs = isohull.marching_cubes(volume), measure.marching_cubes(volume)
    matched(ours[0], theirs[0], (1, 1, 1))


@pytest.mark.parametrize("call, error, message", [
    (lambda mc: mc(np.zeros((4, 4), np.float32), 0.5), ValueError, "3D numpy array"),
    (lambda mc: mc(np.zeros((1, 4, 4), np.float32), 0.5), ValueError, "at least 2x2x2"),
    (lambda mc: mc(sphere((5, 5, 5)), 7.0), ValueError, "within volume data range"),
    (lambda mc: mc(sphere((5, 5, 5)), 0.5, spacing=(1, 1)), ValueError, "three floats"),
    (lambda mc: mc(sphere((5, 5, 5)), 0.5, gradient_direction="up"), ValueError, "gradient_direction"),
    (lambda mc: mc(sphere((5, 5, 5)), 3.0), RuntimeError, "No surface found"),
])
def test_errors_are_skimages(call, error, message):
    for marching_cubes in (isohull.marching_cubes, measure.marching_cubes):
        with pytest.raises(error, match=message):
            call(marching_cubes)


def test_unsupported_options_are_value_errors():
    with pytest.raises(ValueError, match="step_size"):
        isohull.marching_cubes(sphere((5, 5, 5)), 0.5, step_size=2)
