"""Coarse-grained fields: exact identities (mass, symmetry, momentum, integrated stress) and a
static lattice under a lid whose stress is known analytically."""

import numpy as np
import pytest
from scipy.integrate import quad

import dem_shapes as ds
from dem_shapes.analysis import Grid, Snapshot, coarse_grain, gaussian, lucy, particle_average
from dem_shapes.errors import InvalidParameterError

SURFACE = {1: lambda r: 2.0, 2: lambda r: 2 * np.pi * r, 3: lambda r: 4 * np.pi * r**2}


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("make", [gaussian, lucy])
def test_kernels_are_normalised_with_width_as_std(make, dim):
    k = make(0.7, dim)
    total = quad(lambda r: k(np.array(r)) * SURFACE[dim](r), 0, k.radius, epsabs=0, limit=200)[0]
    assert total == pytest.approx(1.0, abs=1e-10)
    var = quad(lambda r: r**2 / dim * k(np.array(r)) * SURFACE[dim](r), 0, k.radius, limit=200)[0]
    if make is lucy:  # the width is the per-coordinate standard deviation
        assert var == pytest.approx(0.49, rel=1e-10)
    else:  # the cut-off removes a little of the tails
        assert 0.9 * 0.49 < var < 0.49
    assert k(np.array(k.radius * 1.0001)) == 0.0


def blob(rng, n=150, lo=0.35, hi=0.65):
    pos = rng.uniform(lo, hi, (n, 3))
    return pos, rng.normal(size=(n, 3)), rng.uniform(1.0, 3.0, n)


# With the analytic normalisation the node sum converges to the mass as h shrinks. The Gaussian
# cut at 3 w jumps by exp(-4.5) of its peak at the cut-off, so a node sum over a grid converges
# only like h^1.5 (lattice points in a ball): measured 8e-6..1e-5 relative at h = w/3..w/5 in
# 3-D. Lucy is C2 at its cut-off (measured 1e-7..1e-9), and so is, to 1e-6, a Gaussian cut at
# 5 w (jump exp(-12.5)). The discrete normalisation (default) is exact on any grid.
MASS_CASES = [
    ("lucy", 3.0, "analytic", 1e-6),
    ("gaussian", 5.0, "analytic", 1e-6),
    ("gaussian", 3.0, "analytic", 5e-5),
    ("gaussian", 3.0, "discrete", 1e-12),
    ("lucy", 3.0, "discrete", 1e-12),
]


@pytest.mark.parametrize("kernel,cutoff,norm,tol", MASS_CASES)
def test_density_integrates_to_mass_3d(rng, kernel, cutoff, norm, tol):
    pos, vel, m = blob(rng)
    w = 0.04
    g = Grid.regular((0, 0, 0), (1, 1, 1), (76, 76, 76))  # h = w / 3
    f = coarse_grain(g, Snapshot(pos, vel, m), kernel, width=w, cutoff=cutoff, normalise=norm)
    assert f.total_mass() == pytest.approx(m.sum(), rel=tol)
    # and the momentum to the total momentum
    p = f.momentum.reshape(-1, 3).sum(0) * g.cell_volume
    scale = np.sum(m * np.linalg.norm(vel, axis=1))
    np.testing.assert_allclose(p, (m[:, None] * vel).sum(0), rtol=0, atol=tol * scale)


@pytest.mark.parametrize("kernel,cutoff,norm,tol", MASS_CASES)
def test_density_integrates_to_mass_averaged_over_y(rng, kernel, cutoff, norm, tol):
    pos, vel, m = blob(rng, n=400)
    g = Grid.regular((0, 0), (1, 1), (201, 201), dims=(0, 2), depth=0.3)  # h = w / 4
    f = coarse_grain(g, Snapshot(pos, vel, m), kernel, width=0.02, cutoff=cutoff, normalise=norm)
    assert f.total_mass() == pytest.approx(m.sum(), rel=tol)
    assert f.density.shape == (201, 201)


