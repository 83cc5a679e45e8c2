"""The bulk scenes' quick variants (scenes 6–8) and their shared machinery."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import warnings

import numpy as np
import pytest
from rayleigh_reference import loaded_cluster, rayleigh_time

import dem_shapes as ds
from dem_shapes import materials
from dem_shapes.scenes import JenikeConfig, ReposeConfig, SiloConfig, _bulk
from dem_shapes.scenes.jenike import JenikeResult, consolidated_rest, jenike_case
from dem_shapes.scenes.repose import repose
from dem_shapes.scenes.silo import silo

JQ = JenikeConfig.quick()
QUICK = SiloConfig.quick()


def test_lattice_fill_is_overlap_free_and_inside():
    rng = np.random.default_rng(3)
    rb = 1.7e-3

    def inside(p):
        return np.hypot(p[:, 0], p[:, 1]) <= 20e-3 - rb * 1.05

    pos = _bulk.lattice_fill((-20e-3, -20e-3, 0), (20e-3, 20e-3, 30e-3), rb, rng, 0.05, inside)
    assert pos.shape[0] > 100
    from scipy.spatial.distance import pdist

    assert pdist(pos).min() >= 2 * rb
    assert np.hypot(pos[:, 0], pos[:, 1]).max() <= 20e-3 - rb
    assert pos[:, 2].min() >= rb and pos[:, 2].max() <= 30e-3 - rb


def test_stage_runner_resume_is_bit_identical(tmp_path, sq_pile):
    """A pile with friction history, interrupted by a checkpoint and resumed on a rebuilt world,
    ends bit-identically where the uninterrupted run ends; the stage records carry over."""
    ref = sq_pile()
    _bulk.StageRunner(ref).run("fall", 3000, 500)
    assert ref.contacts()["i"].size > 0  # the run has contacts (and springs) to carry over
    w = sq_pile()
    path = tmp_path / "ck"
    _bulk.StageRunner(w, path, every=1000, extra=lambda: {"mine": np.arange(3)}).run(
        "fall", 1000, 500
    )  # "crash" after 1000
    w2 = sq_pile()
    _, state = _bulk.checkpoint(str(tmp_path), "ck", resume=True)
    assert state is not None and np.array_equal(state["mine"], np.arange(3))
    _bulk.restore_world(w2, path, state)
    r2 = _bulk.StageRunner(w2, path, state=state)
    assert r2.finished("fall", 1000) and not r2.finished("fall", 3000)
    r2.run("fall", 3000, 500)
    assert r2.steps_run == 2000
    np.testing.assert_array_equal(w2.positions, ref.positions)
    np.testing.assert_array_equal(w2.angular_velocities, ref.angular_velocities)
    assert len(list(tmp_path.glob("ck.*.ckpt"))) == 1  # older engine files are cleaned up


def test_stage_runner_reports_the_worlds_lowering_of_an_unstable_step(tmp_path):
    """A step above the contacts' stability limit (0.9 x the Rayleigh suggestion) grows a mode
    of the resting cluster; the world's adaptive policy lowers it to 0.7 x the limit at its
    check (world step 20 000, before the first step) and the cluster stays at rest. A ``run``
    stage keeps its step count; the runner reports and checkpoints the world's record:
    ``limit_ratio_max`` is dt / limit of the settled state, measured here on an independent
    copy; a resumed runner merges the saved record with its world's. ``run_for`` with
    ``until`` stops early and then counts as finished."""
    probe = loaded_cluster(2e-7)
    limit = probe.dt_limit()
    dt = 0.9 * probe.suggested_dt()
    assert dt > 1.2 * limit  # the premise: Rayleigh passes, the limit does not
    w = loaded_cluster(dt)
    w.time_step = "adaptive"
    path = tmp_path / "ck"
    r = _bulk.StageRunner(w, path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # lowered, not warned about
        r.run("hold", 6000, 250)
    assert r.done["hold"] == 6000 and w.steps == 26_000
    assert len(r.dt_changes) == 1 and w.dt == pytest.approx(0.7 * limit, rel=1e-9)
    assert r.dt_changes[0] == (pytest.approx(20_000 * 2e-7, rel=1e-9), w.dt)
    assert r.limit_ratio_max == pytest.approx(dt / limit, rel=1e-9)
    assert w.kinetic_energy() < 1e-20  # at rest (unadapted it grows x1000 in 2000 steps)
    state = _bulk.load_state(path)
    assert float(state["limit_ratio_max"]) == r.limit_ratio_max
    assert [tuple(c) for c in state["dt_changes"]] == r.dt_changes
    older = {k: v for k, v in state.items() if not k.startswith(("limit_ratio", "stage_time"))}
    with pytest.raises(ds.errors.CheckpointError, match="another layout"):
        _bulk.StageRunner(w, state=older)  # records of another layout are refused
    # Resumed on a rebuilt world: its own record starts at the loaded step, the runner's
    # reports cover the whole run.
    w2 = loaded_cluster(2e-7)
    w2.time_step = "adaptive"
    _bulk.restore_world(w2, path, state)
    assert w2.dt == w.dt and w2.time_step == "adaptive"
    assert w2.time_step_record()["ratio_since"] == 26_000
    r2 = _bulk.StageRunner(w2, path, state=state)
    assert r2.limit_ratio_since == 0  # the whole run
    assert r2.dt_changes == r.dt_changes and r2.limit_ratio_max == r.limit_ratio_max
    r2.run("hold2", 1000, 250)
    r.run("hold2", 1000, 250)
    assert r2.limit_ratio_max == r.limit_ratio_max and r2.dt_changes == r.dt_changes
    np.testing.assert_array_equal(w2.positions, w.positions)
    n = r.run_for("rest", 0.05, 100, until=lambda: w.steps >= 27_500)
    assert n == 500 and "rest:ran" in r.done and r.time_done["rest"] < 0.05
    assert r.run_for("rest", 0.05, 100) == 500 and w.steps == 27_500  # finished: not run again


def test_bulk_presets_step_adaptively_and_refuse_a_step_of_zero():
    for cfg in (
        ReposeConfig.quick(),
        ReposeConfig.study(),
        JenikeConfig.quick(),
        JenikeConfig.half(),
        JenikeConfig.study(),
        SiloConfig.quick(),
        SiloConfig.study(),
    ):
        assert (cfg.dt, cfg.time_step) == (1e-5, "adaptive"), cfg
        for bad in (0.0, -1e-6):
            with pytest.raises(ds.InvalidParameterError, match="dt") as e:
                dataclasses.replace(cfg, dt=bad).validate()
            assert e.value.parameter == "dt"
        with pytest.raises(ds.InvalidParameterError) as e:
            dataclasses.replace(cfg, time_step="auto").validate()
        assert e.value.parameter == "time_step"


def test_restore_refuses_a_mismatched_pair(tmp_path):
    w = ds.World(dt=1e-5)
    materials.setup(w)
    path = tmp_path / "ck"
    runner = _bulk.StageRunner(w, path)
    runner.run("a", 10, 5)
    state = _bulk.load_state(path)
    state["world_steps"] = np.array(3)
    with pytest.raises(ds.errors.CheckpointError, match="records"):
        _bulk.restore_world(ds.World(dt=1e-5), path, state)
    (tmp_path / str(_bulk.load_state(path)["engine_file"])).unlink()
    with pytest.raises(ds.errors.CheckpointError, match="missing"):
        _bulk.restore_world(ds.World(dt=1e-5), path, _bulk.load_state(path))


@pytest.fixture(scope="module")
def heap():
    # Spheres without rolling resistance roll flat on the smooth floor (the heap has no angle);
    # rolling friction (EPSD, 0.3) gives them a heap, at the cost of a sphere run.
    return repose(
        labels=["sphere"], quick=True, progress=False, rolling="epsd", rolling_friction=0.3
    )


_DRAIN = {"labels": ["sphere"], "quick": True, "progress": False, "rolling": "epsd"}
_DRAIN |= {"rolling_friction": 0.3, "discharge_time": 0.1}


@pytest.fixture(scope="module")
def drained():
    return repose(drain_time=0.6, **_DRAIN).cases["sphere"]


def test_repose_drain_runs_until_the_funnel_is_empty_and_the_heap_at_rest(drained):
    early = repose(**_DRAIN).cases["sphere"]
    assert early.in_funnel > 0.1 * early.particles  # at 0.1 s the funnel is far from empty
    c = drained
    assert c.in_funnel <= 0.005 * c.particles and c.in_stream == 0
    assert c.drained and 0.1 < c.discharge_seconds < 0.7  # stopped on its condition
    assert c.on_heap + c.beyond_floor == c.particles - c.in_funnel


def test_repose_killed_while_draining_and_resumed_is_bit_identical(drained, tmp_path, monkeypatch):
    """Killed during the drain (a stage that ends on a condition checked after each chunk) and
    resumed from its checkpoint: the same heap, profile and counts, and the drain stops at the
    same step."""
    kw = _DRAIN | {"drain_time": 0.6, "checkpoint_dir": tmp_path, "checkpoint_every": 2000}
    with _killed_after_a_save(
        monkeypatch, lambda done: done.get("drain", 0) > 0 and "drain:ran" not in done
    ):
        repose(**kw)
    got = repose(resume=True, **kw).cases["sphere"]
    _assert_same_case(got, drained)


def test_repose_heap_angle_positive_and_profile_monotone(heap, tmp_path):
    c = heap.cases["sphere"]
    assert c.on_heap > 0.9 * c.particles  # the funnel emptied onto the floor
    assert 5.0 < c.angle_deg < 45.0
    r = c.profile_r[c.profile_used]
    z = c.profile_z[c.profile_used]
    assert r.size >= 4
    assert np.all(np.diff(z) > 0)
    assert np.all(np.diff(r) <= 0), r  # the surface line narrows upwards
    j, p = heap.save(tmp_path)
    doc = json.loads(j.read_text())
    assert doc["results"]["sphere"]["cost_relative_to_sphere"] == pytest.approx(1.0)
    assert doc["timing"]["wall_seconds"] > 0 and p.exists()


def test_consolidated_cluster_packing_comes_to_rest_at_the_default_dt():
    # MS(8) in the quick cell under the 10 kPa lid, at the scenes' adaptive step. With the
    # Rayleigh time of the cluster's volume sphere (1e-5 s) this packing never settled: mean |v|
    # up to 6.8 mm/s and the lid moved 21 um over the window; with that of its sub-spheres
    # (6.2e-6 s) it is at rest within 0.03 s. A packing that goes on moving under a constant
    # load with e = 0.15 gains energy from nowhere.
    # (The adaptive policy starts there and may go lower as the limit falls.)
    r = consolidated_rest("MS(8)")
    assert r.dt_initial == pytest.approx(0.9 * 0.2 * rayleigh_time(0.5e-3), rel=1e-9)
    assert r.dt <= r.dt_initial
    assert r.mean_speed_max < 2e-5, r
    assert r.lid_creep < 2e-6, r
    assert r.lid_load_error < 0.02, r


def test_jenike_ms64_keeps_its_lid_with_the_automatic_step():
    # At the Rayleigh-based start of the adaptive step (6.2e-6 s) this loaded MS(64) packing
    # stood at 1.9 x its stability limit (the damping of a face's 16 sub-sphere contacts in
    # parallel), a cluster spun up to 1000 rad/s, the lid lost every contact at D = 0.7 mm and
    # sank through the sample: 162 of 184 clusters above it. The adaptive policy lowers the
    # step as the limit falls.
    c = jenike_case(("MS(64)", "dense", JQ, False, None, False))
    assert c.escaped == 0
    assert c.dt < 0.5 * c.dt_initial
    load = c.lid_load / c.target_force
    assert load.min() > 0.5 and 0.8 < np.median(load) < 1.3, load
    assert c.lid_displacement.min() > -0.1 * JQ.edge  # no sinking into the sample
    assert 0.3 < c.porosity_initial < c.porosity_final < 0.6
    assert np.isfinite(c.tau).all()


@pytest.fixture(scope="module")
def shear():
    cfg = JQ
    return {pk: jenike_case(("sphere", pk, cfg, False, None, False)) for pk in ("dense", "loose")}


def test_jenike_servo_holds_normal_stress_during_consolidation(shear):
    for c in shear.values():
        # The load read from the wall forces (not the servo's own state), last half of the
        # consolidation stage: within 2 % of σ_v A at every sample.
        half = c.consolidation_load[c.consolidation_load.size // 2 :]
        dev = np.abs(half / c.target_force - 1.0)
        assert dev.max() < 0.02, (c.packing, dev.max())
        assert c.target_force == pytest.approx(JQ.normal_stress * JQ.area)


def test_jenike_cell_walls_balance_the_sample(shear):
    """Newton on the quasi-static sample, from the walls' loads alone: over the second half of
    the shear the walls' horizontal forces cancel (the ring's push is carried across the split
    plane to the base) and their vertical forces carry the weight, each within 2 % of the
    forces involved (τ A; the lid's load)."""
    for c in shear.values():
        b = c.force_balance
        assert b is not None and b.displacement.size == c.displacement.size
        half = b.displacement >= 0.5 * b.displacement.max()
        tau_a = np.abs(c.tau[half]).mean() * JQ.area
        assert np.abs(b.horizontal_residual[half]).mean() < 0.02 * tau_a, c.packing
        assert np.abs(b.vertical_residual[half]).mean() < 0.02 * c.lid_load[half].mean()
        # the upper walls' parts are τ's
        parts = sum(b.tau_parts.values())
        np.testing.assert_allclose(parts, c.tau, rtol=1e-12, atol=1e-9)
        assert b.weight == pytest.approx(c.mass * 9.81)


def test_jenike_dense_packs_tighter_than_loose(shear):
    d, lo = shear["dense"], shear["loose"]
    assert d.porosity_initial < lo.porosity_initial
    # Both are physical sphere packings (random close ~0.36 to loose ~0.45, plus wall voids).
    assert 0.3 < d.porosity_initial < lo.porosity_initial < 0.6
    # Mass in the sample = N × the sphere's mass.
    m1 = 4100 * 4 / 3 * np.pi * 1e-3**3
    assert d.mass == pytest.approx(d.particles * m1, rel=1e-9)
    assert d.displacement[-1] == pytest.approx(JQ.shear_displacement, rel=0.02)
    assert np.all(d.rotation >= 0) and d.rotation.max() > 0
    # The flanges keep the sample in the split cell: no particle leaves it while shearing.
    for c in shear.values():
        assert c.escaped == 0, (c.packing, c.escaped)


def test_jenike_mid_section_fields(shear):
    """Figs. 19 and 25's section: compressive in the sample under the lid, the porosity a
    packing's in the middle and rising towards the walls, a force network inside the cell."""
    for c in shear.values():
        s = c.section
        x, z = s["x"], s["z"]
        mid = np.ix_(np.abs(x) < 0.25 * JQ.diameter, (z > 0.3 * z.max()) & (z < 0.7 * z.max()))
        assert (-s["sigma_xx"][mid]).min() > 0 and (-s["sigma_zz"][mid]).min() > 0
        assert 0.25 < s["porosity"][mid].mean() < 0.6
        assert s["porosity"][0].mean() > s["porosity"][mid].mean()  # the wall side is looser
        assert s["chain_force"].size > 10 and np.all(s["chain_force"] > 0)
        ends = np.vstack([s["chain_a"], s["chain_b"]])
        assert np.all(np.abs(ends[:, 0]) < 0.5 * JQ.diameter + JQ.shear_displacement)
        assert np.all((ends[:, 1] > 0) & (ends[:, 1] < JQ.cell_top + JQ.edge))


class _Killed(Exception):
    """Stands for the process being killed right after a checkpoint was written."""


@contextlib.contextmanager
def _killed_after_a_save(monkeypatch, when):
    """The scene run inside is killed right after the first checkpoint whose stage counts
    ``done`` satisfy ``when`` (the callers ask for one in the middle of a stage)."""
    save = _bulk.StageRunner.save
    killed = []

    def save_then_die(self):
        save(self)
        if when(self.done) and not killed:
            killed.append(dict(self.done))
            raise _Killed

    monkeypatch.setattr(_bulk.StageRunner, "save", save_then_die)
    with pytest.raises(_Killed):
        yield
    monkeypatch.undo()
    assert killed


def test_jenike_resumed_mid_shear_is_bit_identical(shear, tmp_path, monkeypatch):
    """A shear test killed half-way through shearing and resumed from its checkpoint gives the
    uninterrupted test's records bit for bit: τ(D), the lid, the consolidation record, the
    cumulative rotations θ (carried over as their sum and the last orientations) and the end
    fields. The long runs of the study are done in such pieces."""
    ref = shear["dense"]
    cfg = dataclasses.replace(JQ, checkpoint_every=1000)
    n_shear = round(cfg.shear_displacement / cfg.ring_speed / ref.dt)
    with _killed_after_a_save(
        monkeypatch, lambda done: n_shear // 2 <= done.get("shear", 0) < n_shear
    ):
        jenike_case(("sphere", "dense", cfg, False, str(tmp_path), False))
    got = jenike_case(("sphere", "dense", cfg, False, str(tmp_path), True))
    assert got.displacement.size == ref.displacement.size
    _assert_same_case(got, ref)


def _assert_same(a, b, name, strict=False):
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), name
        for f in dataclasses.fields(a):
            _assert_same(getattr(a, f.name), getattr(b, f.name), f"{name}.{f.name}", strict)
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), name
        for k in a:
            _assert_same(a[k], b[k], f"{name}[{k}]", strict)
    elif strict:  # also the same dtype and shape (a bool mask read back as floats fails)
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b), err_msg=name, strict=True)
    else:
        np.testing.assert_array_equal(a, b, err_msg=name)


