import numpy as np
import pytest

import dem_shapes as ds


@pytest.fixture
def study_world():
    """A world with the study's materials; returns (world, particle material, wall material)."""

    def make(dt=2e-6, gravity=(0.0, 0.0, 0.0)):
        w = ds.World(dt=dt, gravity=gravity)
        mp, mw = ds.materials.setup(w)
        return w, mp, mw

    return make


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture
def sq_pile():
    """A builder of a small SQ(N4) pile over a floor, lattice-filled up to ``top`` (m) with the
    fill's ``seed``, dt = 1e-5 s: a run with friction history to checkpoint and resume."""
    from dem_shapes.scenes import _bulk

    def make(top=12e-3, seed=5):
        w = ds.World(dt=1e-5, gravity=(0, 0, -9.81))
        mp, mw = ds.materials.setup(w)
        s = w.add_shape(ds.Superquadric.cube(1e-3, 4.0))
        r = np.random.default_rng(seed)
        pos = _bulk.lattice_fill((-4e-3, -4e-3, 0), (4e-3, 4e-3, top), 1.8e-3, r)
        _bulk.fill_world(w, s, mp, pos, r)
        w.add_plane((0, 0, 0), (0, 0, 1), mw)
        return w

    return make
