"""Effects chosen per scene, seen from Python."""

import numpy as np
import pytest

import dem_shapes as ds


def bed(w, mp, mw):
    sid = w.add_shape(ds.Superquadric.cube(1e-3, 4))
    pos = [[i * 1.9995e-3, 0, 0.9995e-3] for i in range(4)]
    w.add_particles(sid, mp, pos, velocities=[[0.01, 0, 0]] * 4)
    w.add_plane((0, 0, 0), (0, 0, 1), mw)


def test_frictionless_run_stores_no_tangential_history(study_world):
    w, mp, mw = study_world(gravity=(0, 0, -9.81))
    w.set_effects(tangential="none")
    bed(w, mp, mw)
    w.run(50)
    c = w.contacts()
    assert c["i"].size > 0
    assert "tangential_history" not in c
    assert w.history_sizes() == (0, 0)
    # The same bed with the history model keeps one spring per contact.
    w2, mp2, mw2 = study_world(gravity=(0, 0, -9.81))
    bed(w2, mp2, mw2)
    w2.run(50)
    c2 = w2.contacts()
    assert w2.history_sizes()[0] == c2["i"].size
    assert np.abs(c2["tangential_history"]).max() > 0


def test_effects_are_recorded_and_validated(study_world):
    w, mp, mw = study_world()
    w.set_effects(tangential="no_history", rolling="epsd", rolling_damping=0.2, rotation=True)
    e = w.effects()
    assert e == {
        "gravity": None,
        "tangential": "no_history",
        "rolling": "epsd",
        "rolling_damping": 0.2,
        "rotation": True,
        "ms_rule": "standard",
    }
    with pytest.raises(ValueError, match="rolling_damping"):
        w.set_effects(rolling="epsd", rolling_damping=-1)
    with pytest.raises(ValueError, match="tangential"):
        w.set_effects(tangential="sticky")
    with pytest.raises(ValueError, match="rolling_friction"):
        w.set_pair(mp, mw, 0.5, 0.4, rolling_friction=-0.1)


def test_parameters_for_switched_off_effects_warn(study_world):
    w, mp, mw = study_world()
    with pytest.warns(UserWarning, match="rolling_friction"):
        w.set_pair(mp, mw, 0.5, 0.45, rolling_friction=0.01)
    w.set_effects(tangential="none", rolling="cdt")
    with pytest.warns(UserWarning, match="tangential model is 'none'"):
        w.set_pair(mp, mp, 0.15, 0.56)
    with pytest.warns(UserWarning, match="rolling = 'none'"):
        w.set_effects(rolling="none")