def test_discrete_normalisation_is_exact_on_a_coarse_grid(rng):
    """h = w: the analytic node sum is off by percent, the discrete one holds the mass exactly;
    a source near the grid's edge loses what falls off the grid in both (it is not inflated)."""
    pos, vel, m = blob(rng, n=50)
    g = Grid.regular((0, 0, 0), (1, 1, 1), (26, 26, 26))  # h = 0.04 = w
    fa = coarse_grain(g, Snapshot(pos, vel, m), "gaussian", width=0.04, normalise="analytic")
    fd = coarse_grain(g, Snapshot(pos, vel, m), "gaussian", width=0.04)
    assert fd.total_mass() == pytest.approx(m.sum(), rel=1e-12)
    assert abs(fa.total_mass() / m.sum() - 1) > 1e-9  # the analytic one is not exact here
    edge = np.array([[0.0, 0.5, 0.5]])  # on the x = 0 face: about half off the grid
    fe = coarse_grain(g, Snapshot(edge, np.zeros((1, 3)), np.ones(1)), "lucy", width=0.04)
    assert 0.5 < fe.total_mass() < 0.75  # x >= 0 nodes: half the kernel plus the x = 0 plane


def test_normalise_is_checked(rng):
    pos, vel, m = blob(rng, n=5)
    g = Grid.regular((0, 0, 0), (1, 1, 1), (5, 5, 5))
    with pytest.raises(InvalidParameterError, match="normalise"):
        coarse_grain(g, Snapshot(pos, vel, m), "lucy", width=0.2, normalise="exact")


def test_uniform_motion_has_no_kinetic_stress(rng):
    pos, _, m = blob(rng)
    u = np.array([0.3, -1.2, 2.0])
    g = Grid.regular((0.2, 0.2, 0.2), (0.8, 0.8, 0.8), (25, 25, 25))
    f = coarse_grain(g, Snapshot(pos, np.tile(u, (pos.shape[0], 1)), m), "lucy", width=0.05)
    filled = f.density > 1e-8 * f.density.max()
    np.testing.assert_allclose(f.velocity[filled], np.broadcast_to(u, f.velocity[filled].shape))
    scale = f.density.max() * u @ u
    assert np.max(np.abs(f.kinetic_stress)) < 1e-12 * scale
    assert np.all(f.velocity[f.density == 0] == 0)


def test_kinetic_stress_of_opposite_velocities():
    # two equal particles at one point moving +-u: V = 0 and sigma_k = -2 m u u phi
    x = np.array([[0.5, 0.5, 0.5]] * 2)
    u = np.array([1.0, 2.0, 0.5])
    g = Grid.regular((0.3, 0.3, 0.3), (0.7, 0.7, 0.7), (9, 9, 9))
    f = coarse_grain(
        g,
        Snapshot(x, np.array([u, -u]), np.array([2.0, 2.0])),
        "gaussian",
        width=0.09,
        normalise="analytic",  # compared with the continuum kernel below
    )
    phi = gaussian(0.09)(np.linalg.norm(g.nodes() - x[0], axis=-1))
    np.testing.assert_allclose(f.velocity, 0, atol=1e-15)
    expect = -2 * 2.0 * np.outer(u, u) * phi[..., None, None]
    np.testing.assert_allclose(f.kinetic_stress, expect, rtol=1e-12, atol=1e-12 * abs(expect).max())


def random_overlapping_spheres(rng, n=120, r=0.03, tangential=0.0):
    pos = rng.uniform(0.35, 0.65, (n, 3))
    d = np.linalg.norm(pos[:, None] - pos[None], axis=-1)
    i, j = np.nonzero(np.triu(d < 2 * r, 1))
    nrm = (pos[j] - pos[i]) / d[i, j, None]  # from i towards j
    overlap = 2 * r - d[i, j]
    force = -(1e4 * overlap**1.5)[:, None] * nrm  # repulsive, on i
    if tangential:
        t = np.cross(nrm, rng.normal(size=nrm.shape))
        force = force + tangential * np.linalg.norm(force, axis=1, keepdims=True) * t
    # every particle below z = 0.4 also touches a floor at z = pos_z - r
    low = np.flatnonzero(pos[:, 2] < 0.4)
    pt = np.r_[0.5 * (pos[i] + pos[j]), pos[low] - [0, 0, r]]
    fw = np.zeros((low.size, 3))
    fw[:, 2] = 1.0
    c = {
        "i": np.r_[i, low],
        "j": np.r_[j, -np.ones(low.size, dtype=int)],
        "point": pt,
        "force": np.r_[force, fw],
    }
    return pos, c


