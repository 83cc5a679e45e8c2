"""Checkpoint and restart from Python: a resumed run is bit-identical to the one that never
stopped, and a bad checkpoint raises CheckpointError without touching the world."""

from __future__ import annotations

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes import materials
from dem_shapes.errors import CheckpointError, DemShapesError
from dem_shapes.shapes import study_shape


def _scene() -> ds.World:
    w = ds.World(dt=2e-6, gravity=(0.0, 0.0, -9.81))
    mp, mw = materials.setup(w)
    w.set_pair(mp, mp, 0.15, 0.56)
    w.set_pair(mp, mw, 0.5, 0.45)
    sq = w.add_shape(study_shape("SQ(N6)"))
    ms = w.add_shape(study_shape("MS(8)"))
    pts = [
        [x, y, z] for x in (1.1e-3, 3.12e-3) for y in (1.1e-3, 3.12e-3) for z in (0.995e-3, 2.99e-3)
    ]
    w.add_particles(sq, mp, pts[:4])
    w.add_particles(ms, mp, pts[4:])
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    plate = w.add_plane((0.099e-3, 0, 0), (1, 0, 0), mw)
    w.set_wall_motion(plate, table=np.array([[0.0, 1e-3, 0, 0, 0, 0, 0]]), axis_point=[0, 0, 0])
    return w


def _state(w: ds.World) -> list[np.ndarray]:
    return [w.positions, w.quaternions, w.velocities, w.angular_velocities, w.wall_positions]


def test_resumed_run_is_bit_identical(tmp_path):
    w = _scene()
    w.step(2000)
    assert w.stats()["contacts"] > 4
    path = tmp_path / "run.ckpt"
    w.save_checkpoint(path)
    w.step(2000)
    r = ds.World(dt=1e-3)
    r.load_checkpoint(str(path))
    assert r.n_particles == w.n_particles and r.dt == w.dt
    r.step(2000)
    assert r.time == w.time
    for a, b in zip(_state(r), _state(w), strict=True):
        assert np.array_equal(a, b)


def test_loading_keeps_the_worlds_time_step_policy_and_restarts_its_record(tmp_path):
    """The policy is how a world is driven, not saved state: a loaded world keeps its own, its
    record of checks starts at the loaded step, and an adaptive run resumed from the file
    checks at the same world steps as the one that never stopped."""
    w = _scene()
    w.time_step = "adaptive"
    w.step(2000)
    assert w.last_limit_check is not None and w.last_limit_check[0] == 1000
    path = tmp_path / "run.ckpt"
    w.save_checkpoint(path)
    fixed = ds.World(dt=1e-3, time_step="fixed")
    fixed.load_checkpoint(str(path))
    assert fixed.time_step == "fixed" and fixed.dt == w.dt
    rec = fixed.time_step_record()
    assert rec["ratio_since"] == 2000 and np.isnan(rec["ratio_max"])
    assert rec["changes"].shape == (0, 2) and rec["last_check"] is None
    r = ds.World(dt=1e-3, time_step="adaptive")
    r.load_checkpoint(str(path))
    r.step(2000)
    w.step(2000)
    assert r.last_limit_check == w.last_limit_check and r.last_limit_check[0] == 3000
    assert r.dt == w.dt
    for a, b in zip(_state(r), _state(w), strict=True):
        assert np.array_equal(a, b)


def test_bad_checkpoints_raise_and_leave_the_world_alone(tmp_path):
    w = _scene()
    w.step(100)
    path = tmp_path / "run.ckpt"
    w.save_checkpoint(path)
    data = path.read_bytes()
    before = _state(w)
    cases = {
        "truncated": data[: len(data) - 5],
        "checksum": data[:40] + bytes([data[40] ^ 1]) + data[41:],
        "header": b"not a checkpoint",
    }
    for word, blob in cases.items():
        bad = tmp_path / f"{word}.ckpt"
        bad.write_bytes(blob)
        with pytest.raises(CheckpointError, match=word):
            w.load_checkpoint(bad)
        for a, b in zip(before, _state(w), strict=True):
            assert np.array_equal(a, b)
    with pytest.raises(DemShapesError):
        w.load_checkpoint(tmp_path / "missing.ckpt")
