"""Scene 6, angle of repose (the study's §4.1, Figs. 12–14) and the cost study (Fig. 15).

Particles fill a conical funnel (outlet closed by a plane) and a cylindrical fill column on top of
it (the jittered lattice of ``_bulk``: overlap-free, random orientations, seeded), settle under
gravity, then the outlet plane is switched off and they discharge onto a flat floor, forming a
heap. Measured per shape: the residual mean translational and angular speeds at the end of
settling, the heap profile (``analysis.heap``: 20 discs overlapping by 50 %) and its angle, and
the wall-clock cost of the whole run relative to spheres (same run, same machine).

Geometry defaults (``docs/scenes.md`` §6): funnel top inner radius 30 mm, outlet radius 10 mm,
height 60 mm, outlet 60 mm above the floor. The study's 6000 particles do not fit into the funnel
as a lattice (spacing 2.1 r_b), so the fill column (radius = funnel top radius) extends above the
funnel as far as needed; its height is reported in the config. The floor is an infinite plane;
particles that rolled beyond ``floor_radius`` (100 mm) are counted and left out of the heap, and
so are particles faster than ``heap_rest_speed`` (0.1 m/s): the stream still falling from a
funnel that has not emptied within the discharge time (the SQ(N4) full run left a quarter of its
particles in the funnel at 3 s; counting the stream made the profile a column above the heap).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray

from .. import materials
from ..analysis import HeapProfile, angle_of_repose, heap_profile
from ..errors import InvalidParameterError
from ..output import arr, finish, num, subplots
from ..quaternions import random as random_quaternions
from ..shapes import EDGE, study_shape
from ..world import TimeStepPolicy, World
from ._bulk import (
    DT,
    StageRunner,
    check_time_step,
    checkpoint,
    lattice_fill,
    residual_speeds,
    restore_world,
    slug,
)
from ._common import run_cases, runs_in_process
from ._scene import SceneConfig, SceneResult, Source, mark_undefined, resolve

LABELS = [
    "sphere",
    "SQ(N4)",
    "SQ(N5)",
    "SQ(N6)",
    "SQ(N7)",
    "SQ(N8)",
    "MS(8)",
    "MS(27)",
    "MS(64)",
]
QUICK_LABELS = ["sphere", "MS(8)"]

Rolling = Literal["none", "cdt", "epsd", "cdt_liggghts"]


@dataclass(frozen=True)
class ReposeConfig(SceneConfig):
    """Scene 6's parameters (lengths in m, times in s, speeds in m/s)."""

    labels: tuple[str, ...] = tuple(LABELS)
    n_particles: int = 6000
    funnel_top_radius: float = 30e-3
    outlet_radius: float = 10e-3  # the corrected spec's (6 mm, 6 edges, let cubes arch)
    funnel_height: float = 60e-3
    outlet_height: float = 60e-3
    floor_radius: float = 100e-3
    settle_time: float = 1.0
    discharge_time: float = 3.0
    # After discharge_time, go on for up to drain_time s until the funnel has emptied (down to
    # drain_fraction of the particles) and the heap has come to rest (the particles on the
    # floor: none faster than heap_rest_speed, their mean below drain_rest_speed); 0: the
    # study's fixed 3 s.
    drain_time: float = 0.0
    drain_fraction: float = 0.005
    drain_rest_speed: float = 0.01
    dt: float = DT  # the step; with the adaptive policy the largest (``_bulk.DT``)
    time_step: TimeStepPolicy = "adaptive"  # World.time_step
    edge: float = EDGE
    friction_pp: float = materials.TABLE1.friction_pp
    friction_pw: float = materials.TABLE1.friction_pw
    rolling: Rolling = "none"  # the study's SQ variant used rolling friction
    rolling_friction: float = 0.0
    n_discs: int = 20
    heap_rest_speed: float = 0.1  # m/s: faster particles below the outlet are the stream
    lattice_margin: float = 0.05
    seed: int = 1
    checkpoint_every: int = 50_000
    chunk: int = 1000

    SCENE: ClassVar[str] = "repose"

    @classmethod
    def quick(cls) -> ReposeConfig:
        """Sphere and MS(8), 300 particles in a funnel of top radius 16 mm, outlet radius 7 mm,
        height 12 mm, outlet 16 mm above the floor, 8 discs, 0.12 s settling and 0.4 s
        discharge. A heap of
        300 particles is only ~4 d high, and discs thinner than about half a particle fall
        between its particle layers (their hulls shrink and the profile zig-zags), so it uses
        8 discs instead of 20 (disc height ~H / 4.5)."""
        return cls(
            variant="quick",
            labels=tuple(QUICK_LABELS),
            n_particles=300,
            funnel_top_radius=16e-3,
            outlet_radius=7e-3,
            funnel_height=12e-3,
            outlet_height=16e-3,
            floor_radius=60e-3,
            settle_time=0.12,
            discharge_time=0.4,
            n_discs=8,
            checkpoint_every=0,
        )

    @classmethod
    def study(cls) -> ReposeConfig:
        """The study's 6000 particles, funnel and times (``docs/scenes.md`` §6)."""
        return cls(variant="study")

    def validate(self) -> None:
        super().validate()
        check_time_step(self.dt, self.time_step)
        for name in ("funnel_top_radius", "outlet_radius", "funnel_height", "outlet_height"):
            if getattr(self, name) <= 0:
                raise InvalidParameterError(f"{name} = {getattr(self, name)}: must be > 0")
        if self.outlet_radius >= self.funnel_top_radius:
            raise InvalidParameterError(
                f"outlet_radius = {self.outlet_radius}: must be < funnel_top_radius"
            )
        if self.n_particles < 10:
            raise InvalidParameterError(f"n_particles = {self.n_particles}: must be >= 10")
        if not self.heap_rest_speed > 0:
            raise InvalidParameterError(f"heap_rest_speed = {self.heap_rest_speed}: must be > 0")
        if self.settle_time < 0:
            raise InvalidParameterError(f"settle_time = {self.settle_time}: must be >= 0")
        if not self.discharge_time > 0:
            raise InvalidParameterError(f"discharge_time = {self.discharge_time}: must be > 0")
        if self.rolling not in ("none", "cdt", "epsd", "cdt_liggghts"):
            raise InvalidParameterError(
                f"rolling = {self.rolling!r}: must be 'none', 'cdt', 'epsd' or 'cdt_liggghts'"
            )
        if self.drain_time < 0:
            raise InvalidParameterError(f"drain_time = {self.drain_time}: must be >= 0")
        if not self.drain_rest_speed > 0:
            raise InvalidParameterError(f"drain_rest_speed = {self.drain_rest_speed}: must be > 0")
        if not 0 <= self.drain_fraction < 1:
            raise InvalidParameterError(
                f"drain_fraction = {self.drain_fraction}: must be in [0, 1)"
            )