@pytest.mark.parametrize("kernel", ["gaussian", "lucy"])
def test_frictionless_stress_is_symmetric(rng, kernel):
    pos, c = random_overlapping_spheres(rng)
    assert c["i"].size > 50
    snap = Snapshot(pos, np.zeros_like(pos), np.ones(pos.shape[0]), c)
    g = Grid.regular((0.3, 0.3, 0.3), (0.7, 0.7, 0.7), (17, 17, 17))
    s = coarse_grain(g, snap, kernel, width=0.03).stress
    scale = np.abs(s).max()
    assert scale > 0
    assert np.max(np.abs(s - np.swapaxes(s, -1, -2))) < 1e-12 * scale
    # control: tangential forces make it asymmetric
    pos, c = random_overlapping_spheres(np.random.default_rng(1), tangential=0.3)
    s = coarse_grain(g, Snapshot(pos, 0 * pos, np.ones(len(pos)), c), kernel, width=0.03).stress
    assert np.max(np.abs(s - np.swapaxes(s, -1, -2))) > 1e-3 * np.abs(s).max()


def test_integrated_contact_stress_is_the_sum_of_f_b(rng):
    # int sigma_c dV = -sum f (x) b exactly, including wall contacts through their point
    pos, c = random_overlapping_spheres(rng)
    snap = Snapshot(pos, np.zeros_like(pos), np.ones(pos.shape[0]), c)
    g = Grid.regular((0.2, 0.2, 0.2), (0.8, 0.8, 0.8), (73, 73, 73))
    s = coarse_grain(g, snap, "lucy", width=0.025).contact_stress
    end = np.where((c["j"] >= 0)[:, None], pos[np.maximum(c["j"], 0)], c["point"])
    b = pos[c["i"]] - end
    expect = -np.einsum("ca,cb->ab", c["force"], b)
    np.testing.assert_allclose(s.sum(axis=(0, 1, 2)) * g.cell_volume, expect, rtol=1e-6)


def lattice_under_lid(nx=12, ny=12, nz=10, d=2e-3, m=1e-5, g=9.81, lid=5e3):
    """Simple cubic column lattice resting on a floor at z = 0 under a lid of pressure ``lid``:
    each column carries the lid force P d^2 plus the weight of the spheres above."""
    ix, iy, iz = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = np.c_[ix.ravel(), iy.ravel(), iz.ravel()] * d + d / 2
    idx = np.arange(pos.shape[0]).reshape(nx, ny, nz)
    lower, upper = idx[:, :, :-1].ravel(), idx[:, :, 1:].ravel()
    above = nz - 1 - iz[:, :, :-1].ravel()  # spheres above the contact
    load = lid * d**2 + above * m * g
    fz_pp = -load  # the upper sphere pushes the lower one down
    bottom, top = idx[:, :, 0].ravel(), idx[:, :, -1].ravel()
    c = {
        "i": np.r_[lower, bottom, top],
        "j": np.r_[upper, -np.ones(2 * bottom.size, dtype=int)],
        "point": np.r_[
            0.5 * (pos[lower] + pos[upper]), pos[bottom] - [0, 0, d / 2], pos[top] + [0, 0, d / 2]
        ],
        "force": np.zeros((lower.size + 2 * bottom.size, 3)),
    }
    c["force"][:, 2] = np.r_[
        fz_pp, np.full(bottom.size, lid * d**2 + nz * m * g), np.full(top.size, -lid * d**2)
    ]
    # equilibrium of every particle (weight included)
    net = np.zeros((pos.shape[0], 3))
    np.add.at(net, c["i"], c["force"])
    np.add.at(net, c["j"][c["j"] >= 0], -c["force"][c["j"] >= 0])
    net[:, 2] -= m * g
    assert np.max(np.abs(net)) < 1e-12 * lid * d**2
    return pos, c, m


