"""The World API: bulk numpy state, contact records, conservation in a free collision."""

import threading
import time

import numpy as np
import pytest

import dem_shapes as ds


def test_state_round_trips_as_numpy(study_world):
    w, mp, mw = study_world()
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 4))
    pos = np.array([[0, 0, 0], [5e-3, 0, 0], [0, 5e-3, 0]], dtype=float)
    ids = w.add_particles(sid, mp, pos)
    assert ids.tolist() == [0, 1, 2]
    np.testing.assert_array_equal(w.positions, pos)
    q = np.array([[np.cos(0.2), 0, 0, np.sin(0.2)]] * 3)
    w.set_quaternions(ids, q)
    np.testing.assert_allclose(w.quaternions, q)
    w.set_velocities([1], [[1.0, 2.0, 3.0]])
    assert w.velocities[1].tolist() == [1.0, 2.0, 3.0]
    assert w.masses == pytest.approx(4100 * ds.Superquadric.cube(1e-3, 4).volume)
    assert w.positions.flags.owndata or w.positions.base is not None


def test_head_on_sq_collision_conserves_momentum_and_reports_contacts(study_world):
    w, mp, mw = study_world()
    w.set_pair(mp, mp, 1.0, 0.0)  # elastic, frictionless
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 6))
    w.add_particles(
        sid, mp, [[-1.001e-3, 0, 0], [1.001e-3, 0, 0]], velocities=[[0.05, 0, 0], [-0.05, 0, 0]]
    )
    p0 = (w.masses[:, None] * w.velocities).sum(axis=0)
    e0 = w.kinetic_energy()
    saw = False
    for _ in range(400):
        w.step(1)
        c = w.contacts()
        if c["i"].size:
            saw = True
            assert c["i"][0] == 0 and c["j"][0] == 1 and c["wall"][0] == -1
            np.testing.assert_allclose(np.abs(c["normal"][0]), [1, 0, 0], atol=1e-9)
            assert c["force"][0, 0] < 0  # particle 0 is pushed back
            assert c["iterations"][0] >= 0 and not c["fallback"][0]
    assert saw
    p1 = (w.masses[:, None] * w.velocities).sum(axis=0)
    np.testing.assert_allclose(p1, p0, atol=1e-15)
    assert w.kinetic_energy() == pytest.approx(e0, rel=1e-3)
    np.testing.assert_allclose(w.velocities[:, 0], [-0.05, 0.05], rtol=1e-3)


def test_step_releases_the_gil(study_world):
    w, mp, mw = study_world()
    sid = w.add_shape(ds.MultiSphere.cube(3, 2e-3))
    grid = np.stack(np.meshgrid(*[np.arange(6) * 2.1e-3] * 3, indexing="ij"), -1).reshape(-1, 3)
    w.add_particles(sid, mp, grid)
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    t0 = time.perf_counter()
    w.step(300)
    t1 = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    # A held GIL would freeze the ticker for the whole call.
    assert t1 - t0 < 0.05 or len(during) >= 3


def test_world_signature_and_docstrings_are_readable():
    """help(World) shows a real gravity default, and every method a user calls says what it
    does (these had neither)."""
    import inspect

    sig = inspect.signature(ds.World)
    assert list(sig.parameters) == ["dt", "gravity", "time_step"]
    assert sig.parameters["gravity"].default == (0.0, 0.0, 0.0)
    assert sig.parameters["time_step"].default == "warn"
    assert "Ellipsis" not in str(sig) and "..." not in str(sig)
    w = ds.World(dt=1e-5, gravity=[0.0, 0.0, -9.81])
    assert w.gravity == [0.0, 0.0, -9.81] and w.dt == 1e-5
    assert ds.World(1e-5).gravity == [0.0, 0.0, 0.0]
    assert ds.World(1e-5).time_step == "warn"
    for name in (
        "add_shape",
        "add_particles",
        "set_positions",
        "set_velocities",
        "kinetic_energy",
        "clear_periodic",
        "remove_wall_servo",
    ):
        doc = getattr(ds.World, name).__doc__
        assert doc and len(doc.split()) >= 6, name


def _oblique_sq_collision(study_world, method):
    """Two SQ(N6) cubes, one turned, meeting off-centre: the velocities and spins after."""
    w, mp, _ = study_world()
    w.set_contact_method(method)
    w.set_pair(mp, mp, 0.8, 0.3)
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 6))
    half = np.sin(0.3) * np.array([0.0, 0.6, 0.8])
    w.add_particles(
        sid,
        mp,
        [[-1.3e-3, 0, 0], [1.3e-3, 0.4e-3, 0]],
        velocities=[[0.05, 0, 0], [-0.05, 0, 0]],
        quaternions=[[1, 0, 0, 0], [np.cos(0.3), *half]],
    )
    w.step(3000)
    assert w.contacts()["i"].size == 0  # apart again
    return w.velocities.copy(), w.angular_velocities.copy()


def test_tracked_contact_method_follows_the_full_solve(study_world):
    """The tracked method (the default) against the full solve every step, the reference: an
    oblique, spinning collision of two cubes ends the same to 1e-4 of the impact speed. The two
    differ by more than the solve's tolerance because the tracked method takes the radius of
    curvature at the radial projection of its start point, not at the surface points: an
    O(overlap / size) difference in the radius where it is below its cap (edges, corners)."""
    v_t, w_t = _oblique_sq_collision(study_world, "tracked")
    v_m, w_m = _oblique_sq_collision(study_world, "midway")
    assert np.abs(w_m).max() > 1.0  # the collision does spin them
    np.testing.assert_allclose(v_t, v_m, rtol=0, atol=1e-4 * 0.05)
    np.testing.assert_allclose(w_t, w_m, rtol=0, atol=1e-3 * np.abs(w_m).max())


def test_contact_method_is_checked_and_kept_across_a_checkpoint(study_world, tmp_path):
    w, _, _ = study_world()
    assert w.config()["contact_method"] == "tracked"
    with pytest.raises(ds.InvalidParameterError) as e:
        w.set_contact_method("fastest")
    assert e.value.parameter == "method"
    with pytest.raises(ds.InvalidParameterError) as e:
        w.set_contact_method("tracked", tolerance=0.5)
    assert e.value.parameter == "tolerance"
    w.set_contact_method("midway")
    w.save_checkpoint(tmp_path / "w.ckpt")
    other, _, _ = study_world()
    other.set_contact_method("midway")
    other.load_checkpoint(tmp_path / "w.ckpt")
    assert other.config()["contact_method"] == "midway"