@dataclass
class ReposeCase:
    label: str
    particles: int
    residual_speed: float  # mean |v| at the end of settling, m/s
    residual_angular_speed: float  # mean |omega| at the end of settling, rad/s
    profile_r: NDArray[np.float64]
    profile_z: NDArray[np.float64]
    profile_used: NDArray[np.bool_]
    angle_deg: float
    on_heap: int
    in_stream: int  # below the outlet, not beyond the floor, faster than heap_rest_speed
    beyond_floor: int
    in_funnel: int
    fill_top: float
    wall_seconds: float
    steps: int
    discharge_seconds: float = 0.0  # discharge + drain, s
    drained: bool = False  # the drain stage stopped on its condition (funnel empty, heap at rest)
    dt: float = math.nan  # at the end (the adaptive step may have been lowered)
    limit_ratio_max: float = math.nan  # largest dt / stability limit at the checks (StageRunner)
    limit_ratio_since: int = 0  # the world step from which limit_ratio_max covers the checks
    angle_undefined: str = ""  # why angle_deg is NaN (empty where it is defined)

    @property
    def us_per_particle_step(self) -> float:
        return self.wall_seconds / max(1, self.steps * self.particles) * 1e6


def _funnel_radius(cfg: ReposeConfig, z: NDArray[np.float64]) -> NDArray[np.float64]:
    t = np.clip((z - cfg.outlet_height) / cfg.funnel_height, 0.0, 1.0)
    return cfg.outlet_radius + (cfg.funnel_top_radius - cfg.outlet_radius) * t


