"""Initial overlaps: add_particles warns of particles placed deep inside one another or inside a
wall, refuses them when the world refuses unstable starts (adding nothing), and lets touching
placements pass; the engine's overlaps agree with the analytic ones."""

import warnings

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.errors import InvalidParameterError, OverlapWarning

R = 1e-3


def _req(shape):
    return (3 * shape.volume / (4 * np.pi)) ** (1 / 3)


def _deep_cases():
    """(label, shape, positions, analytic overlap or None, equivalent radius)."""
    e = 2e-3
    ms = ds.MultiSphere.cube(3, e)
    cube = ds.Superquadric.cube(R, 8)
    return [
        # 90 % of the radius overlapped: d = 2R − 0.9R.
        ("spheres", ds.Sphere(R), [[0, 0, 0], [1.1 * R, 0, 0]], 0.9 * R, R),
        ("sq cubes", cube, [[0, 0, 0], [0, 0, 0]], None, _req(cube)),
        # Sub-spheres of radius e/4 shifted by e/10 onto their twins.
        ("ms27", ms, [[0, 0, 0], [e / 10, 0, 0]], 0.4 * e, _req(ms)),
    ]


@pytest.mark.parametrize("case", _deep_cases(), ids=lambda c: c[0])
def test_deep_pairs_warn_with_the_worst_pair_and_the_fix(study_world, case):
    _, shape, pos, overlap, req = case
    w, mp, _ = study_world()
    sid = w.add_shape(shape)
    with pytest.warns(OverlapWarning) as rec:
        ids = w.add_particles(sid, mp, pos)
    assert ids.tolist() == [0, 1]
    msg = str(rec[0].message)
    assert msg.startswith("positions: 1 pair overlap")
    assert "positions[0] and positions[1]" in msg
    assert "insert_random" in msg
    found = w.initial_overlaps(0, 0.05)
    assert found["i"].tolist() == [0] and found["j"].tolist() == [1]
    assert found["wall"].tolist() == [-1]
    if overlap is None:  # coincident cubes: deeper than a half-length
        assert found["ratio"][0] > 0.5
    else:
        assert found["overlap"][0] == pytest.approx(overlap, rel=1e-9)
        assert found["ratio"][0] == pytest.approx(overlap / req, rel=1e-9)
    assert f"{found['ratio'][0]:.1%}" in msg


@pytest.mark.parametrize("case", _deep_cases(), ids=lambda c: c[0])
def test_deep_pairs_are_refused_and_the_world_is_unchanged(study_world, case):
    _, shape, pos, _, _ = case
    w, mp, mw = study_world()
    sid = w.add_shape(shape)
    w.add_particles(sid, mp, [[0, 0, 50e-3]])
    w.time_step = "refuse"
    before = (w.positions.copy(), w.ids.copy(), w.n_particles)
    with warnings.catch_warnings():
        warnings.simplefilter("error", OverlapWarning)
        with pytest.raises(InvalidParameterError, match="refused") as err:
            w.add_particles(sid, mp, pos)
    assert err.value.parameter == "positions"
    np.testing.assert_array_equal(w.positions, before[0])
    np.testing.assert_array_equal(w.ids, before[1])
    assert w.n_particles == before[2]
    # The next particle gets the next id: nothing of the refused call is left.
    w.add_particles(sid, mp, [[0, 0, 80e-3]])
    assert w.ids.tolist() == [0, 1]


def test_touching_spheres_pass_silently(study_world):
    w, mp, _ = study_world()
    sid = w.add_shape(ds.Sphere(R))
    d = 2 * R - 1e-4 * R
    with warnings.catch_warnings():
        warnings.simplefilter("error", OverlapWarning)
        w.add_particles(sid, mp, [[0, 0, 0], [d, 0, 0], [2 * d, 0, 0]])
    assert w.initial_overlaps(0, 0.05)["i"].size == 0
    # The engine sees the contacts, at r1 + r2 − d.
    seen = w.initial_overlaps(0, 0.0)
    assert seen["i"].tolist() == [0, 1] and seen["j"].tolist() == [1, 2]
    np.testing.assert_allclose(seen["overlap"], 2 * R - d, rtol=1e-6)


def test_a_particle_deep_in_a_wall_warns_and_is_refused(study_world):
    w, mp, mw = study_world()
    sid = w.add_shape(ds.Sphere(R))
    wall = w.add_plane((0, 0, 0), (0, 0, 1), mw)
    pos = [[0, 0, 5e-3], [0, 0, 0.4 * R]]
    with pytest.warns(
        OverlapWarning, match=f"1 particle-wall contact .* positions\\[1\\] and wall {wall}"
    ):
        w.add_particles(sid, mp, pos)
    found = w.initial_overlaps(0, 0.05)
    assert found["i"].tolist() == [1] and found["wall"].tolist() == [wall]
    assert found["j"].tolist() == [-1]
    assert found["overlap"][0] == pytest.approx(0.6 * R, rel=1e-12)
    w.time_step = "refuse"
    with pytest.raises(InvalidParameterError, match="wall"):
        w.add_particles(sid, mp, [[5e-3, 0, 0.1 * R]])
    assert w.n_particles == 2


def test_new_particles_are_checked_against_those_already_there(study_world):
    w, mp, _ = study_world()
    sid = w.add_shape(ds.Sphere(R))
    w.add_particles(sid, mp, [[0, 0, 0], [5e-3, 0, 0]])
    with pytest.warns(OverlapWarning, match=r"2 pairs .* particle 1 and positions\[1\]") as rec:
        w.add_particles(sid, mp, [[0, 1.5 * R, 0], [5e-3, 0.5 * R, 0]])
    assert len(rec) == 1
    found = w.candidate_overlaps(sid, mp, np.zeros((1, 3)))
    # Nothing added by the look; the deepest pair is the coincident one.
    assert w.n_particles == 4
    assert found["i"].tolist() == [0, 2] and found["j"].tolist() == [4, 4]
    assert found["overlap"][0] == pytest.approx(2 * R)


def test_pairs_across_a_periodic_boundary_warn(study_world):
    w, mp, _ = study_world()
    sid = w.add_shape(ds.Sphere(R))
    w.set_periodic(0, 0.0, 20e-3)
    with pytest.warns(OverlapWarning):
        w.add_particles(sid, mp, [[0.2 * R, 0, 0], [20e-3 - 0.8 * R, 0, 0]])
    assert w.initial_overlaps(0)["overlap"][0] == pytest.approx(R, rel=1e-9)


def test_an_invalid_shape_is_still_the_clear_id_error(study_world):
    w, mp, _ = study_world()
    with pytest.raises(InvalidParameterError, match="no such shape id"):
        w.add_particles(3, mp, [[0, 0, 0], [0, 0, 0]])
    assert w.n_particles == 0
