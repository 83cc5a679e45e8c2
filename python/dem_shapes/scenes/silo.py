"""Scene 8, flat-bottom silo (the study's §4.3, Figs. 26–28).

A box W × L × H (default 100 × 10 × 200 mm = 50d × 5d × 100d) with a slot orifice of width D0
(default 20 mm = 10d) over the full depth, centred in the floor and closed while filling.
Particles fill from a jittered lattice (``_bulk``) above the box, settle, those above
``truncate_height`` (0.2 m) are struck off (removed) so every shape starts with the same bulk
volume, then the orifice opens. The fill is ``n_particles`` (the study's ~21 000) or, where a
shape needs more to overtop the strike-off (spheres and MS(8), whose volume is π/6 of the cube's:
33 614), ``fill_count``'s.

Walls: plane walls at x = 0, W; periodic in y (``periodic_y``, default; plane walls at y = 0, L
otherwise); the floor is a triangle mesh: while filling one rectangle over the whole floor,
switched off at the opening while the slotted floor (two rectangles) is switched on.

Discharge: a removal rule takes out every particle whose centre is more than ``catch_depth`` below
the floor and logs its time and mass (``World.removed_log``). At every sample the particles below
the floor outside the slot are counted as ``leaked`` (a wall failure; zero in a correct run).
Mass balance: mass in the box (from the positions) + discharged mass (from the removal log) =
initial mass.

Measured: the cumulative discharged mass M(t), the steady flow rate (slope between 20 % and 80 %
discharged, ``analysis.discharge``), Beverloo's slot form W = C ρ_b sqrt(g) L (D0 − k d)^(3/2):
with one orifice width k d is fitted for the given C (``beverloo_C``, default 1.03, an assumed
value, not the study's), with several widths C and k d are both fitted. Snapshots (positions,
velocities) at 10, 30 and 60 % discharged. ρ_b is measured at the opening: the mass of the
particles centred in the lower half of the bed over that volume (``analysis.bulk_density``).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from .. import materials
from .._core import Region
from ..analysis import beverloo_fit, bulk_density, cumulative_discharge, steady_flow_rate
from ..errors import CheckpointError, InvalidParameterError
from ..output import arr, figure, finish, num, subplots
from ..quaternions import random as random_quaternions
from ..shapes import EDGE, study_shape
from ..world import Tangential, TimeStepPolicy, World
from ._bulk import (
    DT,
    StageRunner,
    check_time_step,
    checkpoint,
    lattice_fill,
    restore_world,
    slug,
    solid_density,
)
from ._common import run_cases, runs_in_process
from ._fields import FieldSpec, depth_averaged, draw_field
from ._scene import SceneConfig, SceneResult, Source, mark_undefined, resolve

LABELS = ["SQ(N4)", "SQ(N6)", "SQ(N8)", "MS(8)", "MS(27)", "MS(64)"]
QUICK_LABELS = ["sphere"]
SNAPSHOT_FRACTIONS = (0.1, 0.3, 0.6)
SNAP_KEYS = ("time", "positions", "velocities")
FIELDS_AT = 0.3  # coarse-grained fields at this discharged fraction (Fig. 28)
FIELD_KEYS = ("time", "x", "z", "sigma_xx", "sigma_zz", "solid_fraction")
MS8_DENSITY = 6279.0  # the study raised MS(8)'s density so its particle mass matches MS(27)


@dataclass(frozen=True)
class SiloConfig(SceneConfig):
    """Scene 8's parameters (lengths in m, times in s); ``orifice_widths``: the slot widths
    to run (empty: ``orifice_width`` alone; several: Beverloo's C and k d are both fitted)."""

    labels: tuple[str, ...] = tuple(LABELS)
    orifice_widths: tuple[float, ...] = ()
    width: float = 100e-3
    depth: float = 10e-3
    orifice_width: float = 20e-3
    n_particles: int = 21_000  # at least; more where the shape needs them to overfill
    # Fill at least overfill x what a random close packing (0.64) needs up to the strike-off,
    # so that every shape's settled bed stands above truncate_height and is struck off there
    # (21 000 spheres of r = 1 mm stand only ~0.15 m high).
    overfill: float = 1.1
    truncate_height: float = 0.2
    periodic_y: bool = True  # the study's; False: frictional plane walls at y = 0 and depth
    settle_time: float = 1.0
    after_truncation_time: float = 0.1
    max_discharge_time: float = 5.0
    stop_fraction: float = 0.95  # stop once this share of the bed has left
    catch_depth: float = 2 * EDGE
    dt: float = DT  # the step; with the adaptive policy the largest (``_bulk.DT``)
    time_step: TimeStepPolicy = "adaptive"  # World.time_step
    edge: float = EDGE
    friction_pp: float = materials.TABLE1.friction_pp
    friction_pw: float = materials.TABLE1.friction_pw
    ms8_density: float = MS8_DENSITY
    # World.set_effects's tangential model ("history_liggghts": LIGGGHTS's Coulomb cap)
    tangential: Tangential = "history"
    beverloo_C: float = 1.03
    lattice_margin: float = 0.05
    sample_every: int = 500
    removal_every: int = 10  # steps between the removal rule's checks
    cg_width: float = 1.5  # coarse-graining width w / d (d < w < 2 d)
    seed: int = 1
    checkpoint_every: int = 50_000

    SCENE: ClassVar[str] = "silo"

    @classmethod
    def quick(cls) -> SiloConfig:
        """Spheres, box 20 x 5 mm (periodic in y), slot 8 mm, 520 filled, truncated at 36 mm."""
        return cls(
            variant="quick",
            labels=tuple(QUICK_LABELS),
            width=20e-3,
            depth=5e-3,  # the period must hold 2 (2 r + skin) = 4.6 mm
            orifice_width=8e-3,
            n_particles=520,
            truncate_height=36e-3,
            settle_time=0.12,
            after_truncation_time=0.03,
            max_discharge_time=1.0,
            stop_fraction=0.9,
            sample_every=200,
            checkpoint_every=0,
        )

    @classmethod
    def study(cls) -> SiloConfig:
        """The study's box (100 x 10 x 200 mm), slot 20 mm, ~21 000 particles."""
        return cls(variant="study")

    @property
    def widths(self) -> tuple[float, ...]:
        """The orifice widths run: ``orifice_widths``, or ``orifice_width`` alone."""
        return self.orifice_widths or (self.orifice_width,)

    def validate(self) -> None:
        super().validate()
        check_time_step(self.dt, self.time_step)
        tangential = ("history", "history_liggghts")
        if self.tangential not in tangential:
            raise InvalidParameterError(
                f"tangential = {self.tangential!r}: must be one of {tangential}", "tangential"
            )
        for d in self.orifice_widths:
            if not 0 < d < self.width:
                raise InvalidParameterError(
                    f"orifice_widths = {self.orifice_widths}: each must be in (0, width)"
                )
        for name in ("width", "depth", "orifice_width", "truncate_height", "catch_depth"):
            if not getattr(self, name) > 0:
                raise InvalidParameterError(f"{name} = {getattr(self, name)}: must be > 0")
        if self.orifice_width >= self.width:
            raise InvalidParameterError(
                f"orifice_width = {self.orifice_width}: must be < width = {self.width}"
            )
        if not self.overfill >= 1:
            raise InvalidParameterError(f"overfill = {self.overfill}: must be >= 1")
        if not 0 < self.stop_fraction <= 1:
            raise InvalidParameterError(f"stop_fraction = {self.stop_fraction}: must be in (0, 1]")


@dataclass
class SiloCase:
    label: str
    particles: int  # in the bed at the opening
    initial_mass: float
    bulk_density: float
    times: NDArray[np.float64]  # since the opening
    discharged_mass: NDArray[np.float64]
    mass_in_bed: NDArray[np.float64]  # from the positions at each sample
    leaked: int
    flow_rate: float
    flow_linearity: float
    flow_window: tuple[float, float]
    snapshots: dict[float, dict[str, NDArray[np.float64]]]
    fields: dict[str, NDArray[np.float64]]  # at FIELDS_AT discharged (empty if not reached)
    orifice_width: float
    wall_seconds: float
    steps: int
    dt: float  # at the end (the adaptive step may have been lowered)
    struck_off_mass: float = 0.0  # removed at the strike-off (> 0: the bed stood above it)
    limit_ratio_max: float = math.nan  # largest dt / stability limit at the checks (StageRunner)
    limit_ratio_since: int = 0  # the world step from which limit_ratio_max covers the checks
    flow_rate_undefined: str = ""  # why flow_rate is NaN (empty where it is defined)


@dataclass(frozen=True)
class SiloBeverloo:
    """One shape's Beverloo fit (slot form, W = C ρ_b sqrt(g) L (D0 − k d)^(3/2), L = depth):
    C (fitted with several orifice widths, else ``beverloo_C``), k d (m) and k, the fit's rms
    relative residual; ``error`` says why there is no fit (then the numbers are NaN)."""

    C: float
    C_fitted: bool
    kd_m: float
    k: float
    rms_relative_residual: float
    error: str = ""

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SiloBeverloo:
        return cls(
            C=num(d["C"]),
            C_fitted=bool(d["C_fitted"]),
            kd_m=num(d["kd_m"]),
            k=num(d["k"]),
            rms_relative_residual=num(d["rms_relative_residual"]),
            error=str(d["error"]),
        )


def _rect(x0: float, x1: float, y0: float, y1: float) -> tuple[NDArray[np.float64], list[Any]]:
    v = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
    return v, [[0, 1, 2], [0, 2, 3]]


RANDOM_CLOSE_PACKING = 0.64


def fill_count(cfg: SiloConfig, volume: float) -> int:
    """Particles to fill: ``n_particles``, or more where a random close packing of particles
    of this ``volume`` would not reach ``overfill`` x the strike-off height."""
    need = cfg.overfill * RANDOM_CLOSE_PACKING * cfg.width * cfg.depth * cfg.truncate_height
    return max(cfg.n_particles, int(np.ceil(need / volume)))


def build(label: str, cfg: SiloConfig) -> tuple[World, dict[str, int], float]:
    """The filled box before settling: world, wall ids, the shape's bounding radius."""
    cfg.validate()
    w = World(dt=cfg.dt, gravity=(0.0, 0.0, -9.81), time_step=cfg.time_step)
    rho = cfg.ms8_density if label.removesuffix(" adv") == "MS(8)" else None
    mp, mw = materials.setup(w, density=rho)
    w.set_pair(mp, mp, materials.TABLE1.restitution_pp, cfg.friction_pp)
    w.set_pair(mp, mw, materials.TABLE1.restitution_pw, cfg.friction_pw)
    w.set_effects(tangential=cfg.tangential)
    if label.endswith(" adv"):
        w.ms_rule = "advanced"
    shape = study_shape(label, cfg.edge)
    sid = w.add_shape(shape)
    rb = shape.bounding_radius
    n_fill = fill_count(cfg, shape.volume)
    rng = np.random.default_rng(cfg.seed)
    top = cfg.truncate_height
    while True:
        pos = lattice_fill(
            (0, 0, 0),
            (cfg.width, cfg.depth, top),
            rb,
            rng,
            cfg.lattice_margin,
            n_max=n_fill,
        )
        if pos.shape[0] >= n_fill:
            break
        top *= 1.3
    w.add_particles(sid, mp, pos, quaternions=random_quaternions(rng, pos.shape[0]))
    ids = {"particle_material": mp}
    ids["x0"] = w.add_plane((0, 0, 0), (1, 0, 0), mw)
    ids["x1"] = w.add_plane((cfg.width, 0, 0), (-1, 0, 0), mw)
    if cfg.periodic_y:
        w.set_periodic(1, 0.0, cfg.depth)
    else:
        ids["y0"] = w.add_plane((0, 0, 0), (0, 1, 0), mw)
        ids["y1"] = w.add_plane((0, cfg.depth, 0), (0, -1, 0), mw)
    ext = 2 * rb  # the floor reaches beyond the box (and the period) so no particle sees its edge
    v, t = _rect(-ext, cfg.width + ext, -ext, cfg.depth + ext)
    ids["closed_floor"] = w.add_mesh(v, t, mw)
    a = 0.5 * (cfg.width - cfg.orifice_width)
    b = 0.5 * (cfg.width + cfg.orifice_width)
    v1, t1 = _rect(-ext, a, -ext, cfg.depth + ext)
    v2, t2 = _rect(b, cfg.width + ext, -ext, cfg.depth + ext)
    ids["slotted_floor"] = w.add_mesh(
        np.vstack([v1, v2]), np.vstack([np.array(t1), np.array(t2) + 4]), mw
    )
    w.set_wall_active(ids["slotted_floor"], False)
    w.step(0)  # the engine's start rule: the adaptive step starts below the Rayleigh bound
    return w, ids, rb


def silo_case(args: tuple[str, SiloConfig, bool | str, str | None, bool]) -> SiloCase:
    """(label, config, progress, checkpoint dir, resume) → one discharge."""
    label, cfg, progress, ckpt_dir, resume = args
    t0 = time.perf_counter()
    w, ids, rb = build(label, cfg)
    path, state = checkpoint(ckpt_dir, f"silo_{slug(label)}", resume)
    rec: dict[str, Any] = {
        "opened": np.array(False),
        "t_open": np.array(0.0),
        "m0": np.array(0.0),
        "removed_at_open": np.array(0.0),
        "n0": np.array(0),
        "events_at_open": np.array(0),
        "times": np.zeros(0),
        "bed_mass": np.zeros(0),
        "rho_b": np.array(np.nan),  # measured at the opening
        "leaked_ids": np.zeros(0, dtype=np.uint64),
    }
    rec.update({f"snap{f:.2f}_{k}": np.zeros(0) for f in SNAPSHOT_FRACTIONS for k in SNAP_KEYS})
    rec.update({f"field_{k}": np.zeros(0) for k in FIELD_KEYS})
    if path is not None and state is not None:
        restore_world(w, path, state)
        missing = [k for k in rec if k not in state]
        if missing:
            raise CheckpointError(
                f"{path}: the scene record lacks {missing} (another layout); start the case "
                "again without resume"
            )
        rec.update({k: state[k] for k in rec})
    # With the adaptive policy the world lowers dt where the bed's stability limit falls below
    # it; the settling stages are simulated durations (StageRunner).
    runner = StageRunner(
        w,
        path,
        cfg.checkpoint_every,
        label if progress else False,
        extra=lambda: rec,
        state=state,
    )
    build_seconds = time.perf_counter() - t0
    runner.run_for("settle", cfg.settle_time, 1000)
    if not runner.finished("truncate", 1):
        w.remove_in_region(Region.half_space((0, 0, cfg.truncate_height), (0, 0, 1)))
        runner.done["truncate"] = 1
    runner.run_for("after_truncation", cfg.after_truncation_time, 1000)
    if not bool(rec["opened"]):  # open the orifice (on a resume past this: in the checkpoint)
        rec["opened"] = np.array(True)
        rec["t_open"] = np.array(w.time)
        rec["m0"] = np.array(w.total_mass)
        rec["removed_at_open"] = np.array(w.removed_mass)
        rec["n0"] = np.array(w.n_particles)
        rec["events_at_open"] = np.array(w.removed_log()["time"].size)
        # The bulk density after filling (Beverloo's ρ_b), measured in the lower half of the
        # bed, not taken from the strike-off height: a bed that went on compacting after the
        # strike-off stands lower than truncate_height.
        z = w.positions[:, 2]
        top = float(np.quantile(z, 0.99)) if z.size else 0.0
        if top > 0:
            area = cfg.width * cfg.depth
            rec["rho_b"] = np.array(bulk_density(z, w.masses, area, 0.5 * top))
        w.set_wall_active(ids["closed_floor"], False)
        w.set_wall_active(ids["slotted_floor"], True)
        below = Region.half_space((0, 0, -cfg.catch_depth), (0, 0, -1))
        w.add_removal_rule(below, inside=True, every=cfg.removal_every)
    m0 = float(rec["m0"])
    t_open = float(rec["t_open"])
    rho_b = float(rec["rho_b"])
    rho_s = solid_density(w, [study_shape(label, cfg.edge)])
    a = 0.5 * (cfg.width - cfg.orifice_width) - rb
    b = 0.5 * (cfg.width + cfg.orifice_width) + rb

    def discharged() -> float:
        return w.removed_mass - float(rec["removed_at_open"])

    def sample() -> None:
        t = w.time - t_open
        p = w.positions
        out = (p[:, 2] < 0) & ((p[:, 0] < a) | (p[:, 0] > b))
        rec["leaked_ids"] = np.union1d(rec["leaked_ids"], w.ids[out])
        rec["times"] = np.append(rec["times"], t)
        # Independent of the removal log: the particles still inside the box (walls and floor
        # to the catch plane), from their positions.
        box = (p[:, 0] >= 0) & (p[:, 0] <= cfg.width) & (p[:, 2] >= -cfg.catch_depth)
        if not cfg.periodic_y:
            box &= (p[:, 1] >= 0) & (p[:, 1] <= cfg.depth)
        rec["bed_mass"] = np.append(rec["bed_mass"], w.masses[box].sum())
        for f in SNAPSHOT_FRACTIONS:
            key = f"snap{f:.2f}_"
            if rec[key + "time"].size == 0 and discharged() >= f * m0:
                rec[key + "time"] = np.array([t])
                rec[key + "positions"] = p
                rec[key + "velocities"] = w.velocities
        if rec["field_time"].size == 0 and discharged() >= FIELDS_AT * m0:
            spec = FieldSpec(
                (0.0, cfg.width),
                (0.0, cfg.truncate_height),
                0.5 * cfg.edge,
                cfg.cg_width * cfg.edge,
                rho_s,
            )
            per = (None, cfg.depth, None) if cfg.periodic_y else None
            fl = depth_averaged(w, spec, cfg.depth, per)
            rec.update({f"field_{k}": v for k, v in fl.items()})
            rec["field_time"] = np.array([t])

    if rec["times"].size == 0:
        sample()
    # The stop fraction is checked at whole blocks of the discharge, counted from the opening
    # (not from where this run resumed), and before each block (a run resumed from the
    # checkpoint written where it stopped stops there, without another block): a resumed run
    # stops where the uninterrupted one does. The discharge ends at max_discharge_time after
    # the opening, counted in steps of the step as it is (the runner may lower it).
    block = 20 * cfg.sample_every
    while (left := round((cfg.max_discharge_time - (w.time - t_open)) / w.dt)) > 0:
        done = runner.done.get("discharge", 0)
        if done > 0 and done % block == 0 and discharged() >= cfg.stop_fraction * m0:
            break
        goal = min(done + left, (done // block + 1) * block)
        runner.run("discharge", goal, cfg.sample_every, sample)
    times = rec["times"]
    log = w.removed_log()
    k0 = int(rec["events_at_open"])  # the strike-off's events come before
    dm = cumulative_discharge(times, log["time"][k0:] - t_open, log["mass"][k0:])
    why = ""
    try:
        fr = steady_flow_rate(times, dm)
        rate, lin, win = fr.rate, fr.linearity, (fr.t_start, fr.t_end)
    except InvalidParameterError as e:  # too little discharged (a jammed orifice)
        rate, lin, win = float("nan"), float("nan"), (float("nan"), float("nan"))
        share = float(dm[-1]) / m0 if dm.size and m0 > 0 else 0.0
        why = (
            f"{share:.0%} of the bed discharged in {float(times[-1]) if times.size else 0:.2f} s "
            f"(a jammed orifice?): no steady rate between 20 % and 80 % ({e})"
        )
    snaps = {
        f: {k: rec[f"snap{f:.2f}_{k}"] for k in SNAP_KEYS}
        for f in SNAPSHOT_FRACTIONS
        if rec[f"snap{f:.2f}_time"].size
    }
    for sn in snaps.values():
        sn["time"] = np.array(float(sn["time"][0]))
    return SiloCase(
        label=label,
        particles=int(rec["n0"]),
        initial_mass=m0,
        bulk_density=rho_b,
        times=times,
        discharged_mass=dm,
        mass_in_bed=rec["bed_mass"],
        leaked=int(rec["leaked_ids"].size),
        flow_rate=rate,
        flow_linearity=lin,
        flow_window=win,
        snapshots=snaps,
        fields={k: rec[f"field_{k}"] for k in FIELD_KEYS} if rec["field_time"].size else {},
        orifice_width=cfg.orifice_width,
        wall_seconds=runner.wall_seconds + build_seconds,
        struck_off_mass=float(rec["removed_at_open"]),
        steps=w.steps,  # since the fill, over every piece of a resumed run
        dt=w.dt,
        limit_ratio_max=runner.limit_ratio_max,
        limit_ratio_since=runner.limit_ratio_since,
        flow_rate_undefined=why,
    )


@dataclass
class SiloResult(SceneResult):
    """The discharges by shape label, one case per orifice width, and the Beverloo fits."""

    cases: dict[str, list[SiloCase]]  # per shape, one case per orifice width
    config: SiloConfig
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()
    beverloo: dict[str, SiloBeverloo] = field(default_factory=dict)

    SCENE: ClassVar[str] = "silo"
    CONFIG: ClassVar[type[SceneConfig]] = SiloConfig

    @classmethod
    def _extra_from(cls, doc: dict[str, Any]) -> dict[str, Any]:
        return {
            "beverloo": {
                lb: SiloBeverloo.from_dict(r["beverloo"])
                for lb, r in doc["results"].items()
                if r["beverloo"] is not None
            }
        }

    @classmethod
    def _cases_from(cls, doc: dict[str, Any], fields_: dict[str, Any]) -> dict[str, list[SiloCase]]:
        fractions = {f"{f:.0%}": f for f in SNAPSHOT_FRACTIONS}
        cases: dict[str, list[SiloCase]] = {}
        for lb, r in doc["results"].items():
            pre = f"{slug(lb)}_"
            fl = {k: fields_[pre + k] for k in FIELD_KEYS if pre + k in fields_}
            cases[lb] = [
                SiloCase(
                    label=lb,
                    particles=int(o["particles"]),
                    initial_mass=num(o["initial_mass_kg"]),
                    bulk_density=num(o["bulk_density_kg_m3"]),
                    times=arr(o["times_s"]),
                    discharged_mass=arr(o["discharged_mass_kg"]),
                    mass_in_bed=arr(o["mass_in_box_kg"]),
                    leaked=int(o["leaked_particles"]),
                    flow_rate=num(o["flow_rate_kg_s"]),
                    flow_linearity=num(o["flow_linearity"]),
                    flow_window=(num(o["flow_window_s"][0]), num(o["flow_window_s"][1])),
                    snapshots={
                        fractions[f]: {k: arr(v) for k, v in sn.items()}
                        for f, sn in o["snapshots"].items()
                    },
                    fields=fl if i == 0 else {},
                    orifice_width=num(o["orifice_width_m"]),
                    wall_seconds=num(o["wall_seconds"]),
                    steps=int(o["steps"]),
                    dt=num(o["dt_s"]),
                    struck_off_mass=num(o["struck_off_mass_kg"]),
                    limit_ratio_max=num(o["dt_over_limit_max"]),
                    limit_ratio_since=int(o["dt_over_limit_max_since_step"]),
                    flow_rate_undefined=str(o["flow_rate_undefined"]),
                )
                for i, o in enumerate(r["orifices"])
            ]
        return cases

    def table(self) -> str:
        lines = [
            f"{'shape':<10}{'D0 mm':>7}{'N':>7}{'M0 g':>8}{'rho_b':>8}{'W g/s':>9}"
            f"{'lin %':>7}{'k d mm':>8}{'leaked':>7}{'wall s':>8}{'dt/lim':>8}"
        ]
        for lb, cs in self.cases.items():
            fit = self.beverloo.get(lb)
            kd = fit.kd_m if fit is not None else float("nan")
            for c in cs:
                lines.append(
                    f"{lb:<10}{c.orifice_width * 1e3:>7.1f}{c.particles:>7d}"
                    f"{c.initial_mass * 1e3:>8.2f}{c.bulk_density:>8.0f}{c.flow_rate * 1e3:>9.3f}"
                    f"{c.flow_linearity * 100:>7.2f}{kd * 1e3:>8.2f}{c.leaked:>7d}"
                    f"{c.wall_seconds:>8.1f}{c.limit_ratio_max:>8.2f}"
                )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        first = [cs[0] for cs in self.cases.values()]
        fig = figure(figsize=(14, 8))
        gs = fig.add_gridspec(2, 6)
        a1 = fig.add_subplot(gs[0, :3])
        for lb, cs in self.cases.items():
            for c in cs:
                a1.plot(
                    c.times,
                    c.discharged_mass * 1e3,
                    label=f"{lb} D0 = {c.orifice_width * 1e3:g} mm",
                )
        a1.set(xlabel="t since opening (s)", ylabel="discharged mass (g)", title="discharge")
        a1.legend(fontsize=7)
        a1.grid(alpha=0.3)
        a2 = fig.add_subplot(gs[0, 3:])
        a2.bar(range(len(first)), [c.flow_rate * 1e3 for c in first])
        undefined = []
        for i, c in enumerate(first):
            if not math.isfinite(c.flow_rate):
                mark_undefined(a2, i, "undefined")
        for lb, cs in self.cases.items():
            for c in cs:
                if not math.isfinite(c.flow_rate):
                    undefined.append(
                        f"{lb}, D0 = {c.orifice_width * 1e3:g} mm: flow rate undefined: "
                        f"{c.flow_rate_undefined}"
                    )
        a2.set_xticks(range(len(first)), [c.label for c in first], fontsize=8)
        a2.set(ylabel="mass flow rate (g/s)", title="steady flow rate (20–80 %)")
        a2.grid(alpha=0.3)
        c0 = first[0]
        for k, f in enumerate(SNAPSHOT_FRACTIONS):
            a = fig.add_subplot(gs[1, 2 * k : 2 * k + 2])
            sn = c0.snapshots.get(f)
            if sn is not None:
                p = sn["positions"]
                a.scatter(
                    p[:, 0] * 1e3, p[:, 2] * 1e3, s=2, c=np.linalg.norm(sn["velocities"], axis=1)
                )
                a.set_title(f"{c0.label}: {f:.0%} discharged, t = {float(sn['time']):.2f} s")
            else:
                a.text(0.5, 0.5, f"{f:.0%} not discharged", ha="center", transform=a.transAxes)
            a.set(xlabel="x (mm)", ylabel="z (mm)", aspect="equal")
        return finish(fig, path, dpi=120, notes=self.figure_notes(undefined))

    def _method(self) -> dict[str, str]:
        return {
            "fill": "jittered lattice (scenes/_bulk.py), settled, truncated (removed)",
            "y_boundaries": "periodic in y"
            if self.config.periodic_y
            else "plane walls at y = 0 and y = depth",
            "discharge": "a removal rule takes particles below the floor by catch_depth",
        }

    def _results_json(self) -> dict[str, Any]:
        results: dict[str, Any] = {}
        for lb, cs in self.cases.items():
            results[lb] = {
                "beverloo": self.beverloo[lb].to_dict() if lb in self.beverloo else None,
                "orifices": [
                    {
                        "orifice_width_m": c.orifice_width,
                        "particles": c.particles,
                        "initial_mass_kg": c.initial_mass,
                        "bulk_density_kg_m3": c.bulk_density,
                        "struck_off_mass_kg": c.struck_off_mass,
                        "flow_rate_kg_s": c.flow_rate,
                        "flow_linearity": c.flow_linearity,
                        "flow_window_s": c.flow_window,
                        "leaked_particles": c.leaked,
                        "times_s": c.times,
                        "discharged_mass_kg": c.discharged_mass,
                        "mass_in_box_kg": c.mass_in_bed,
                        "snapshots": {
                            f"{f:.0%}": {k: v for k, v in sn.items()}
                            for f, sn in c.snapshots.items()
                        },
                        "dt_s": c.dt,
                        "dt_over_limit_max": c.limit_ratio_max,
                        "dt_over_limit_max_since_step": c.limit_ratio_since,
                        "flow_rate_undefined": c.flow_rate_undefined,
                        "wall_seconds": c.wall_seconds,
                        "steps": c.steps,
                    }
                    for c in cs
                ],
            }
        return results

    def _timing_json(self) -> dict[str, Any]:
        return {
            "wall_seconds": self.wall_seconds,
            "steps": {lb: [c.steps for c in cs] for lb, cs in self.cases.items()},
            "particles": {lb: [c.particles for c in cs] for lb, cs in self.cases.items()},
        }

    def _save_fields(self, out: Path) -> None:
        first = {lb: cs[0] for lb, cs in self.cases.items() if cs[0].fields}
        if first:
            arrays: dict[str, Any] = {
                f"{slug(lb)}_{k}": v for lb, c in first.items() for k, v in c.fields.items()
            }
            np.savez(out / "silo_fields.npz", allow_pickle=False, **arrays)
            self.plot_fields(out / "silo_fields.png")
        else:  # no fields (not reached, or read back without them): no other run's beside it
            for f in ("silo_fields.npz", "silo_fields.png"):
                (out / f).unlink(missing_ok=True)

    def plot_fields(self, path: str | Path | None = None) -> Any:
        """The study's Fig. 28: −σ_zz, −σ_xx (kPa) and the solid fraction, averaged over y, at
        30 % discharged; one row per shape (the first orifice width)."""
        first = {lb: cs[0] for lb, cs in self.cases.items() if cs[0].fields}
        fig, axes = subplots(len(first), 3, figsize=(12, 5 * len(first)), squeeze=False)
        for row, (lb, c) in zip(axes, first.items(), strict=True):
            t = float(c.fields["time"][0])
            draw_field(row[0], c.fields, "sigma_zz", f"{lb}: −σ_zz (kPa), t = {t:.2f} s", -1e-3)
            draw_field(row[1], c.fields, "sigma_xx", f"{lb}: −σ_xx (kPa)", -1e-3)
            draw_field(row[2], c.fields, "solid_fraction", f"{lb}: solid fraction")
        return finish(fig, path, dpi=110, notes=self.figure_notes())


def silo(
    config: SiloConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    checkpoint_dir: str | Path | None = None,
    resume: bool = False,
    **overrides: Any,
) -> SiloResult:
    """Discharge for each shape and orifice width of ``config`` (default
    ``SiloConfig.study()``, with ``quick`` ``SiloConfig.quick()``; ``overrides`` replace its
    fields by name), as independent cases on spawned processes. Beverloo (slot form,
    L = depth): with one width, k d for C = ``beverloo_C``; with several, C and k d."""
    cfg = resolve(SiloConfig, config, quick, overrides)
    labels, widths = cfg.labels, cfg.widths
    t0 = time.perf_counter()
    ck = None if checkpoint_dir is None else str(checkpoint_dir)
    one = progress and runs_in_process(processes, len(labels) * len(widths))
    cases = [(lb, replace(cfg, orifice_width=d), one, ck, resume) for lb in labels for d in widths]
    if len(widths) > 1 and ck is not None:
        cases = [
            (lb, c, pr, str(Path(ck) / f"D0_{c.orifice_width * 1e3:g}mm"), rs)
            for lb, c, pr, _, rs in cases
        ]
    res = run_cases(silo_case, cases, processes, "silo" if progress else False)
    by: dict[str, list[SiloCase]] = {}
    for c in res:
        by.setdefault(c.label, []).append(c)
    bev: dict[str, SiloBeverloo] = {}
    for lb, cs in by.items():
        ok = [c for c in cs if np.isfinite(c.flow_rate) and c.flow_rate > 0]
        if not ok:
            continue
        d0 = np.array([c.orifice_width for c in ok])
        rate = np.array([c.flow_rate for c in ok])
        rho = float(np.mean([c.bulk_density for c in ok]))
        several = np.unique(d0).size >= 2
        try:
            fit = beverloo_fit(
                d0,
                rate,
                rho,
                form="slot",
                length=cfg.depth,
                C=None if several else cfg.beverloo_C,
                particle_size=cfg.edge,
            )
        except InvalidParameterError as e:
            nan = float("nan")
            bev[lb] = SiloBeverloo(nan, several, nan, nan, nan, error=str(e))
            continue
        bev[lb] = SiloBeverloo(
            C=fit.C,
            C_fitted=fit.fitted_C,
            kd_m=fit.kd,
            k=float("nan") if fit.k is None else fit.k,
            rms_relative_residual=fit.rms_relative_residual,
        )
    return SiloResult(by, cfg, time.perf_counter() - t0, beverloo=bev)
