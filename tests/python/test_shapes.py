"""Shape mass properties against independent references (scipy's Beta function, numerical
integration, closed forms)."""

import math

import numpy as np
import pytest
from scipy import integrate, special

import dem_shapes as ds


def beta_volume(a, b, c, n1, n2):
    e1, e2 = 2 / n1, 2 / n2
    return 2 * a * b * c * e1 * e2 * special.beta(e1 / 2 + 1, e1) * special.beta(e2 / 2, e2 / 2)


def beta_inertia(a, b, c, n1, n2):
    e1, e2 = 2 / n1, 2 / n2
    k = 0.5 * a * b * c * e1 * e2
    bxy = special.beta(1.5 * e2, 0.5 * e2) * special.beta(0.5 * e1, 2 * e1 + 1)
    bz = 4 * special.beta(0.5 * e2, 0.5 * e2 + 1) * special.beta(1.5 * e1, e1 + 1)
    return np.array(
        [k * (b * b * bxy + c * c * bz), k * (a * a * bxy + c * c * bz), k * (a * a + b * b) * bxy]
    )


CASES = [(1.0, 1.0, 1.0, n, n) for n in range(2, 11)] + [
    (1e-3, 1e-3, 1e-3, 20.0, 20.0),
    (1.0, 0.5, 0.3, 3.0, 7.0),
    (2.0, 1.0, 0.5, 8.0, 2.5),
]


@pytest.mark.parametrize("a,b,c,n1,n2", CASES)
def test_sq_volume_and_inertia_equal_beta_forms(a, b, c, n1, n2):
    s = ds.Superquadric((a, b, c), (n1, n2))
    assert s.volume == pytest.approx(beta_volume(a, b, c, n1, n2), rel=1e-9)
    np.testing.assert_allclose(s.principal_inertia, beta_inertia(a, b, c, n1, n2), rtol=1e-9)


def test_sq_beta_forms_agree_with_direct_integration():
    # Independent of the Beta forms: integrate the SQ's indicator as a z-extent over (x, y).
    a, b, c, n1, n2 = 1.0, 0.7, 0.5, 4.0, 3.0

    def zmax(y, x):
        s = (abs(x / a) ** n2 + abs(y / b) ** n2) ** (n1 / n2)
        return c * max(0.0, 1 - s) ** (1 / n1)

    def ymax(x):
        return b * max(0.0, 1 - abs(x / a) ** n2) ** (1 / n2)

    opts = {"epsabs": 0, "epsrel": 1e-10, "limit": 200}
    vol = (
        4
        * integrate.quad(
            lambda x: integrate.quad(lambda y: 2 * zmax(y, x), 0, ymax(x), **opts)[0], 0, a, **opts
        )[0]
    )
    izz = (
        4
        * integrate.quad(
            lambda x: integrate.quad(
                lambda y: (x * x + y * y) * 2 * zmax(y, x), 0, ymax(x), **opts
            )[0],
            0,
            a,
            **opts,
        )[0]
    )
    s = ds.Superquadric((a, b, c), (n1, n2))
    assert s.volume == pytest.approx(vol, rel=1e-7)
    assert s.principal_inertia[2] == pytest.approx(izz, rel=1e-7)


def test_ellipsoid_limit_is_exact():
    a, b, c = 1.0, 0.6, 0.3
    s = ds.Superquadric((a, b, c), (2, 2))
    v = 4 / 3 * math.pi * a * b * c
    assert s.volume == pytest.approx(v, rel=1e-13)
    np.testing.assert_allclose(
        s.principal_inertia,
        [v / 5 * (b * b + c * c), v / 5 * (a * a + c * c), v / 5 * (a * a + b * b)],
        rtol=1e-13,
    )


def test_large_exponent_shape_function_does_not_overflow():
    s = ds.Superquadric.cube(1e-3, 20)
    pts = np.array([[5e-3, 5e-3, 5e-3], [1e-3, 0, 0], [0.5e-3, 0.2e-3, 0.1e-3]])
    f = s.shape_function(pts)
    assert np.isfinite(f).all()
    assert f[1] == pytest.approx(0.0, abs=1e-12)
    assert f[0] > 1e10 and f[2] < 0
    n = s.normal(pts)
    assert np.isfinite(n).all()
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0)