@pytest.mark.parametrize("kernel", ["gaussian", "lucy"])
@pytest.mark.parametrize("averaged", [True, False])
def test_lattice_under_lid_vertical_stress(kernel, averaged):
    d, nz, lid, gz = 2e-3, 10, 5e3, 9.81
    pos, c, m = lattice_under_lid(d=d, nz=nz, lid=lid, g=gz)
    snap = Snapshot(pos, np.zeros_like(pos), np.full(pos.shape[0], m), c)
    z = np.linspace(3.5 * d, 6.5 * d, 7)  # more than 3 w from floor and lid
    if averaged:  # x-z grid, averaged over the 12 d deep lattice
        g = Grid.regular((5.5 * d, z[0]), (6.5 * d, z[-1]), (3, 7), dims=(0, 2), depth=12 * d)
    else:
        g = Grid.regular((5.5 * d, 5.5 * d, z[0]), (6.5 * d, 6.5 * d, z[-1]), (3, 3, 7))
    f = coarse_grain(g, snap, kernel, width=d)
    s = f.stress
    rho_b = m / d**3
    expect = -(lid + rho_b * gz * (nz * d - z))  # tension positive: compression is negative
    szz = s[..., 2, 2]
    np.testing.assert_allclose(szz, np.broadcast_to(expect, szz.shape), rtol=1e-2)
    assert np.max(np.abs(s[..., 0, 0])) < 1e-12 * lid
    # the lattice sum of the cut Gaussian ripples by ~1.4 % in 3-D (its jump at the cut-off)
    np.testing.assert_allclose(f.density, rho_b, rtol=2e-2 if kernel == "gaussian" else 1e-3)


def test_periodic_branch_uses_minimum_image():
    L = 0.1
    pos = np.array([[0.5, 0.005, 0.5], [0.5, 0.095, 0.5]])  # 1 cm apart through the boundary
    c = {"i": [0], "j": [1], "point": np.zeros((1, 3)), "force": [[0.0, 2.0, 0.0]]}
    g = Grid.regular((0.4, 0.4), (0.6, 0.6), (41, 41), dims=(0, 2), depth=L)
    s = coarse_grain(
        g,
        Snapshot(pos, 0 * pos, np.ones(2), c),
        "gaussian",
        width=0.0213,
        periodic=(None, L, None),
        normalise="analytic",  # compared with the continuum kernel below
    )
    # image of particle 1 at y = -0.005: b = (0, 0.01, 0), sigma_yy = -2 * 0.01 * phi_2d / L
    phi = gaussian(0.0213, 2)(np.linalg.norm(g.nodes() - [0.5, 0.5], axis=-1))
    np.testing.assert_allclose(s.contact_stress[..., 1, 1], -2 * 0.01 * phi / L, rtol=1e-12)


def test_time_average(rng):
    pos, vel, m = blob(rng, n=50)
    g = Grid.regular((0.3, 0.3, 0.3), (0.7, 0.7, 0.7), (9, 9, 9))
    a = coarse_grain(g, Snapshot(pos, vel, m), "lucy", width=0.05)
    b = coarse_grain(g, Snapshot(pos + 0.02, -vel, m), "lucy", width=0.05)
    ab = coarse_grain(g, [Snapshot(pos, vel, m), Snapshot(pos + 0.02, -vel, m)], "lucy", width=0.05)
    np.testing.assert_allclose(ab.density, 0.5 * (a.density + b.density))
    np.testing.assert_allclose(ab.momentum, 0.5 * (a.momentum + b.momentum))
    assert ab.n_snapshots == 2


def test_bad_input(rng):
    pos, vel, m = blob(rng, n=5)
    g = Grid.regular((0, 0, 0), (1, 1, 1), (3, 3, 3))
    with pytest.raises(InvalidParameterError, match="width"):
        coarse_grain(g, Snapshot(pos, vel, m), "gaussian")
    with pytest.raises(InvalidParameterError, match="kernel"):
        coarse_grain(g, Snapshot(pos, vel, m), "box", width=0.1)
    with pytest.raises(InvalidParameterError, match="masses"):
        coarse_grain(g, Snapshot(pos, vel, m[:3]), "lucy", width=0.1)
    with pytest.raises(InvalidParameterError, match="depth"):
        Grid.regular((0, 0), (1, 1), (3, 3), dims=(0, 2))
    with pytest.raises(InvalidParameterError, match="dims"):
        Grid.regular((0, 0), (1, 1), (3, 3), dims=(0, 0), depth=1.0)
    with pytest.raises(InvalidParameterError, match="contacts"):
        bad = {"i": [0], "j": [99], "point": np.zeros((1, 3)), "force": np.zeros((1, 3))}
        coarse_grain(g, Snapshot(pos, vel, m, bad), "lucy", width=0.1)