def _assert_same_case(got, ref, strict=False):
    """Every field of two scene cases equal bit for bit, but the wall-clock time."""
    for f in dataclasses.fields(ref):
        if f.name != "wall_seconds":
            _assert_same(getattr(got, f.name), getattr(ref, f.name), f.name, strict)


def test_jenike_result_writes_json(shear, tmp_path):
    res = JenikeResult({("sphere", k): c for k, c in shear.items()}, JQ, 1.0)
    j, p = res.save(tmp_path)
    doc = json.loads(j.read_text())
    assert set(doc["results"]["sphere"]) == {"dense", "loose"} and p.exists()
    assert (tmp_path / "jenike_fields.png").exists() and (tmp_path / "jenike_fields.npz").exists()
    # The porosity panel shows every bar's top, for a dense SQ-like packing (~0.28) too.
    tight = dataclasses.replace(shear["dense"], porosity_initial=0.2856, porosity_final=0.2726)
    for cases in ({("sphere", k): c for k, c in shear.items()}, {("SQ(N4)", "dense"): tight}):
        fig = JenikeResult(cases, JQ, 1.0).plot()
        lo, hi = fig.axes[0].get_ylim()
        tops = [v for c in cases.values() for v in (c.porosity_initial, c.porosity_final)]
        assert lo < min(tops) and max(tops) < hi, (lo, hi, tops)
        # The Φ_p points lie inside their panel, with room either side (a single case's point
        # sat on the left edge and its tick label on the right one).
        x0, x1 = fig.axes[3].get_xlim()
        xs = np.concatenate([ln.get_xdata() for ln in fig.axes[3].get_lines()])
        assert x0 + 0.25 < xs.min() and xs.max() < x1 - 0.25, (x0, x1, xs)