def build(label: str, cfg: ReposeConfig) -> tuple[World, int, float]:
    """The world with its particles in place (not run); returns (world, closure wall, fill top)."""
    cfg.validate()
    w = World(dt=cfg.dt, gravity=(0.0, 0.0, -9.81), time_step=cfg.time_step)
    mp, mw = materials.setup(w)
    w.set_effects(tangential="history", rolling=cfg.rolling)
    w.set_pair(mp, mp, materials.TABLE1.restitution_pp, cfg.friction_pp, cfg.rolling_friction)
    w.set_pair(mp, mw, materials.TABLE1.restitution_pw, cfg.friction_pw, cfg.rolling_friction)
    if label.endswith(" adv"):
        w.ms_rule = "advanced"
    shape = study_shape(label, cfg.edge)
    sid = w.add_shape(shape)
    rb = shape.bounding_radius
    cos_a = math.cos(math.atan2(cfg.funnel_top_radius - cfg.outlet_radius, cfg.funnel_height))
    clearance = rb * (1 + cfg.lattice_margin) / cos_a

    def inside(p: NDArray[np.float64]) -> NDArray[np.bool_]:
        r = np.hypot(p[:, 0], p[:, 1])
        return r <= _funnel_radius(cfg, p[:, 2]) - clearance

    # Grow the column until it holds n_particles lattice sites.
    rng = np.random.default_rng(cfg.seed)
    r_top = cfg.funnel_top_radius
    top = cfg.outlet_height + cfg.funnel_height
    z_lo = cfg.outlet_height
    while True:
        probe = lattice_fill(
            (-r_top, -r_top, z_lo),
            (r_top, r_top, top),
            rb,
            np.random.default_rng(0),
            cfg.lattice_margin,
            inside,
        )
        if probe.shape[0] >= cfg.n_particles:
            break
        top += 0.25 * cfg.funnel_height
    pos = lattice_fill(
        (-r_top, -r_top, z_lo),
        (r_top, r_top, top),
        rb,
        rng,
        cfg.lattice_margin,
        inside,
        cfg.n_particles,
    )
    w.add_particles(sid, mp, pos, quaternions=random_quaternions(rng, pos.shape[0]))
    fill_top = float(pos[:, 2].max() + rb)
    w.add_plane((0, 0, 0), (0, 0, 1), mw)  # floor
    w.add_cone(
        (0, 0, cfg.outlet_height),
        (0, 0, 1),
        cfg.outlet_radius,
        cfg.funnel_top_radius,
        cfg.funnel_height,
        mw,
    )
    column = fill_top - (cfg.outlet_height + cfg.funnel_height)
    if column > 0:
        w.add_cylinder(
            (0, 0, cfg.outlet_height + cfg.funnel_height),
            (0, 0, 1),
            cfg.funnel_top_radius,
            column + rb,
            mw,
        )
    closure = w.add_plane((0, 0, cfg.outlet_height), (0, 0, 1), mw)
    w.step(0)  # the engine's start rule: the adaptive step starts below the Rayleigh bound
    return w, closure, fill_top


