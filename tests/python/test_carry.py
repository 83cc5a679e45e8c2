"""scripts/carry.py: a run's last checkpoint, packed on one machine and unpacked on another,
resumes to the same bits as the run that never stopped; a records file naming the wrong engine
file is refused, and neither leaves a good file clobbered."""

from __future__ import annotations

import importlib.util
import re
import shutil
import tarfile
from functools import partial
from pathlib import Path

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.scenes import _bulk

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "carry.py"


def _carry():
    spec = importlib.util.spec_from_file_location("carry", SCRIPT)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_carried_checkpoint_resumes_bit_identically(tmp_path, sq_pile):
    carry = _carry()
    build = partial(sq_pile, 10e-3, 11)
    ref = build()
    _bulk.StageRunner(ref).run("fall", 2500, 500)
    assert ref.contacts()["i"].size > 0  # there are springs to carry

    here = tmp_path / "machine1" / "checkpoints"
    _bulk.StageRunner(build(), here / "case", every=500).run("fall", 1000, 500)
    packed = tmp_path / "case.tar.xz"
    carry.pack(here, packed)
    shutil.rmtree(tmp_path / "machine1")  # the first machine is gone

    there = tmp_path / "machine2" / "checkpoints"
    carry.unpack(packed, there)
    with pytest.raises(SystemExit, match="already"):
        carry.unpack(packed, there)  # would overwrite the run's records
    _, state = _bulk.checkpoint(str(there), "case", resume=True)
    assert state is not None
    w = build()
    _bulk.restore_world(w, there / "case", state)
    r = _bulk.StageRunner(w, there / "case", state=state)
    r.run("fall", 2500, 500)
    assert r.steps_run == 1500
    np.testing.assert_array_equal(w.positions, ref.positions)
    np.testing.assert_array_equal(w.velocities, ref.velocities)
    np.testing.assert_array_equal(w.angular_velocities, ref.angular_velocities)


def test_pack_refuses_records_that_name_another_step(tmp_path, sq_pile):
    carry = _carry()
    build = partial(sq_pile, 10e-3, 11)
    d = tmp_path / "checkpoints"
    w = build()
    _bulk.StageRunner(w, d / "case").run("fall", 200, 100)
    engine = next(d.glob("case.*.ckpt"))
    w.step(10)
    w.save_checkpoint(engine)  # the engine file now holds step 210, its records say 200
    out = tmp_path / "x.tar.xz"
    out.write_bytes(b"an earlier carry file")
    with pytest.raises(SystemExit, match="step 210"):
        carry.pack(d, out)
    assert out.read_bytes() == b"an earlier carry file"  # left as it was


def _land_checkpoint(w, path):
    """What a live run does at its next checkpoint: step on, write the new engine file and its
    records, delete the older engine file (``save_state``)."""
    state = _bulk.load_state(path)
    w.step(10)
    extra = {k: v for k, v in state.items() if k not in ("engine_file", "world_steps")}
    _bulk.save_state(path, w, **extra)


def _packed_step(carry, packed, there):
    """The step of the packed pair, after checking that the engine file is at the records' step."""
    carry.unpack(packed, there)
    _, state = _bulk.checkpoint(str(there), "case", resume=True)
    assert state is not None
    _bulk.restore_world(ds.World(dt=1e-5), there / "case", state)  # raises on a mismatch
    return int(state["world_steps"])


def test_pack_of_a_live_run_packs_a_matching_pair(tmp_path, sq_pile, monkeypatch):
    """A checkpoint that lands while the pair is being written to the carry file does not get
    into it: what was checked is what is packed."""
    carry = _carry()
    d = tmp_path / "checkpoints"
    w = sq_pile(10e-3, 11)
    _bulk.StageRunner(w, d / "case").run("fall", 200, 100)
    add = tarfile.TarFile.add
    landed = []

    def add_during_a_checkpoint(self, name, *args, **kwargs):
        if not landed:
            landed.append(True)
            _land_checkpoint(w, d / "case")
        return add(self, name, *args, **kwargs)

    monkeypatch.setattr(tarfile.TarFile, "add", add_during_a_checkpoint)
    packed = tmp_path / "case.tar.xz"
    carry.pack(d, packed)
    assert landed and int(_bulk.load_state(d / "case")["world_steps"]) == 210
    assert _packed_step(carry, packed, tmp_path / "there") == 200


def test_pack_takes_the_snapshot_again_when_a_checkpoint_lands_between_the_copies(
    tmp_path, sq_pile, monkeypatch
):
    carry = _carry()
    d = tmp_path / "checkpoints"
    w = sq_pile(10e-3, 11)
    _bulk.StageRunner(w, d / "case").run("fall", 200, 100)
    copy2 = shutil.copy2
    landed = []

    def copy_during_a_checkpoint(src, dst, *args, **kwargs):
        if str(src).endswith(".ckpt") and not landed:
            landed.append(True)
            _land_checkpoint(w, d / "case")  # deletes the engine file about to be copied
        return copy2(src, dst, *args, **kwargs)

    monkeypatch.setattr(carry.shutil, "copy2", copy_during_a_checkpoint)
    packed = tmp_path / "case.tar.xz"
    carry.pack(d, packed)
    assert landed
    assert _packed_step(carry, packed, tmp_path / "there") == 210


def test_pack_of_a_directory_without_records_exits_naming_it(tmp_path):
    carry = _carry()
    empty = tmp_path / "checkpoints"
    empty.mkdir()
    (empty / "case.tmp.npz").write_bytes(b"half-written")  # an unfinished write is no record
    packed = tmp_path / "case.tar.xz"
    with pytest.raises(SystemExit, match=re.escape(f"{empty}: no checkpoint records")):
        carry.pack(empty, packed)
    assert not packed.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["checkpoints"]  # no snapshot left