@pytest.fixture(scope="module")
def discharge(tmp_path_factory):
    # Interrupted after 0.25 s of discharge and resumed from the checkpoint: the balance and the
    # steady rate below hold across the resume too.
    ck = tmp_path_factory.mktemp("silo_ck")
    kw = {"quick": True, "progress": False, "processes": 1, "checkpoint_dir": ck}
    first = silo(max_discharge_time=0.25, checkpoint_every=5000, **kw)
    assert (
        first.cases["sphere"][0].discharged_mass[-1] < 0.5 * first.cases["sphere"][0].initial_mass
    )
    return silo(resume=True, checkpoint_every=5000, **kw)


def test_silo_resumed_is_bit_identical_to_the_uninterrupted_run(discharge):
    """The fixture's silo, stopped after 0.25 s of discharge and resumed, against one run
    straight through: the same discharge record, snapshots and fields, bit for bit (removal
    rule, removal log and the records of the scene carried over)."""
    ref = silo(quick=True, progress=False, processes=1).cases["sphere"][0]
    _assert_same_case(discharge.cases["sphere"][0], ref)


def test_silo_conserves_mass_and_discharges_steadily(discharge, tmp_path):
    c = discharge.cases["sphere"][0]
    # Initial bed mass from the shape, independently of the engine's masses.
    m1 = 4100 * 4 / 3 * np.pi * 1e-3**3
    assert c.initial_mass == pytest.approx(c.particles * m1, rel=1e-9)
    assert c.leaked == 0
    # In the box (from the positions) + discharged (from the exit log) = initial, throughout.
    np.testing.assert_allclose(c.mass_in_bed + c.discharged_mass, c.initial_mass, rtol=1e-9)
    assert c.discharged_mass[-1] > 0.85 * c.initial_mass
    assert np.all(np.diff(c.discharged_mass) >= 0)
    # Steady in the middle: cumulative mass within 5 % of a line between 20 % and 80 %.
    assert c.flow_rate > 0
    assert c.flow_linearity < 0.05
    assert set(c.snapshots) == {0.1, 0.3, 0.6}
    fit = discharge.beverloo["sphere"]
    assert np.isfinite(fit.kd_m) and not fit.C_fitted and fit.error == ""
    # Beverloo's ρ_b, measured in the bed at the opening: a packing's solid fraction, between
    # a loose random packing's and the densest possible (π / √18 = 0.74).
    assert 0.45 < c.bulk_density / 4100 < np.pi / np.sqrt(18)
    # The filled bed stood above the strike-off (some of it was struck off), and the bed at the
    # opening, at that density, fills the box to about the strike-off height: every shape
    # starts with the same bulk volume.
    assert c.struck_off_mass > 0
    h = c.initial_mass / (c.bulk_density * QUICK.width * QUICK.depth)
    assert h == pytest.approx(QUICK.truncate_height, rel=0.1)
    j, _ = discharge.save(tmp_path)
    assert json.loads(j.read_text())["config"]["periodic_y"] is True
    assert (tmp_path / "silo_fields.png").exists() and (tmp_path / "silo_fields.npz").exists()


