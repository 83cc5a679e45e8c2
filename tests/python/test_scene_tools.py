"""Periodic boundaries, random insertion and removal from Python."""

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import InvalidParameterError


def test_a_particle_crossing_the_period_wraps_and_unwraps(study_world):
    w, mp, _ = study_world(dt=1e-5)
    s = w.add_shape(ds.Sphere(1e-3))
    w.add_particles(s, mp, [[9.5e-3, 2e-3, 0.0]], velocities=[[1.0, 0.0, 0.0]])
    w.set_periodic(0, 0.0, 10e-3)
    assert w.periodic() == [(0.0, 10e-3), None, None]
    track = []
    for _ in range(1200):
        w.step(1)
        track.append(w.unwrapped_positions[0].copy())
        assert 0.0 <= w.positions[0, 0] < 10e-3
    track = np.array(track)
    # 12 mm of travel at 1 m/s from x = 9.5 mm (two crossings): unwrapped x is the line.
    np.testing.assert_allclose(track[:, 0], 9.5e-3 + 1e-5 * np.arange(1, 1201), rtol=1e-12)
    assert w.images[0, 0] == 2
    np.testing.assert_allclose(w.velocities[0], [1.0, 0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="period"):
        w.set_periodic(1, 0.0, 3e-3)
    with pytest.raises(InvalidParameterError, match="axis"):
        w.set_periodic(5, 0.0, 1.0)


def test_pair_across_the_boundary_feels_the_force_of_the_pair_inside(study_world):
    def forces(x0, periodic):
        w, mp, _ = study_world()
        s = w.add_shape(ds.Superquadric.cube(1e-3, 4))
        with pytest.warns(ds.OverlapWarning, match="1 pair"):  # 9 % deep, on purpose
            w.add_particles(s, mp, [[x0, 5e-3, 5e-3], [x0 + 1.9e-3, 5.2e-3, 5e-3]])
        if periodic:
            w.set_periodic(0, 0.0, 10e-3)
        w.compute_forces()
        return w.forces, w.contacts()

    f_in, c_in = forces(4e-3, False)
    f_x, c_x = forces(9.2e-3, True)
    assert len(c_in["i"]) == 1 and len(c_x["i"]) == 1
    np.testing.assert_allclose(f_x, f_in, rtol=1e-12, atol=1e-12 * np.abs(f_in).max())


def test_insertion_is_overlap_free_and_reproducible(study_world):
    lo, hi = (0.0, 0.0, 0.0), (12e-3, 12e-3, 12e-3)

    def fill(seed):
        w, mp, mw = study_world()
        s = w.add_shape(ds.Superquadric.cube(1e-3, 6))
        w.add_box(lo, hi, mw)
        ids = w.insert_random(s, mp, 40, ds.Region.box(lo, hi), seed=seed)
        return w, ids

    w, ids = fill(3)
    np.testing.assert_array_equal(ids, np.arange(40))
    w.compute_forces()
    assert len(w.contacts()["i"]) == 0  # no particle-particle and no wall contact
    assert ds.Region.box(lo, hi).contains(w.positions).all()
    w2, _ = fill(3)
    np.testing.assert_array_equal(w2.positions, w.positions)
    np.testing.assert_array_equal(w2.quaternions, w.quaternions)
    w3, _ = fill(4)
    assert not np.array_equal(w3.positions, w.positions)


def test_insertion_into_too_small_a_region_names_n(study_world):
    w, mp, _ = study_world()
    s = w.add_shape(ds.Sphere(1e-3))
    with pytest.raises(InvalidParameterError, match=r"n = 50.*only \d+ of 50"):
        w.insert_random(s, mp, 50, ds.Region.cylinder((0, 0), 3e-3, 0.0, 4e-3), max_attempts=200)
    assert w.n_particles == 0
    with pytest.raises(InvalidParameterError, match="region"):
        w.insert_random(s, mp, 1, ds.Region.half_space((0, 0, 0), (0, 0, 1)))
    with pytest.raises(InvalidParameterError, match="radius"):
        ds.Region.cylinder((0, 0), -1.0, 0.0, 1.0)


def test_removal_keeps_ids_and_logs_the_mass(study_world):
    w, mp, _ = study_world(dt=1.2e-5, gravity=(0.0, 0.0, -9.81))
    s = w.add_shape(ds.Sphere(1e-3))
    w.insert_random(s, mp, 30, ds.Region.box((0, 0, 0), (20e-3, 20e-3, 20e-3)), seed=1)
    m0 = w.total_mass
    above = w.positions[:, 2] > 10e-3
    kept_ids = w.ids[~above]
    n = w.remove_in_region(ds.Region.half_space((0, 0, 10e-3), (0, 0, 1)))
    assert n == above.sum() > 0
    np.testing.assert_array_equal(w.ids, kept_ids)
    assert w.remove_particles([0]) == 1
    with pytest.raises(InvalidParameterError, match="ids"):
        w.remove_particles([10_000])
    # Free fall (72 ms: 25 mm) through z = 0, where a rule removes every 5 steps.
    w.add_removal_rule(ds.Region.half_space((0, 0, 0), (0, 0, -1)), every=5)
    w.run(6000)
    log = w.removed_log()
    assert w.n_particles == 0
    assert log["count"].sum() == 30
    assert len(log["count"]) > 3  # the rule removed them over several events
    np.testing.assert_allclose(w.total_mass + w.removed_mass, m0, rtol=1e-14)
    np.testing.assert_allclose(log["mass"].sum(), w.removed_mass, rtol=1e-14)
    assert np.all(np.round(log["time"][2:] / w.dt) % 5 == 0)
    np.testing.assert_array_equal(np.sort(log["ids"]), np.arange(30))


@pytest.mark.parametrize("processes", [1, 2])
def test_a_failing_case_keeps_the_other_cases_results(processes):
    import math

    from dem_shapes.scenes._common import run_cases

    with pytest.raises(ds.CasesFailedError) as info:
        run_cases(math.sqrt, [4.0, -1.0, 9.0, "x"], processes=processes)
    err = info.value
    assert err.results == [2.0, None, 3.0, None]  # sqrt of the valid inputs, computed anyway
    assert sorted(err.errors) == [1, 3]
    assert isinstance(err.errors[1], ValueError) and isinstance(err.errors[3], TypeError)
    assert "2 of 4 cases failed" in str(err) and "case 1 (-1.0)" in str(err)
    assert run_cases(math.sqrt, [16.0, 25.0], processes=processes) == [4.0, 5.0]
    with pytest.raises(ValueError):  # one case: its own error, unwrapped
        run_cases(math.sqrt, [-4.0], processes=processes)


def test_a_single_case_runs_in_this_process_and_can_show_its_stage_bars():
    """One case (or processes = 1) runs here, whatever ``processes`` says, so a scene gives it
    its per-stage progress bars; several cases on several processes run in workers."""
    import os

    from dem_shapes.scenes._common import run_cases, runs_in_process

    assert run_cases(lambda _: os.getpid(), [0], processes=None) == [os.getpid()]
    assert runs_in_process(None, 1) and runs_in_process(1, 5) and runs_in_process(4, 1)
    assert not runs_in_process(2, 2)
