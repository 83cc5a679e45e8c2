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