def test_silo_fields_at_30_percent(discharge):
    """Fig. 28's fields: compressive in the bed, the vertical pressure growing with depth (the
    weight above), the solid fraction a packing's, and zero above the bed's surface."""
    c = discharge.cases["sphere"][0]
    f = c.fields
    assert f["sigma_zz"].shape == (f["x"].size, f["z"].size)
    szz = -f["sigma_zz"].mean(axis=0)  # pressure, averaged over x, against z
    phi = f["solid_fraction"].mean(axis=0)
    bed = phi > 0.4
    assert bed.sum() > 5
    zb = f["z"][bed]
    low, high = szz[bed][zb < np.median(zb)], szz[bed][zb >= np.median(zb)]
    assert low.mean() > high.mean() > 0
    assert np.all(phi < 0.7) and phi[-1] < 1e-9  # nothing at the top of the box at 30 %


def test_checkpoint_of_another_layout_is_refused(tmp_path):
    """Records without an engine file (particle arrays only, an earlier layout) are refused
    with a message naming the file, not restored in part."""
    from dem_shapes.scenes.repose import build

    w, _, _ = build("sphere", ReposeConfig.quick())
    w.step(200)
    path = tmp_path / "old"
    np.savez(
        tmp_path / "old.npz",
        positions=w.positions,
        velocities=w.velocities,
        stage_names=np.array(["settle"]),
        stage_done=np.array([200]),
    )
    w2, _, _ = build("sphere", ReposeConfig.quick())
    with pytest.raises(ds.errors.CheckpointError, match="old.npz: not a checkpoint of this layout"):
        _bulk.restore_world(w2, path, _bulk.load_state(path))
    assert w2.steps == 0