def test_snapshot_from_engine_world(study_world):
    # overlapping spheres on a floor, forces from the engine: the coarse-grained contact stress
    # integrates to -sum f (x) b over the engine's own contact list, and with fresh contacts
    # (no tangential history yet) the forces are normal, so the stress is symmetric
    w, mp, mw = study_world()
    s = w.add_shape(ds.Sphere(1e-3))
    pos = [[0, 0, 0.9e-3], [1.9e-3, 0, 0.95e-3], [0.9e-3, 0.2e-3, 2.6e-3]]
    with pytest.warns(ds.OverlapWarning, match="3 pairs"):  # 10 % deep, on purpose
        w.add_particles(s, mp, pos)
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    w.compute_forces()
    snap = Snapshot.from_world(w)
    c = snap.contacts
    assert set(c["j"].tolist()) >= {-1} and np.sum(c["j"] >= 0) >= 2
    g = Grid.regular((-4e-3, -3e-3, -3e-3), (6e-3, 3e-3, 6e-3), (51, 31, 46))
    f = coarse_grain(g, snap, "lucy", width=0.6e-3)
    p = np.asarray(w.positions)
    end = np.where((c["j"] >= 0)[:, None], p[np.maximum(c["j"], 0)], c["point"])
    expect = -np.einsum("ca,cb->ab", c["force"], p[c["i"]] - end)
    total = f.contact_stress.sum(axis=(0, 1, 2)) * g.cell_volume
    np.testing.assert_allclose(total, expect, rtol=1e-5, atol=1e-6 * np.abs(expect).max())
    s = f.stress
    assert np.max(np.abs(s - np.swapaxes(s, -1, -2))) < 1e-10 * np.abs(s).max()
    assert f.total_mass() == pytest.approx(np.sum(w.masses), rel=1e-5)


def test_particle_average(rng):
    pos, _, m = blob(rng, n=60)
    g = Grid.regular((0.3, 0.3), (0.7, 0.7), (21, 21), dims=(0, 2), depth=0.3)
    const = particle_average(g, pos, m, np.full(60, 2.5), "lucy", width=0.05)
    filled = const != 0
    assert filled.sum() > 100
    np.testing.assert_allclose(const[filled], 2.5)
    # two particles: the weights are m phi, by hand
    two = np.array([[0.5, 0.0, 0.5], [0.52, 0.1, 0.5]])
    val = particle_average(
        g, two, np.array([1.0, 3.0]), np.array([[1.0, 0], [0, 1]]), "gaussian", width=0.05
    )
    k = gaussian(0.05, 2)
    w1 = k(np.linalg.norm(g.nodes() - [0.5, 0.5], axis=-1))
    w2 = 3 * k(np.linalg.norm(g.nodes() - [0.52, 0.5], axis=-1))
    some = (w1 + w2) > 0
    np.testing.assert_allclose(val[some, 0], w1[some] / (w1 + w2)[some])
    np.testing.assert_allclose(val[some, 1], w2[some] / (w1 + w2)[some])
    assert np.all(val[~some] == 0)


def test_kernel_wraps_along_a_periodic_grid_axis():
    # a simple cubic lattice filling a box periodic in x: the density is uniform up to the box's
    # ends in x only if the kernel wraps; without periodic, the ends see about half the mass
    d, nx = 1e-3, 12
    L = nx * d
    ax = (np.arange(nx) + 0.5) * d
    pos = np.stack(np.meshgrid(ax, ax, ax, indexing="ij"), axis=-1).reshape(-1, 3)
    snap = Snapshot(pos, np.zeros_like(pos), np.ones(pos.shape[0]))
    g = Grid.regular((0.0, 0.5 * L), (L, 0.5 * L + d), (13, 2), dims=(0, 2), depth=L)
    wrapped = coarse_grain(g, snap, "lucy", width=1.5 * d, periodic=(L, None, None))
    np.testing.assert_allclose(wrapped.density, 1.0 / d**3, rtol=1e-3)
    plain = coarse_grain(g, snap, "lucy", width=1.5 * d)
    assert plain.density[0, 0] < 0.6 / d**3
