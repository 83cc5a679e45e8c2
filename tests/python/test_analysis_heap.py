"""Heap analysis on synthetic cones of known angle (issue 8: within 0.5 degrees)."""

import numpy as np
import pytest

from dem_shapes.analysis import angle_of_repose, heap_profile
from dem_shapes.errors import InvalidParameterError


def cone(rng, angle_deg, radius=0.05, n=50000, noise=0.0, centre=(0.01, -0.02)):
    """Points filling a solid cone of base ``radius`` and slope ``angle_deg``, jittered."""
    height = radius * np.tan(np.radians(angle_deg))
    pts = []
    while sum(len(p) for p in pts) < n:
        m = 4 * n
        r = radius * np.sqrt(rng.uniform(size=m))
        a = rng.uniform(0, 2 * np.pi, size=m)
        z = rng.uniform(0, height, size=m)
        keep = r <= (height - z) / np.tan(np.radians(angle_deg))
        pts.append(np.c_[centre[0] + r * np.cos(a), centre[1] + r * np.sin(a), z][keep])
    p = np.concatenate(pts)[:n]
    return p + rng.normal(scale=noise, size=p.shape)


@pytest.mark.parametrize("angle", [20.0, 27.5, 35.0, 45.0])
@pytest.mark.parametrize("noise", [0.0, 5e-4])
def test_cone_angle_recovered(rng, angle, noise):
    # noise: 1 % of the base radius. The hull of sampled centres sits slightly inside the true
    # surface (more so where a disc holds few centres): with 50 000 points the bias is 0.1-0.3
    # degrees, with 6000 up to 0.9 degrees at 45 degrees (measured over seeds 1-3).
    pts = cone(rng, angle, noise=noise)
    fit = angle_of_repose(pts)
    assert fit.angle_deg == pytest.approx(angle, abs=0.5)
    assert not fit.used[0] and not fit.used[-1]


def test_profile_monotone_and_slicing(rng):
    pts = cone(rng, 30.0)
    prof = heap_profile(pts)
    assert prof.z.size == 20
    # equal heights, each disc shifted by half its height: 50 % overlap, span = z range
    h = prof.z_high - prof.z_low
    np.testing.assert_allclose(h, h[0])
    np.testing.assert_allclose(np.diff(prof.z_low), h[0] / 2)
    assert prof.z_low[0] == pytest.approx(pts[:, 2].min())
    assert prof.z_high[-1] == pytest.approx(pts[:, 2].max())
    # every centre falls in one or two discs
    assert prof.count.sum() >= pts.shape[0]
    # the radius of a heap falls with height
    r = prof.r[prof.valid]
    assert np.all(np.diff(r) < 0)


def test_disc_radius_of_cylinder_slices(rng):
    # points on circles of known radius: the hull area tends to pi r^2
    a = rng.uniform(0, 2 * np.pi, 4000)
    z = rng.uniform(0, 1, 4000)
    pts = np.c_[0.3 * np.cos(a), 0.3 * np.sin(a), z]
    prof = heap_profile(pts)
    np.testing.assert_allclose(prof.r, 0.3, rtol=2e-3)


def test_bad_input():
    with pytest.raises(InvalidParameterError, match="positions"):
        heap_profile(np.zeros((10, 2)))
    with pytest.raises(InvalidParameterError, match="n_discs"):
        heap_profile(np.random.default_rng(0).uniform(size=(50, 3)), n_discs=1)
    with pytest.raises(InvalidParameterError, match="z_top"):
        heap_profile(np.zeros((10, 3)))
    with pytest.raises(InvalidParameterError, match="non-finite"):
        heap_profile(np.full((10, 3), np.nan))