def test_full_run_script_writes_the_scene_output(tmp_path):
    # The driver of the study-size runs, on the quick variant: one shape, one packing.
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "scripts" / "full_run.py"
    args = [sys.executable, str(script), "jenike", "sphere", str(tmp_path), "--quick"]
    out = subprocess.run([*args, "--packing", "loose"], capture_output=True, text=True, check=True)
    doc = json.loads((tmp_path / "loose" / "jenike.json").read_text())
    assert set(doc["results"]) == {"sphere"} and set(doc["results"]["sphere"]) == {"loose"}
    assert doc["config"]["packings"] == ["loose"] and "sphere" in out.stdout


def test_saved_bulk_results_read_back_bit_for_bit(heap, shear, discharge, tmp_path):
    """Each bulk scene's SCENE.json (and fields file) read back (``from_json``, what
    ``dem-shapes combine`` draws from) gives the cases that were saved, field by field, dtypes
    and shapes included."""
    from dem_shapes.scenes import JenikeResult as JR
    from dem_shapes.scenes import ReposeResult, SiloResult

    jen = JR({("sphere", k): c for k, c in shear.items()}, JQ, 1.0)
    for res, cls, name in (
        (heap, ReposeResult, "repose"),
        (jen, JR, "jenike"),
        (discharge, SiloResult, "silo"),
    ):
        j, _ = res.save(tmp_path / name)
        back = cls.from_json(j)
        assert back.cases.keys() == res.cases.keys()
        assert back.config == res.config and back.wall_seconds == res.wall_seconds
        for k, c in res.cases.items():
            for got, ref in zip(
                *(x if isinstance(x, list) else [x] for x in (back.cases[k], c)), strict=True
            ):
                _assert_same_case(got, ref, strict=True)
    assert back.beverloo == discharge.beverloo
    assert back.cases["sphere"][0].fields and back.cases["sphere"][0].snapshots