def test_sq_curvatures_of_a_sphere():
    s = ds.Superquadric.cube(2.0, 2)
    k = s.principal_curvatures(np.array([[0, 0, 2.0], [2.0, 0, 0], [1.0, 1.0, math.sqrt(2)]]))
    np.testing.assert_allclose(k, 0.5, rtol=1e-9)


def test_ms8_is_eight_tangent_spheres_with_a_central_void():
    ms = ds.MultiSphere.cube(2, 2e-3)
    r = 0.5e-3
    assert ms.n_spheres == 8
    assert ms.volume == pytest.approx(8 * 4 / 3 * math.pi * r**3, rel=1e-12)
    # The hull of the centres is a cube of side 2r, of which the spheres fill one octant each.
    void = (2 * r) ** 3 - 4 / 3 * math.pi * r**3
    assert ms.void_volume == pytest.approx(void, rel=1e-12)
    assert ms.volume_with_void == pytest.approx(ms.volume + void, rel=1e-12)
    np.testing.assert_allclose(ms.principal_inertia, ms.principal_inertia[0], rtol=1e-12)


@pytest.mark.parametrize("k", [3, 4])
def test_ms_union_volume_against_brute_force(k):
    ms = ds.MultiSphere.cube(k, 2e-3)
    c, r = ms.centres, ms.radii
    # Line integration: exact union of z-intervals on an n x n grid of (x, y) midpoints.
    n = 400
    lo, hi = -1e-3, 1e-3
    xs = lo + (np.arange(n) + 0.5) * (hi - lo) / n
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    lengths = np.zeros_like(X)
    d2 = (X[..., None] - c[:, 0]) ** 2 + (Y[..., None] - c[:, 1]) ** 2
    h = np.sqrt(np.clip(r**2 - d2, 0, None))
    z0, z1 = c[:, 2] - h, c[:, 2] + h
    order = np.argsort(z0, axis=-1)
    z0s = np.take_along_axis(z0, order, -1)
    z1s = np.take_along_axis(z1, order, -1)
    live = np.take_along_axis(h > 0, order, -1)
    cur_hi = np.full(X.shape, -np.inf)
    for s in range(c.shape[0]):
        a, b, m = z0s[..., s], z1s[..., s], live[..., s]
        start = np.maximum(a, cur_hi)
        lengths += np.where(m, np.clip(b - start, 0, None), 0)
        cur_hi = np.where(m, np.maximum(cur_hi, b), cur_hi)
    vol = lengths.sum() * ((hi - lo) / n) ** 2
    assert ms.volume == pytest.approx(vol, rel=2e-3)
    assert ms.mass_rel_error < 1e-10
    assert ms.volume < k**3 * 4 / 3 * math.pi * (0.5e-3) ** 3  # overlaps count once


def test_hollow_ms_keeps_the_outer_layer():
    full, hollow = ds.MultiSphere.cube(5, 2e-3), ds.MultiSphere.cube(5, 2e-3, hollow=True)
    assert hollow.n_spheres == 125 - 27
    assert hollow.volume <= full.volume
    assert hollow.bounding_radius == pytest.approx(full.bounding_radius)


def test_general_cluster_is_moved_to_its_principal_frame():
    centres = np.array([[0.0, 0, 0], [1.5, 0, 0], [0, 0.8, 0.3]])
    radii = np.array([1.0, 0.7, 0.5])
    ms = ds.MultiSphere(centres, radii)
    # Body-frame centres have their (union) centre of mass near the origin: the sphere-sum
    # centroid differs from the union centroid only by the overlap correction.
    assert np.linalg.norm(ms.centres.mean(axis=0)) < 1.0
    # Distances between centres are preserved by the rigid transform.
    d_in = np.linalg.norm(centres[:, None] - centres[None], axis=-1)
    d_out = np.linalg.norm(ms.centres[:, None] - ms.centres[None], axis=-1)
    np.testing.assert_allclose(d_in, d_out, atol=1e-12)