def repose_case(args: tuple[str, ReposeConfig, bool | str, str | None, bool]) -> ReposeCase:
    """(label, config, progress, checkpoint dir or None, resume) → one shape's heap."""
    label, cfg, progress, ckpt_dir, resume = args
    t0 = time.perf_counter()
    w, closure, fill_top = build(label, cfg)
    path, state = checkpoint(ckpt_dir, f"repose_{slug(label)}", resume)
    speeds = np.array([np.nan, np.nan])
    if path is not None and state is not None:
        restore_world(w, path, state)
        speeds = state["settle_speeds"]
    build_seconds = time.perf_counter() - t0
    runner = StageRunner(
        w,
        path,
        cfg.checkpoint_every,
        f"{label}" if progress else False,
        extra=lambda: {"settle_speeds": speeds},
        state=state,
    )
    # The stages are simulated durations: with the adaptive policy the world lowers dt where the
    # packing's stability limit falls below it (StageRunner).
    n_settle = runner.run_for("settle", cfg.settle_time, cfg.chunk)
    if not np.isfinite(speeds).all():
        speeds[:] = residual_speeds(w)
        runner.save()
    if "discharge" not in runner.done:  # a resume has it closed already in its checkpoint
        w.set_wall_active(closure, False)
    n_dis = runner.run_for("discharge", cfg.discharge_time, cfg.chunk)

    def drained() -> bool:
        split = _split(w.positions, w.velocities, cfg)
        if split.in_funnel.sum() > cfg.drain_fraction * w.n_particles:
            return False
        floor = split.speed[~split.in_funnel & ~split.beyond]
        return bool(
            floor.size and floor.max() < cfg.heap_rest_speed and floor.mean() < cfg.drain_rest_speed
        )

    ran = runner.run_for("drain", cfg.drain_time, cfg.chunk, until=drained)
    stopped_drained = "drain:ran" in runner.done
    heap = measure_heap(w.positions, w.velocities, label, cfg)
    wall = runner.wall_seconds + build_seconds
    return ReposeCase(
        label=label,
        particles=w.n_particles,
        residual_speed=float(speeds[0]),
        residual_angular_speed=float(speeds[1]),
        profile_r=heap.profile.r,
        profile_z=heap.profile.z,
        profile_used=heap.used,
        angle_deg=heap.angle_deg,
        on_heap=heap.on_heap,
        in_stream=heap.in_stream,
        beyond_floor=heap.beyond_floor,
        in_funnel=heap.in_funnel,
        fill_top=fill_top,
        wall_seconds=wall,
        steps=n_settle + n_dis + ran,
        discharge_seconds=runner.seconds("discharge") + runner.seconds("drain"),
        drained=stopped_drained,
        dt=w.dt,
        limit_ratio_max=runner.limit_ratio_max,
        limit_ratio_since=runner.limit_ratio_since,
        angle_undefined=heap.undefined,
    )


@dataclass(frozen=True)
class _Split:
    """The particles at one instant: speeds, and which are in the funnel and beyond the floor."""

    speed: NDArray[np.float64]
    in_funnel: NDArray[np.bool_]
    beyond: NDArray[np.bool_]


def _split(pos: NDArray[np.float64], vel: NDArray[np.float64], cfg: ReposeConfig) -> _Split:
    in_funnel = pos[:, 2] > cfg.outlet_height
    beyond = (~in_funnel) & (np.hypot(pos[:, 0], pos[:, 1]) > cfg.floor_radius)
    return _Split(np.linalg.norm(vel, axis=1), in_funnel, beyond)


@dataclass(frozen=True)
class HeapMeasure:
    """The heap of one final state, by the scene's rule (``measure_heap``)."""

    profile: HeapProfile
    angle_deg: float  # NaN where undefined
    used: NDArray[np.bool_]  # the discs the line was fitted to
    undefined: str  # why the angle is NaN (empty where it is defined)
    on_heap: int
    in_stream: int
    beyond_floor: int
    in_funnel: int


def measure_heap(
    positions: NDArray[np.float64], velocities: NDArray[np.float64], label: str, cfg: ReposeConfig
) -> HeapMeasure:
    """The heap of particles of shape ``label`` at ``positions`` with ``velocities`` (m, m/s;
    any code's): those below the outlet, within the floor's radius and slower than
    ``heap_rest_speed``; the profile of ``cfg.n_discs`` discs and its angle. A funnel not yet
    empty still feeds a falling stream onto the heap: that stream is left out."""
    pos = np.asarray(positions, dtype=np.float64)
    sp = _split(pos, np.asarray(velocities, dtype=np.float64), cfg)
    moving = sp.speed >= cfg.heap_rest_speed
    stream = (~sp.in_funnel) & (~sp.beyond) & moving
    heap = (~sp.in_funnel) & (~sp.beyond) & (~moving)
    angle, used, why = float("nan"), np.zeros(cfg.n_discs, dtype=bool), ""
    if heap.sum() < 3:  # a jammed outlet
        zero = np.zeros(cfg.n_discs)
        prof = HeapProfile(zero, zero, zero, zero.astype(np.int64), zero, zero)
        why = f"only {int(heap.sum())} particles reached the floor and came to rest: no heap"
    else:
        prof = heap_profile(pos[heap], n_discs=cfg.n_discs)
        # A monolayer has no slope, even where a line can be fitted to its centres.
        why = _monolayer(pos[heap], study_shape(label, cfg.edge))
        if not why:
            try:
                fit = angle_of_repose(prof)
                angle, used = fit.angle_deg, fit.used
            except InvalidParameterError as e:
                why = f"no line could be fitted to the heap profile ({e})"
    return HeapMeasure(
        profile=prof,
        angle_deg=angle,
        used=used,
        undefined=why,
        on_heap=int(heap.sum()),
        in_stream=int(stream.sum()),
        beyond_floor=int(sp.beyond.sum()),
        in_funnel=int(sp.in_funnel.sum()),
    )


