# isohull.slice_time: a field over time (numpy axis 0) sliced at any time, as extract --at-t.
import numpy as np
import pytest

import isohull

SPACING = (1 / 8, 0.1, 0.1, 0.1)
ORIGIN = (0.0, -1.0, -1.0, -1.0)
# 0.3 is a sample of the field (0.5^2 + 0.1^2 + 0.2^2): its float would put crossings on grid
# vertices, and a time slice at a stored step then differs from that step's own surface.
ISO = 0.3037


def moving_sphere():
    t, z, y, x = np.meshgrid(np.linspace(0, 1, 9), *[np.linspace(-1, 1, 21)] * 3, indexing="ij")
    return ((x - 0.4 * t) ** 2 + y * y + z * z).astype(np.float32)


def oriented_set(vertices, simplices):
    """Vertices by their bits, triangles by sorted corner bits and the sort's parity."""
    bits = [tuple(v) for v in vertices.view(np.uint32)]
    out = []
    for s in simplices:
        corners = [bits[i] for i in s]
        order = sorted(range(3), key=lambda k: corners[k])
        parity = sum(1 for a in range(3) for b in range(a + 1, 3) if order[a] > order[b]) % 2
        out.append((tuple(corners[k] for k in order), parity))
    return sorted(bits), sorted(out)


def test_a_stored_step_is_that_steps_own_surface():
    f = moving_sphere()
    v, s = isohull.slice_time(f, ISO, 0.5, spacing=SPACING, origin=ORIGIN)
    own_v, own_s = isohull.extract(f[4], ISO, spacing=SPACING[1:], origin=ORIGIN[1:], pure_hull=True)
    assert len(s) > 0
    assert oriented_set(v, s) == oriented_set(own_v, own_s)


def test_between_steps_the_slice_is_a_closed_surface():
    f = moving_sphere()
    slices = isohull.slice_time(f, ISO, [0.05, 0.37, 0.93], spacing=SPACING, origin=ORIGIN, return_edges=True)
    for t, (v, s, e) in zip([0.05, 0.37, 0.93], slices):
        report = isohull.validate(v, s, e, f.shape[1:])
        assert report["ok"], (t, report["problem"])
        assert report["euler_characteristic"] == 2 and report["boundary_ridges"] == 0
        centre = np.array([0.4 * t, 0, 0])  # x first: isohull axis order
        assert np.all(np.abs(np.linalg.norm(v - centre, axis=1) - np.sqrt(ISO)) < 0.05)
        one_v, one_s = isohull.slice_time(f, ISO, t, spacing=SPACING, origin=ORIGIN)
        np.testing.assert_array_equal(one_v, v)
        np.testing.assert_array_equal(one_s, s)


@pytest.mark.skipif(not isohull.vulkan_built(), reason="built without Vulkan")
def test_both_backends_give_the_same_bytes():
    f = moving_sphere()
    for t in (0.37, 0.5):
        cpu = isohull.slice_time(f, ISO, t, spacing=SPACING, origin=ORIGIN, backend="cpu", return_edges=True)
        gpu = isohull.slice_time(f, ISO, t, spacing=SPACING, origin=ORIGIN, backend="vulkan", return_edges=True)
        for a, b in zip(cpu, gpu):
            np.testing.assert_array_equal(a, b)


def test_bad_times_and_volumes_are_refused():
    f = moving_sphere()
    with pytest.raises(ValueError, match="outside the volume's times"):
        isohull.slice_time(f, ISO, 1.5, spacing=SPACING, origin=ORIGIN)
    with pytest.raises(ValueError, match="2 or more axes"):
        isohull.slice_time(np.zeros(5, np.float32), 0.5, 0.0)
