"""The time-step policy (``World.time_step``): a step above the stable limit (20 % of the
Rayleigh time, or the contacts' stability limit) is warned about with the suggested value
("warn"), refused ("refuse"), lowered ("adaptive") or taken as given ("fixed"); the study's
2e-6 s passes silently."""

import math
import warnings

import numpy as np
import pytest
from rayleigh_reference import loaded_cluster, rayleigh_time

import dem_shapes as ds


def _sci(x):
    """``x`` as the engine's messages write it (Rust's ``{:.3e}``: 1.387e-5)."""
    m, e = f"{x:.3e}".split("e")
    return f"{m}e{int(e)}"


def _world(dt, time_step="warn"):
    w = ds.World(dt=dt, time_step=time_step)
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
    with pytest.warns(ds.TimeStepWarning, match=_sci(0.2 * t_r)):
        w.step(1)
    assert w.check_time_step() == pytest.approx(0.2 * t_r, rel=1e-12)


def test_too_large_time_step_can_be_refused():
    w = _world(1e-3, "refuse")
    assert w.time_step == "refuse"
    with pytest.raises(ds.InvalidParameterError, match="dt") as e:
        w.run(5)
    assert e.value.parameter == "dt"
    assert w.steps == 0
    w.time_step = "warn"  # the same world, warned instead
    with pytest.warns(ds.TimeStepWarning, match="Rayleigh"):
        w.step(1)
    assert w.steps == 1


def test_adaptive_step_starts_below_the_rayleigh_bound_and_fixed_takes_dt_as_given():
    t_r = rayleigh_time(1e-3)
    w = _world(1e-3, "adaptive")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.step(0)
    assert w.dt == pytest.approx(0.9 * 0.2 * t_r, rel=1e-12)
    assert w.steps == 0
    small = _world(1e-6, "adaptive")  # below the start: dt is the largest step, kept
    small.step(0)
    assert small.dt == 1e-6
    fixed = _world(1e-3, "fixed")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fixed.step(3)
    assert fixed.dt == 1e-3 and fixed.steps == 3
    assert fixed.last_limit_check is None  # nothing checked
    with pytest.raises(ds.InvalidParameterError, match="time_step"):
        ds.World(dt=1e-6, time_step="auto")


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
    assert w.last_limit_check == (20_000, dt, pytest.approx(limit, rel=1e-12))
    ke0 = w.kinetic_energy()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        w.step(2000)
    assert not w.kinetic_energy() < 1e3 * max(ke0, 1e-18)  # energy from nowhere (or NaN)
    r = loaded_cluster(dt)
    r.time_step = "refuse"
    with pytest.raises(ds.InvalidParameterError, match="stability limit"):
        r.step(1)
    assert r.steps == 20_000  # refused before the step
    # Below the limit: silent, and the cluster stays at rest.
    ok = loaded_cluster(0.8 * limit)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok.step(2000)
    assert ok.kinetic_energy() < 1e-12


def test_adaptive_step_lowers_dt_where_the_contacts_limit_binds():
    """The loaded cluster of the test above at the same step, with the adaptive policy: the
    check at world step 20 000 lowers dt to 0.7 x the limit, without a warning, once; the
    cluster stays at rest (at the given step it gains energy x1000 in 2000 steps) and the
    record holds the lowering and dt / limit before it."""
    probe = loaded_cluster(2e-7)
    limit = probe.dt_limit()
    dt = 0.9 * probe.suggested_dt()
    assert dt > 1.2 * limit
    w = loaded_cluster(dt)
    w.time_step = "adaptive"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.step(2000)
    assert w.dt == pytest.approx(0.7 * limit, rel=1e-12)
    rec = w.time_step_record()
    assert rec["changes"].shape == (1, 2)
    assert rec["changes"][0, 0] == pytest.approx(20_000 * 2e-7, rel=1e-9)  # at the first check
    assert rec["changes"][0, 1] == w.dt
    assert rec["ratio_max"] == pytest.approx(dt / limit, rel=1e-9)
    assert rec["last_check"][0] == 21_000  # the one at 22 000 comes before the next step
    assert w.kinetic_energy() < 1e-12
    w.reset_time_step_record(w.steps)
    rec = w.time_step_record()
    assert rec["ratio_since"] == 22_000 and rec["changes"].shape == (0, 2)
    assert np.isnan(rec["ratio_max"])


def test_fixed_step_above_the_contacts_limit_gives_no_warning():
    probe = loaded_cluster(2e-7)
    dt = 0.9 * probe.suggested_dt()
    assert dt > 1.2 * probe.dt_limit()
    w = loaded_cluster(dt)
    w.time_step = "fixed"
    checked = w.last_limit_check
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w.step(2000)
    assert w.dt == dt
    assert w.last_limit_check == checked  # no check made
    assert w.time_step_record()["changes"].shape == (0, 2)