def _monolayer(heap: NDArray[np.float64], shape: Any) -> str:
    """Why the heap's centres ``heap`` have no angle if they lie in a monolayer (the particles
    spread over the floor, no heap stands: their heights span less than one particle size),
    else ""."""
    height = float(np.ptp(heap[:, 2])) if heap.shape[0] else 0.0
    d = 2 * shape.bounding_radius
    if height < d:
        return (
            f"the {heap.shape[0]} particles spread into a monolayer on the floor (centres "
            f"within {height * 1e3:.2f} mm of height, under one particle size {d * 1e3:.2f} mm): "
            "no heap stands, so there is no slope (spheres without rolling resistance roll flat)"
        )
    return ""


@dataclass
class ReposeResult(SceneResult):
    """The heaps by shape label."""

    cases: dict[str, ReposeCase]
    config: ReposeConfig
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "repose"
    CONFIG: ClassVar[type[SceneConfig]] = ReposeConfig

    @classmethod
    def _cases_from(cls, doc: dict[str, Any], fields_: dict[str, Any]) -> dict[str, ReposeCase]:
        return {
            k: ReposeCase(
                label=k,
                particles=int(r["particles"]),
                residual_speed=num(r["residual_mean_speed_m_s"]),
                residual_angular_speed=num(r["residual_mean_angular_speed_rad_s"]),
                profile_r=arr(r["profile_r_m"]),
                profile_z=arr(r["profile_z_m"]),
                profile_used=arr(r["profile_used_in_fit"], np.bool_),
                angle_deg=num(r["repose_angle_deg"]),
                on_heap=int(r["particles_on_heap"]),
                in_stream=int(r["particles_in_stream"]),
                beyond_floor=int(r["particles_beyond_floor"]),
                in_funnel=int(r["particles_left_in_funnel"]),
                fill_top=num(r["fill_top_m"]),
                wall_seconds=num(r["wall_seconds"]),
                steps=int(r["steps"]),
                discharge_seconds=num(r["discharge_seconds"]),
                drained=bool(r["drained"]),
                dt=num(r["dt_s"]),
                limit_ratio_max=num(r["dt_over_limit_max"]),
                limit_ratio_since=int(r["dt_over_limit_max_since_step"]),
                angle_undefined=str(r["repose_angle_undefined"]),
            )
            for k, r in doc["results"].items()
        }

    @property
    def angles(self) -> dict[str, float]:
        """The angle of repose (°) by shape label (NaN where undefined: ``angle_undefined``)."""
        return {k: c.angle_deg for k, c in self.cases.items()}

    @property
    def relative_costs(self) -> dict[str, float]:
        """Each shape's wall time over the sphere case's (none without a sphere case)."""
        base = self.cases.get("sphere")
        if base is None:
            return {}
        return {k: c.wall_seconds / base.wall_seconds for k, c in self.cases.items()}

    def table(self) -> str:
        rel = self.relative_costs
        lines = [
            f"{'shape':<10}{'angle °':>9}{'heap':>7}{'lost':>6}{'<|v|> m/s':>12}"
            f"{'<|w|> rad/s':>13}{'wall s':>9}{'x sphere':>10}{'dt/lim':>8}"
        ]
        for k, c in self.cases.items():
            lines.append(
                f"{k:<10}{c.angle_deg:>9.2f}{c.on_heap:>7d}{c.beyond_floor:>6d}"
                f"{c.residual_speed:>12.2e}{c.residual_angular_speed:>13.2e}"
                f"{c.wall_seconds:>9.1f}{rel.get(k, float('nan')):>10.2f}"
                f"{c.limit_ratio_max:>8.2f}"
            )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        fig, (a1, a2, a3) = subplots(1, 3, figsize=(14, 4))
        for k, c in self.cases.items():
            ok = c.profile_r > 0
            a1.plot(c.profile_r[ok] * 1e3, c.profile_z[ok] * 1e3, "o-", ms=3, label=k)
        a1.set_xlabel("r (mm)")
        a1.set_ylabel("z (mm)")
        a1.set_title("heap profiles")
        a1.legend(fontsize=7)
        labels = list(self.cases)
        a2.plot(range(len(labels)), [self.cases[k].angle_deg for k in labels], "o")
        undefined = []
        for i, k in enumerate(labels):
            c = self.cases[k]
            if not math.isfinite(c.angle_deg):
                mark_undefined(a2, i, "undefined")
                undefined.append(f"{k}: angle of repose undefined: {c.angle_undefined}")
        a2.set_xticks(range(len(labels)), labels, rotation=45, fontsize=8)
        a2.set_xlim(-0.5, len(labels) - 0.5)
        a2.set_ylabel("angle of repose (°)")
        a2.set_title("angle against shape")
        rel = self.relative_costs
        a3.bar(range(len(rel)), list(rel.values()))
        a3.set_xticks(range(len(rel)), list(rel), rotation=45, fontsize=8)
        if not rel:
            msg = "no sphere case among these runs\n(Fig. 15 on one bed: dem-shapes bench cost)"
            a3.text(0.5, 0.5, msg, ha="center", va="center", transform=a3.transAxes)
        a3.set_ylabel("wall time / sphere wall time")
        a3.set_title("cost against shape (Fig. 15)")
        for a in (a1, a2, a3):
            a.grid(alpha=0.3)
        return finish(fig, path, dpi=120, notes=self.figure_notes(undefined))

    def _method(self) -> dict[str, str]:
        return {
            "fill": "jittered lattice in funnel + fill column (scenes/_bulk.py), random "
            "orientations",
            "floor": "infinite plane at z = 0; particles beyond floor_radius left out of the heap",
        }

    def _results_json(self) -> dict[str, Any]:
        rel = self.relative_costs
        return {
            k: {
                "repose_angle_deg": c.angle_deg,
                "repose_angle_undefined": c.angle_undefined,
                "profile_r_m": c.profile_r,
                "profile_z_m": c.profile_z,
                "profile_used_in_fit": c.profile_used,
                "residual_mean_speed_m_s": c.residual_speed,
                "residual_mean_angular_speed_rad_s": c.residual_angular_speed,
                "particles": c.particles,
                "particles_on_heap": c.on_heap,
                "particles_in_stream": c.in_stream,
                "particles_beyond_floor": c.beyond_floor,
                "particles_left_in_funnel": c.in_funnel,
                "fill_top_m": c.fill_top,
                "discharge_seconds": c.discharge_seconds,
                "drained": c.drained,
                "dt_s": c.dt,
                "dt_over_limit_max": c.limit_ratio_max,
                "dt_over_limit_max_since_step": c.limit_ratio_since,
                "wall_seconds": c.wall_seconds,
                "steps": c.steps,
                "us_per_particle_step": c.us_per_particle_step,
                "cost_relative_to_sphere": rel.get(k),
            }
            for k, c in self.cases.items()
        }

    def _timing_json(self) -> dict[str, Any]:
        return {
            "wall_seconds": self.wall_seconds,
            "steps": {k: c.steps for k, c in self.cases.items()},
            "particles": {k: c.particles for k, c in self.cases.items()},
        }


def repose(
    config: ReposeConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = 1,
    progress: bool = True,
    checkpoint_dir: str | Path | None = None,
    resume: bool = False,
    **overrides: Any,
) -> ReposeResult:
    """Heap and cost for each shape of ``config`` (default ``ReposeConfig.study()``, with
    ``quick`` ``ReposeConfig.quick()``; ``overrides`` replace its fields by name). The cost is
    each case's wall time over the sphere case's; ``processes = 1`` (default) runs the cases
    one after another so the timings do not share the cores. Checkpoints go to
    ``checkpoint_dir`` (the study variant every 50 000 steps); ``resume`` restarts each shape
    from its last one."""
    cfg = resolve(ReposeConfig, config, quick, overrides)
    t0 = time.perf_counter()
    ck = None if checkpoint_dir is None else str(checkpoint_dir)
    prog: bool | str = bool(progress) and runs_in_process(processes, len(cfg.labels))
    res = run_cases(repose_case, [(lb, cfg, prog, ck, resume) for lb in cfg.labels], processes)
    return ReposeResult({c.label: c for c in res}, cfg, time.perf_counter() - t0)