def test_saved_results_of_another_layout_are_refused(heap, tmp_path):
    """A SCENE.json of an earlier layout (no ``layout``, or another config) is refused with a
    message naming the file, not read back with guessed defaults."""
    from dem_shapes.scenes import ReposeResult

    j, _ = heap.save(tmp_path)
    doc = json.loads(j.read_text())
    old = tmp_path / "old.json"
    old.write_text(json.dumps({k: v for k, v in doc.items() if k != "layout"}))
    with pytest.raises(ds.InvalidParameterError, match="old.json.*layout None") as e:
        ReposeResult.from_json(old)
    assert e.value.parameter == "path"
    doc["config"]["processes"] = 1  # a key the config does not have
    old.write_text(json.dumps(doc))
    with pytest.raises(ds.InvalidParameterError, match=r"unknown \['processes'\]"):
        ReposeResult.from_json(old)


def test_combine_draws_runs_of_separate_shapes_together(heap, tmp_path, capsys):
    """Two runs saved apart (as the full runs are, one shape per process) merged by the command
    line: both cases, unchanged, in one SCENE.json and figure, each file's note kept; the same
    case twice, an input it would overwrite, or another scene's file, is refused with a message
    naming it."""
    from dem_shapes.cli import main
    from dem_shapes.scenes import ReposeResult
    from dem_shapes.scenes._combine import combine

    c = heap.cases["sphere"]
    other = dataclasses.replace(c, label="sphere B", angle_deg=c.angle_deg + 1.0)
    a, _ = heap.save(tmp_path / "a")
    b, _ = ReposeResult({"sphere B": other}, heap.config, 1.0).save(tmp_path / "b")
    doc = json.loads(b.read_text())
    b.write_text(json.dumps(doc | {"note": "B's angle is shifted"}))
    out = tmp_path / "both"
    assert main(["combine", "repose", str(a), str(b), "--out", str(out)]) == 0
    merged = ReposeResult.from_json(out / "repose.json")
    assert list(merged.cases) == ["sphere", "sphere B"] and (out / "repose.png").exists()
    _assert_same_case(merged.cases["sphere"], c, strict=True)
    _assert_same_case(merged.cases["sphere B"], other, strict=True)
    src = json.loads((out / "repose.json").read_text())["combined_from"]
    assert [s.file for s in merged.sources] == [str(a), str(b)]
    assert (
        merged.sources[1].note == "B's angle is shifted" and merged.sources[0].config == heap.config
    )
    assert [f["file"] for f in src] == [str(a), str(b)]
    assert "note" not in src[0] and src[1]["note"] == "B's angle is shifted"
    capsys.readouterr()
    assert main(["combine", "repose", str(a), str(a), "--out", str(tmp_path / "x")]) == 2
    assert "case sphere is in both" in capsys.readouterr().err
    assert main(["combine", "repose", str(a), str(b), "--out", str(tmp_path / "a")]) == 2
    assert "would overwrite the input" in capsys.readouterr().err
    with pytest.raises(ds.InvalidParameterError, match="expected 'jenike'"):
        combine("jenike", [a], tmp_path / "y")
    del doc["results"]["sphere B"]["particles_on_heap"]  # an incomplete file: named, no KeyError
    b.write_text(json.dumps(doc))
    with pytest.raises(ds.InvalidParameterError, match="not a complete saved scene"):
        combine("repose", [a, b], tmp_path / "z")
