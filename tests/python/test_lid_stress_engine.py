"""Coarse-grained σ_zz of a real engine packing under the servo lid: far from floor and lid it is
the lid stress plus the overburden (static equilibrium of the slab above), within 5 %.

Spheres in a box periodic in x and y (no side walls, so no wall friction carries weight),
inserted at random, compressed by a servo lid at 10 kPa; time-averaged over the last snapshots."""

from __future__ import annotations

import numpy as np

import dem_shapes as ds
from dem_shapes import materials
from dem_shapes.analysis.coarse import Grid, Snapshot, coarse_grain


def test_servo_packing_vertical_stress_matches_lid_plus_overburden():
    d, L, H, sigma, g = 2e-3, 12e-3, 75e-3, 1e4, 9.81
    w = ds.World(dt=1e-5, gravity=(0.0, 0.0, -g))
    mp, mw = materials.setup(w)
    w.set_pair(mp, mp, 0.5, 0.5)
    w.set_pair(mp, mw, 0.5, 0.5)
    s = w.add_shape(ds.Sphere(d / 2))
    w.set_periodic(0, 0.0, L)
    w.set_periodic(1, 0.0, L)
    n = 500
    ids = w.insert_random(
        s, mp, n, ds.Region.box((0, 0, d / 2), (L, L, H - d / 2)), seed=3, max_attempts=20_000
    )
    assert ids.size == n
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    w.run(25_000)  # 0.25 s: poured under gravity
    top0 = float(w.positions[:, 2].max()) + 0.6 * d
    lid = w.add_plane((0, 0, top0), (0, 0, -1), mw)
    area = L * L
    kp = 2.0 / (area / d**2)
    w.set_wall_servo(lid, (0, 0, -1), kp=kp, v_max=0.05, target_force=sigma * area)
    w.run(20_000)  # 0.2 s: compressed and at rest
    snaps, lid_f, lid_z = [], [], []
    for _ in range(5):
        w.run(500)
        snaps.append(Snapshot.from_world(w))
        lid_f.append(w.wall_forces[lid, 2])
        lid_z.append(w.wall_positions[lid, 2])
    lid_stress = float(np.mean(lid_f)) / area
    assert abs(lid_stress - sigma) < 0.02 * sigma  # the servo holds its target
    top = float(np.mean(lid_z))
    width = d
    zs = np.linspace(3.5 * d, top - 3.5 * d, 5)  # more than 3 w from floor and lid
    assert zs[-1] - zs[0] > 2 * d
    grid = Grid.regular((0.0, zs[0]), (L, zs[-1]), (7, zs.size), dims=(0, 2), depth=L)
    f = coarse_grain(grid, snaps, "lucy", width=width, periodic=(L, L, None))
    szz = f.stress[..., 2, 2].mean(axis=0)  # average along x (homogeneous)
    # overburden at height z: weight of the particles whose centres lie above z, per area
    pos = np.asarray(w.positions)
    m = np.asarray(w.masses)
    over = np.array([m[pos[:, 2] > z].sum() * g / area for z in zs])
    expect = -(lid_stress + over)
    np.testing.assert_allclose(szz, expect, rtol=0.05)
