"""A time step above the stable limit (20 % of the Rayleigh time) is warned about with the
suggested value, or refused on request; the study's 2e-6 s passes silently."""

import math
import warnings

import numpy as np
import pytest
from rayleigh_reference import loaded_cluster, rayleigh_time

import dem_shapes as ds


def _world(dt):
    w = ds.World(dt=dt)
    mp, mw = ds.materials.setup(w)
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 8))
    w.add_particles(sid, mp, [[0, 0, 2e-3]])
    return w


def test_study_time_step_is_accepted_silently():
    w = _world(2e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.run(10)
    assert w.check_time_step() is None


def test_too_large_time_step_warns_with_the_rayleigh_suggestion():
    t_r = rayleigh_time(1e-3)  # a cube's half-edge
    assert _world(1e-6).rayleigh_time() == pytest.approx(t_r, rel=1e-12)
    w = _world(0.5 * t_r)
    with pytest.warns(ds.TimeStepWarning, match=f"{0.2 * t_r:.3e}"):
        w.step(1)
    assert w.check_time_step() == pytest.approx(0.2 * t_r, rel=1e-12)


def test_too_large_time_step_can_be_refused():
    w = _world(1e-3)
    w.refuse_unstable_dt = True
    with pytest.raises(ds.InvalidParameterError, match="dt"):
        w.run(5)
    assert w.steps == 0


def test_rayleigh_time_of_a_cluster_is_that_of_its_smallest_sphere():
    # A cluster's contacts are those of its spheres (radius d/4 = 0.5 mm for every study MS),
    # not of the sphere of its volume (1.0 mm for MS(8)): the stable step halves with it.
    w = ds.World(dt=1e-6)
    mp, _ = ds.materials.setup(w)
    ms = ds.MultiSphere.cube(2, 2e-3)
    w.add_particles(w.add_shape(ms), mp, [[0, 0, 2e-3]])
    assert w.rayleigh_time() == pytest.approx(rayleigh_time(0.5e-3), rel=1e-12)
    r_vol = (3 * ms.volume / (4 * math.pi)) ** (1 / 3)
    assert r_vol > 1.9 * 0.5e-3
    # a mixture: the smallest over the particles, whatever their order
    w.add_particles(w.add_shape(ds.Sphere(0.3e-3)), mp, [[0, 0, 6e-3]])
    assert w.rayleigh_time() == pytest.approx(rayleigh_time(0.3e-3), rel=1e-12)
    radii = np.array([0.5e-3, 0.2e-3, 0.4e-3])
    w2 = ds.World(dt=1e-6)
    mp2, _ = ds.materials.setup(w2)
    odd = ds.MultiSphere(np.array([[0, 0, 0], [0.6e-3, 0, 0], [0, 0.8e-3, 0]]), radii)
    w2.add_particles(w2.add_shape(odd), mp2, [[0, 0, 2e-3]])
    assert w2.rayleigh_time() == pytest.approx(rayleigh_time(0.2e-3), rel=1e-12)


def test_a_step_above_the_stability_limit_of_the_contacts_warns_though_rayleigh_passes():
    probe = loaded_cluster(2e-7)
    limit = probe.dt_limit()
    dt = 0.9 * probe.suggested_dt()  # silent for the Rayleigh check
    assert limit < 0.8 * dt, (limit, dt)  # the face's 16 damped contacts in parallel
    w = loaded_cluster(dt)
    assert w.check_time_step() is None
    with pytest.warns(ds.TimeStepWarning, match="stability limit"):
        w.step(1)
    ke0 = w.kinetic_energy()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        w.step(2000)
    assert not w.kinetic_energy() < 1e3 * max(ke0, 1e-18)  # energy from nowhere (or NaN)
    r = loaded_cluster(dt)
    r.refuse_unstable_dt = True
    with pytest.raises(ds.InvalidParameterError, match="stability limit"):
        r.step(1)
    # Below the limit: silent, and the cluster stays at rest.
    ok = loaded_cluster(0.8 * limit)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok.step(2000)
    assert ok.kinetic_energy() < 1e-12
