"""A time step above the stable limit (20 % of the Rayleigh time) is warned about with the
suggested value, or refused on request; the study's 2e-6 s passes silently."""

import math
import warnings

import pytest

import dem_shapes as ds


def _world(dt):
    w = ds.World(dt=dt)
    mp, mw = ds.materials.setup(w)
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 8))
    w.add_particles(sid, mp, [[0, 0, 2e-3]])
    return w


def _rayleigh(shape):
    m = ds.materials.TABLE1
    r = (3 * shape.volume / (4 * math.pi)) ** (1 / 3)
    return (
        math.pi
        * r
        * math.sqrt(m.density / m.shear_modulus_particle)
        / (0.1631 * m.poisson + 0.8766)
    )


def test_study_time_step_is_accepted_silently():
    w = _world(2e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.run(10)
    assert w.check_time_step() is None


def test_too_large_time_step_warns_with_the_rayleigh_suggestion():
    t_r = _rayleigh(ds.Superquadric.cube(1e-3, 8))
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
