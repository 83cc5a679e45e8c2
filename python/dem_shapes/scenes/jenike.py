"""Scene 7, Jenike direct shear (the study's §4.2, Figs. 16–25).

A split cylindrical cell: a fixed base (cylinder closed at the bottom), a ring on top of it (an
open cylinder that extends upwards as the filling mould) and a lid (a plane under a servo). The
cell is filled from a jittered lattice (``_bulk``), the particles settle, those whose centre is
above the top of the ring are struck off (removed), the lid is put on and held at σ_v by the
servo (consolidation); then the ring moves along x at constant speed for a shear displacement D
while the lid keeps σ_v. Packings: ``dense`` (μ_pp = 0 while filling, the study's value from
consolidation on) and ``loose`` (μ_pp throughout).

Measured: particles and mass in the sample, porosity from the lid height at D = 0 and at the end
and its relative change, lid displacement and τ = −F_x(ring + flange + lid) / A against D, Φ_p
and the residual strength (``analysis.shear``), each particle's cumulative rotation during shear
(``analysis.rotation``, integrated sample to sample) and its distribution, and the lid load
during consolidation (the servo check).

Servo gains: the lid load includes the damping of every lid contact in parallel, so the
proportional gain is divided by the expected number of lid contacts (A / d²):
kp = ``servo_gain`` / (A / d²) (m/s)/N; ``servo_gain`` = 2 keeps kp × Σγ_n well below 1.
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
from .._core import Region
from ..analysis import (
    CELL_WALLS,
    CellForceBalance,
    cell_force_balance,
    distribution,
    porosity_from_lid,
    relative_change_percent,
    rotation_increments,
    shear_strength,
)
from ..errors import CheckpointError, InvalidParameterError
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
    particle_volumes,
    restore_world,
    slug,
    solid_density,
)
from ._common import run_cases, runs_in_process
from ._fields import FieldSpec, draw_field, draw_network, mid_section
from ._scene import SceneConfig, SceneResult, Source, mark_undefined, resolve

LABELS = ["SQ(N4)", "SQ(N6)", "SQ(N8)", "MS(8)", "MS(27)", "MS(64)"]
QUICK_LABELS = ["sphere"]
Packing = Literal["dense", "loose"]
PACKINGS: list[Packing] = ["dense", "loose"]


@dataclass(frozen=True)
class JenikeConfig(SceneConfig):
    """Scene 7's parameters (lengths in m, stress in Pa, speeds in m/s, times in s);
    ``packings``: "dense" (μ_pp = 0 while filling) and/or "loose" (μ_pp throughout)."""

    labels: tuple[str, ...] = tuple(LABELS)
    packings: tuple[Packing, ...] = ("dense", "loose")
    diameter: float = 60e-3
    base_height: float = 15e-3
    ring_height: float = 15e-3
    normal_stress: float = 10e3
    ring_speed: float = 2e-3
    shear_displacement: float = 6e-3
    fill_fraction: float = 0.65  # lattice sites = fill_fraction x cell volume / particle volume
    settle_time: float = 0.4
    consolidation_time: float = 0.2
    # The step; with the adaptive policy the largest: it starts at min(dt, 0.9 x 0.2 Rayleigh
    # times) and is lowered as the packing's stability limit falls (to 0.14 of it for MS(64)
    # in the half-size cell)
    dt: float = DT
    time_step: TimeStepPolicy = "adaptive"  # World.time_step
    edge: float = EDGE
    friction_pp: float = materials.TABLE1.friction_pp
    friction_pw: float = materials.TABLE1.friction_pw
    servo_gain: float = 2.0
    servo_v_max: float = 0.05
    lattice_margin: float = 0.05
    sample_every: int = 2500
    cg_width: float = 1.5  # coarse-graining width w / d (d < w < 2 d)
    seed: int = 1
    checkpoint_every: int = 50_000
    chunk: int = 500

    @property
    def area(self) -> float:
        return math.pi * (self.diameter / 2) ** 2

    @property
    def cell_top(self) -> float:
        return self.base_height + self.ring_height

    @property
    def lid_force(self) -> float:
        """The lid servo's target, σ_v × area."""
        return self.normal_stress * self.area

    @property
    def servo_kp(self) -> float:
        """servo_gain / (A / d²): the lid's contacts act in parallel (ARCHITECTURE.md)."""
        return self.servo_gain / (self.area / self.edge**2)

    SCENE: ClassVar[str] = "jenike"
    NOT_VARIANT: ClassVar[tuple[str, ...]] = SceneConfig.NOT_VARIANT + ("packings",)

    @classmethod
    def quick(cls) -> JenikeConfig:
        """Spheres in a 16 mm cell, base and ring 5 mm, the ring at 20 mm/s for D = 2 mm (the
        study's σ_v = 10 kPa)."""
        return cls(
            variant="quick",
            labels=tuple(QUICK_LABELS),
            diameter=16e-3,
            base_height=5e-3,
            ring_height=5e-3,
            ring_speed=20e-3,
            shear_displacement=2e-3,
            settle_time=0.12,
            consolidation_time=0.08,
            sample_every=200,
            checkpoint_every=0,
        )

    @classmethod
    def half(cls) -> JenikeConfig:
        """A cell of half the study's size (30 mm, 7.5 + 7.5 mm: an eighth of the particles)
        with the ring at 20 mm/s, still quasi-static (inertial number about 5e-3 with the shear
        band ~5 mm thick), to the study's D = 6 mm: the study's trends across shapes and
        packings in minutes per case instead of hours."""
        return cls(
            variant="half",
            diameter=30e-3,
            base_height=7.5e-3,
            ring_height=7.5e-3,
            ring_speed=20e-3,
            shear_displacement=6e-3,
            settle_time=0.2,
            consolidation_time=0.1,
            sample_every=250,
            checkpoint_every=0,
        )

    @classmethod
    def study(cls) -> JenikeConfig:
        """The study's cell: 60 mm, 15 + 15 mm, the ring at 2 mm/s to D = 6 mm."""
        return cls(variant="study")

    def validate(self) -> None:
        super().validate()
        check_time_step(self.dt, self.time_step)
        if not self.packings or any(p not in PACKINGS for p in self.packings):
            raise InvalidParameterError(
                f"packings = {self.packings}: each must be one of {PACKINGS}"
            )
        for name in (
            "diameter",
            "base_height",
            "ring_height",
            "normal_stress",
            "ring_speed",
            "shear_displacement",
            "fill_fraction",
            "servo_gain",
            "servo_v_max",
        ):
            if not getattr(self, name) > 0:
                raise InvalidParameterError(f"{name} = {getattr(self, name)}: must be > 0")
        if self.sample_every < 1:
            raise InvalidParameterError(f"sample_every = {self.sample_every}: must be >= 1")


@dataclass
class JenikeCase:
    label: str
    packing: str
    particles: int
    mass: float
    porosity_initial: float
    porosity_final: float
    porosity_change_percent: float
    consolidation_time: NDArray[np.float64]
    consolidation_load: NDArray[np.float64]  # lid force F_z from the wall loads, N
    target_force: float
    displacement: NDArray[np.float64]  # D, m
    lid_displacement: NDArray[np.float64]  # lid z − lid z at D = 0, m (up: dilation)
    tau: NDArray[np.float64]  # Pa, −(F_x ring + ring flange + lid) / A: the upper half's resistance
    lid_load: NDArray[np.float64]  # N, during shear
    peak_friction_angle_deg: float
    tau_max: float
    residual_tau: float
    rotation: NDArray[np.float64]  # |θ_i| at the end, turns
    rotation_heights: NDArray[np.float64]  # z of each particle at D = 0
    escaped: int  # particles outside the cell (base, ring, below the lid) at the end
    section: dict[str, NDArray[np.float64]]  # mid-section fields at the end (``_fields``)
    wall_seconds: float
    steps: int
    dt: float  # at the end
    dt_initial: float = math.nan  # at the start (the adaptive policy's start: at most cfg.dt)
    limit_ratio_max: float = math.nan  # largest dt / stability limit at the checks (StageRunner)
    limit_ratio_since: int = 0  # the world step from which limit_ratio_max covers the checks
    # the walls' loads through the shear (analysis.cell_force_balance); None where not recorded
    force_balance: CellForceBalance | None = None


def build(label: str, cfg: JenikeConfig) -> tuple[World, dict[str, int], list[Any]]:
    """The filled cell before settling: world, wall and material
    ids, the shapes by id."""
    cfg.validate()
    w = World(dt=cfg.dt, gravity=(0.0, 0.0, -9.81), time_step=cfg.time_step)
    mp, mw = materials.setup(w)
    w.set_pair(mp, mw, materials.TABLE1.restitution_pw, cfg.friction_pw)
    if label.endswith(" adv"):
        w.ms_rule = "advanced"
    shape = study_shape(label, cfg.edge)
    sid = w.add_shape(shape)
    rb = shape.bounding_radius
    r_cell = cfg.diameter / 2
    n_target = int(cfg.fill_fraction * cfg.area * cfg.cell_top / shape.volume * 1.05)
    rng = np.random.default_rng(cfg.seed)

    def inside(p: NDArray[np.float64]) -> NDArray[np.bool_]:
        return np.hypot(p[:, 0], p[:, 1]) <= r_cell - rb * (1 + cfg.lattice_margin)

    top = cfg.cell_top
    while True:
        pos = lattice_fill(
            (-r_cell, -r_cell, 0.0),
            (r_cell, r_cell, top),
            rb,
            rng,
            cfg.lattice_margin,
            inside,
            n_target,
        )
        if pos.shape[0] >= n_target:
            break
        top *= 1.3
    w.add_particles(sid, mp, pos, quaternions=random_quaternions(rng, pos.shape[0]))
    base = w.add_cylinder((0, 0, 0), (0, 0, 1), r_cell, cfg.base_height, mw, closed_bottom=True)
    mould = max(top, cfg.cell_top) - cfg.base_height + 2 * rb
    ring = w.add_cylinder((0, 0, cfg.base_height), (0, 0, 1), r_cell, mould, mw)
    # The flanges of the split plane: the base's rim carries the part of the ring that overhangs
    # it, and the ring's rim covers the part of the base it uncovers. Without them the sample
    # runs out of both crescents as the ring moves (it did: 16 % of a full run fell out).
    outer = r_cell + cfg.shear_displacement + 4 * rb
    flange = annulus(r_cell, outer, cfg.base_height)
    base_flange = w.add_mesh(*flange, mw)
    ring_flange = w.add_mesh(*flange, mw)
    w.step(0)  # the engine's start rule: the adaptive step starts below the Rayleigh bound
    ids = {
        "base": base,
        "ring": ring,
        "base_flange": base_flange,
        "ring_flange": ring_flange,
        "particle_material": mp,
        "wall_material": mw,
    }
    return w, ids, [shape]


def annulus(
    r_in: float, r_out: float, z: float, k: int = 96
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A flat ring r_in … r_out at height z about the z axis, as a triangle mesh: the hole's
    polygon circumscribes the circle r_in (its chords stay outside the cell)."""
    t = 2 * np.pi * np.arange(k) / k
    r_hole = r_in / np.cos(np.pi / k)

    def circle(r: float) -> NDArray[np.float64]:
        return np.stack([r * np.cos(t), r * np.sin(t), np.full(k, z)], axis=1)

    vertices = np.concatenate([circle(r_hole), circle(r_out)])
    i = np.arange(k)
    j = (i + 1) % k
    triangles = np.concatenate([np.stack([i, k + i, k + j], 1), np.stack([i, k + j, j], 1)])
    return vertices, triangles.astype(np.int64)


def escaped_particles(w: World, cfg: JenikeConfig, shift: float, lid: int) -> int:
    """How many particle centres lie outside the cell: not inside the base (below the split
    plane, within the base's radius), nor inside the ring (above it, within the ring's radius
    about its shifted axis, below the lid)."""
    x = w.positions
    r = 0.5 * cfg.diameter
    below = x[:, 2] < cfg.base_height
    in_base = below & (x[:, 2] > 0) & (np.hypot(x[:, 0], x[:, 1]) < r)
    in_ring = (
        ~below & (x[:, 2] < w.wall_positions[lid, 2]) & (np.hypot(x[:, 0] - shift, x[:, 1]) < r)
    )
    return int(np.count_nonzero(~(in_base | in_ring)))


def strike_off_and_load(
    w: World, cfg: JenikeConfig, rb: float, wall_material: int
) -> tuple[int, float]:
    """Remove every particle whose centre is above the ring's top, put the lid on just above
    the highest one left and start its servo at σ_v × area; returns (lid wall id, lid z)."""
    w.remove_in_region(Region.half_space((0, 0, cfg.cell_top), (0, 0, 1)))
    z0 = float(w.positions[:, 2].max() + rb * 1.05)
    lid = w.add_plane((0, 0, z0), (0, 0, -1), wall_material)
    w.set_wall_servo(
        lid, (0, 0, -1), kp=cfg.servo_kp, v_max=cfg.servo_v_max, target_force=cfg.lid_force
    )
    return lid, z0


@dataclass(frozen=True)
class RestCheck:
    """How still a consolidated packing is under the lid (``consolidated_rest``)."""

    label: str
    dt: float  # at the end (the adaptive step may have been lowered)
    mean_speed_max: float  # m/s, the largest mean |v| over the window's samples
    lid_creep: float  # m, how far the lid moved over the window
    lid_load_error: float  # |lid load / target − 1| at the end
    wall_seconds_per_simulated_second: float
    dt_initial: float = math.nan  # at the start (the adaptive policy's start: at most cfg.dt)


def _advance(w: World, duration: float, chunk: int = 1000) -> None:
    """Step ``w`` for ``duration`` simulated seconds, in chunks (its policy may lower dt)."""
    end = w.time + duration
    while (n := round((end - w.time) / w.dt)) > 0:
        w.step(min(n, chunk))


def consolidated_rest(
    label: str,
    cfg: JenikeConfig | None = None,
    hold: float = 0.1,
    window: float = 0.1,
    samples: int = 10,
) -> RestCheck:
    """Fill and settle the cell with friction on (``cfg.friction_pp``), put the servo lid on,
    hold σ_v for ``hold`` seconds, then measure over ``window`` seconds how much the packing
    still moves. A packing under a constant load with e < 1 must come to rest: a lid that keeps
    creeping or particles that keep moving are energy from nowhere (a time step too large for
    the contacts). ``cfg``: the cell and its step (``dt``, ``time_step``), default
    ``JenikeConfig.quick()``."""
    cfg = cfg if cfg is not None else JenikeConfig.quick()
    w, ids, shapes = build(label, cfg)
    dt_initial = w.dt
    mp, mw = ids["particle_material"], ids["wall_material"]
    w.set_pair(mp, mp, materials.TABLE1.restitution_pp, cfg.friction_pp)
    t0 = time.perf_counter()
    _advance(w, cfg.settle_time)
    lid, _ = strike_off_and_load(w, cfg, shapes[0].bounding_radius, mw)
    _advance(w, hold)
    z0 = float(w.wall_positions[lid, 2])
    speeds = []
    for _ in range(samples):
        _advance(w, window / samples)
        speeds.append(float(np.linalg.norm(w.velocities, axis=1).mean()))
    wall = time.perf_counter() - t0
    return RestCheck(
        label=label,
        dt=w.dt,
        mean_speed_max=max(speeds),
        lid_creep=abs(float(w.wall_positions[lid, 2]) - z0),
        lid_load_error=abs(float(w.wall_forces[lid, 2]) / cfg.lid_force - 1.0),
        wall_seconds_per_simulated_second=wall / w.time,
        dt_initial=dt_initial,
    )


def jenike_case(args: tuple[str, str, JenikeConfig, bool | str, str | None, bool]) -> JenikeCase:
    """(label, packing, config, progress, checkpoint dir, resume) → one shear test."""
    label, packing, cfg, progress, ckpt_dir, resume = args
    if packing not in PACKINGS:
        raise InvalidParameterError(f"packing = {packing!r}: must be one of {PACKINGS}")
    t0 = time.perf_counter()
    path, state = checkpoint(ckpt_dir, f"jenike_{slug(label)}_{packing}", resume)
    w, ids, shapes = build(label, cfg)
    mp, mw, ring = ids["particle_material"], ids["wall_material"], ids["ring"]
    e_pp = materials.TABLE1.restitution_pp
    w.set_pair(mp, mp, e_pp, 0.0 if packing == "dense" else cfg.friction_pp)
    rb = shapes[0].bounding_radius
    rec: dict[str, Any] = {
        "lid_id": np.array(-1),
        "lid_z0": np.array(np.nan),
        "lid_at_D0": np.array(np.nan),
        "c_t": np.zeros(0),
        "c_load": np.zeros(0),
        "D": np.zeros(0),
        "lid": np.zeros(0),
        "fx": np.zeros(0),
        "s_load": np.zeros(0),
        "theta": np.zeros((0, 3)),
        "q_prev": np.zeros((0, 4)),
        "z_at_D0": np.zeros(0),
        "dt_initial": np.array(w.dt),
    }
    # The walls' loads for the force balance: a checkpoint from before they were recorded
    # resumes without them (its balance covers the samples from the resume on).
    balance: dict[str, Any] = {
        "fb_D": np.zeros(0),
        "fb_f": np.zeros((0, len(CELL_WALLS), 3)),
        "fb_upper": np.zeros(0),
    }
    if path is not None and state is not None:
        balance.update({k: state[k] for k in balance if k in state})
        restore_world(w, path, state)  # walls, lid and servo included, struck-off gone
        missing = [k for k in rec if k not in state]
        if missing:
            raise CheckpointError(
                f"{path}: the scene record lacks {missing} (another layout); start the case "
                "again without resume"
            )
        for k in rec:
            rec[k] = state[k]
    runner = StageRunner(
        w,
        path,
        cfg.checkpoint_every,
        f"{label} {packing}" if progress else False,
        extra=lambda: rec | balance,
        state=state,
    )
    build_seconds = time.perf_counter() - t0
    n_settle = runner.run_for("settle", cfg.settle_time, cfg.chunk)

    # Strike off every particle whose centre is above the top of the ring, put the lid on and
    # start its servo (on a resume past this point all of it is in the engine checkpoint).
    if int(rec["lid_id"]) < 0:
        lid, z0 = strike_off_and_load(w, cfg, rb, mw)
        rec["lid_z0"], rec["lid_id"] = np.array(z0), np.array(lid)
    lid = int(rec["lid_id"])
    w.set_pair(mp, mp, e_pp, cfg.friction_pp)  # dense: friction on from consolidation

    def sample_consolidation() -> None:
        rec["c_t"] = np.append(rec["c_t"], runner.time_done.get("consolidate", 0.0))
        rec["c_load"] = np.append(rec["c_load"], w.wall_forces[lid, 2])

    n_cons = runner.run_for("consolidate", cfg.consolidation_time, cfg.chunk, sample_consolidation)
    if not np.isfinite(rec["lid_at_D0"]):
        rec["lid_at_D0"] = np.array(float(w.wall_positions[lid, 2]))
        rec["z_at_D0"] = w.positions[:, 2]
    # The lid rides with the ring (in a Jenike cell it sits inside the ring and is driven with
    # it through the bracket); its vertical motion is the servo's.
    if "shear" not in runner.done:
        for wall in (ring, ids["ring_flange"], lid):
            w.set_wall_motion(wall, velocity=(cfg.ring_speed, 0.0, 0.0))
    x0 = 0.0

    def sample_shear() -> None:
        # theta from the orientation changes, not from samples of omega: those alias the
        # rattling of caged particles into a random walk (analysis/rotation.py).
        q = w.quaternions
        if rec["theta"].shape[0] == 0:
            rec["theta"] = np.zeros((q.shape[0], 3))
        else:
            # (warns when the outputs are too far apart: lower sample_every)
            rec["theta"] = rec["theta"] + rotation_increments(rec["q_prev"], q)
        rec["q_prev"] = q
        rec["D"] = np.append(rec["D"], w.wall_positions[ring, 0] - x0)
        rec["lid"] = np.append(rec["lid"], w.wall_positions[lid, 2] - rec["lid_at_D0"])
        f = w.wall_forces
        rec["fx"] = np.append(rec["fx"], f[ring, 0] + f[ids["ring_flange"], 0] + f[lid, 0])
        rec["s_load"] = np.append(rec["s_load"], w.wall_forces[lid, 2])
        walls = [ids[k] for k in CELL_WALLS[:-1]] + [lid]
        balance["fb_D"] = np.append(balance["fb_D"], rec["D"][-1])
        balance["fb_f"] = np.concatenate([balance["fb_f"], f[walls][None]])
        above = w.positions[:, 2] > cfg.base_height
        balance["fb_upper"] = np.append(balance["fb_upper"], w.masses[above].sum())

    if rec["D"].size == 0:
        sample_shear()
    shear_time = cfg.shear_displacement / cfg.ring_speed
    n_shear = runner.run_for("shear", shear_time, cfg.sample_every, sample_shear)

    # Figs. 19 and 25: porosity, horizontal stress and force network in the mid-section y = 0
    # at the end of shear (one snapshot, computed on the final state, so a resume redoes it).
    vol = particle_volumes(w, shapes)
    rho_s = solid_density(w, shapes)
    r_cell = 0.5 * cfg.diameter
    spec = FieldSpec(
        (-r_cell, r_cell + cfg.shear_displacement),
        (0.0, float(w.wall_positions[lid, 2])),
        0.5 * cfg.edge,
        cfg.cg_width * cfg.edge,
        rho_s,
    )
    section = mid_section(w, spec, cfg.edge)
    lid0 = float(rec["lid_at_D0"])
    phi0 = float(porosity_from_lid(vol, cfg.area, lid0))
    phi1 = float(porosity_from_lid(vol, cfg.area, lid0 + float(rec["lid"][-1])))
    tau = -rec["fx"] / cfg.area
    st = shear_strength(rec["D"], tau, cfg.normal_stress)
    return JenikeCase(
        label=label,
        packing=packing,
        particles=w.n_particles,
        mass=float(w.masses.sum()),
        porosity_initial=phi0,
        porosity_final=phi1,
        porosity_change_percent=relative_change_percent(phi0, phi1),
        consolidation_time=rec["c_t"],
        consolidation_load=rec["c_load"],
        target_force=cfg.lid_force,
        displacement=rec["D"],
        lid_displacement=rec["lid"],
        tau=tau,
        lid_load=rec["s_load"],
        peak_friction_angle_deg=st.peak_friction_angle_deg,
        tau_max=st.tau_max,
        residual_tau=st.residual,
        rotation=np.linalg.norm(rec["theta"], axis=1),
        rotation_heights=rec["z_at_D0"],
        escaped=escaped_particles(w, cfg, float(w.wall_positions[ring, 0]), lid),
        section=section,
        wall_seconds=runner.wall_seconds + build_seconds,
        steps=n_settle + n_cons + n_shear,
        dt=w.dt,
        dt_initial=float(rec["dt_initial"]),
        limit_ratio_max=runner.limit_ratio_max,
        limit_ratio_since=runner.limit_ratio_since,
        force_balance=(
            cell_force_balance(
                balance["fb_D"], balance["fb_f"], balance["fb_upper"], w.masses.sum(), cfg.area
            )
            if balance["fb_D"].size
            else None
        ),
    )


@dataclass
class JenikeResult(SceneResult):
    """The shear tests by (shape label, packing)."""

    cases: dict[tuple[str, str], JenikeCase]
    config: JenikeConfig
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "jenike"
    CONFIG: ClassVar[type[SceneConfig]] = JenikeConfig

    @classmethod
    def _cases_from(
        cls, doc: dict[str, Any], fields_: dict[str, Any]
    ) -> dict[tuple[str, str], JenikeCase]:
        cases: dict[tuple[str, str], JenikeCase] = {}
        for lb, per in doc["results"].items():
            for pk, r in per.items():
                pre = f"{slug(lb)}_{pk}_"
                cases[(lb, pk)] = JenikeCase(
                    label=lb,
                    packing=pk,
                    particles=int(r["particles"]),
                    mass=num(r["mass_kg"]),
                    porosity_initial=num(r["porosity_initial"]),
                    porosity_final=num(r["porosity_final"]),
                    porosity_change_percent=num(r["porosity_change_percent"]),
                    consolidation_time=arr(r["consolidation_time_s"]),
                    consolidation_load=arr(r["consolidation_lid_load_n"]),
                    target_force=num(r["target_force_n"]),
                    displacement=arr(r["shear_displacement_m"]),
                    lid_displacement=arr(r["lid_displacement_m"]),
                    tau=arr(r["tau_pa"]),
                    lid_load=arr(r["lid_load_shear_n"]),
                    peak_friction_angle_deg=num(r["peak_friction_angle_deg"]),
                    tau_max=num(r["tau_max_pa"]),
                    residual_tau=num(r["residual_tau_pa"]),
                    rotation=arr(r["rotation_turns"]),
                    rotation_heights=arr(r["rotation_heights_m"]),
                    escaped=int(r["escaped_particles"]),
                    section={k[len(pre) :]: v for k, v in fields_.items() if k.startswith(pre)},
                    wall_seconds=num(r["wall_seconds"]),
                    steps=int(r["steps"]),
                    dt=num(r["dt_s"]),
                    dt_initial=num(r["dt_initial_s"]),
                    limit_ratio_max=num(r["dt_over_limit_max"]),
                    limit_ratio_since=int(r["dt_over_limit_max_since_step"]),
                    force_balance=_balance_from(r["force_balance"])
                    if "force_balance" in r
                    else None,
                )
        return cases

    def table(self) -> str:
        lines = [
            f"{'shape':<10}{'packing':>8}{'N':>7}{'mass g':>9}{'phi0':>8}{'phi_end':>9}"
            f"{'dphi %':>8}{'Phi_p °':>9}{'tau_res kPa':>12}{'wall s':>8}{'dt/lim':>8}"
        ]
        for (lb, pk), c in self.cases.items():
            lines.append(
                f"{lb:<10}{pk:>8}{c.particles:>7d}{c.mass * 1e3:>9.2f}{c.porosity_initial:>8.4f}"
                f"{c.porosity_final:>9.4f}{c.porosity_change_percent:>8.2f}"
                f"{c.peak_friction_angle_deg:>9.2f}{c.residual_tau / 1e3:>12.2f}"
                f"{c.wall_seconds:>8.1f}{c.limit_ratio_max:>8.2f}"
            )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        fig, ax = subplots(2, 3, figsize=(15, 8))
        (a_phi, a_lid, a_tau), (a_phip, a_rot, a_cons) = ax
        labels = list(dict.fromkeys(lb for lb, _ in self.cases))
        for j, pk in enumerate(map(str, PACKINGS)):
            xs = [i + 0.2 * (j - 0.5) for i, lb in enumerate(labels) if (lb, pk) in self.cases]
            cs = [self.cases[(lb, pk)] for lb in labels if (lb, pk) in self.cases]
            if not cs:
                continue
            a_phi.bar(xs, [c.porosity_initial for c in cs], 0.2, label=f"{pk} D = 0")
            a_phi.bar(
                xs,
                [c.porosity_final - c.porosity_initial for c in cs],
                0.2,
                bottom=[c.porosity_initial for c in cs],
                alpha=0.5,
            )
            a_phip.plot(xs, [c.peak_friction_angle_deg for c in cs], "o", label=pk)
        for (lb, pk), c in self.cases.items():
            ls = "-" if pk == "dense" else "--"
            a_lid.plot(c.displacement * 1e3, c.lid_displacement * 1e3, ls, label=f"{lb} {pk}")
            a_tau.plot(c.displacement * 1e3, c.tau / 1e3, ls, label=f"{lb} {pk}")
            v = np.sort(c.rotation)
            a_rot.plot(v, np.arange(1, v.size + 1) / v.size, ls, label=f"{lb} {pk}")
            a_cons.plot(c.consolidation_time, c.consolidation_load / c.target_force, ls)
        a_phi.set_xticks(range(len(labels)), labels, fontsize=8)
        # The bars' tops (porosity at D = 0 and at the end) with some room on either side: a
        # fixed floor (0.3 before) hid a dense packing below it and inverted the axis.
        phis = [v for c in self.cases.values() for v in (c.porosity_initial, c.porosity_final)]
        lo, hi = min(phis), max(phis)
        pad = max(0.02, 0.25 * (hi - lo))
        a_phi.set_ylim(max(0.0, lo - pad), hi + pad)
        a_phi.set_title("porosity at D = 0 (bars) and its change to the end")
        a_phip.set_xticks(range(len(labels)), labels, fontsize=8)
        # Room around the shapes' slots, so a single point does not sit on the panel's edge
        # with its tick label at the other one.
        for a in (a_phi, a_phip):
            a.set_xlim(-0.5, len(labels) - 0.5)
        a_phip.set_title("peak friction angle Φ_p (°)")
        a_lid.set(xlabel="D (mm)", ylabel="lid displacement (mm)", title="dilation")
        a_tau.set(xlabel="D (mm)", ylabel="τ (kPa)", title="shear stress")
        a_rot.set(xlabel="|θ| (turns)", ylabel="cumulative share", title="cumulative rotation")
        a_cons.set(xlabel="t (s)", ylabel="lid load / target", title="consolidation (servo)")
        a_cons.set_ylim(0.9, 1.1)
        for a in ax.ravel():
            a.grid(alpha=0.3)
        undefined = []
        for j, pkg in enumerate(PACKINGS):
            for i, lb in enumerate(labels):
                case = self.cases.get((lb, pkg))
                if case is not None and not math.isfinite(case.peak_friction_angle_deg):
                    mark_undefined(a_phip, i + 0.2 * (j - 0.5), f"{pkg}: undefined")
                    undefined.append(
                        f"{lb} {pkg}: Φ_p undefined, τ has no finite peak over the "
                        f"{case.displacement.size} samples of D (too short a shear?)"
                    )
        for a in (a_phi, a_lid, a_tau, a_rot, a_phip):
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=7)
        return finish(fig, path, dpi=120, notes=self.figure_notes(undefined))

    def plot_fields(self, path: str | Path | None = None) -> Any:
        """Figs. 19 and 25: in the vertical mid-section at the end of shear, the coarse-grained
        porosity, the horizontal pressure −σ_xx (kPa) and the contact-force network (line width
        ∝ force); one row per case that has them (a case read back without its fields file
        has none)."""
        cases = {k: c for k, c in self.cases.items() if c.section}
        fig, axes = subplots(len(cases), 3, figsize=(15, 3.2 * len(cases)), squeeze=False)
        for row, ((lb, pk), c) in zip(axes, cases.items(), strict=True):
            draw_field(row[0], c.section, "porosity", f"{lb} {pk}: porosity")
            draw_field(row[1], c.section, "sigma_xx", f"{lb} {pk}: −σ_xx (kPa)", -1e-3)
            draw_network(row[2], c.section, f"{lb} {pk}: contact forces")
        return finish(fig, path, dpi=110, notes=self.figure_notes())

    def _method(self) -> dict[str, str]:
        return {
            "fill": "jittered lattice (scenes/_bulk.py), settled, struck off at the ring top "
            "(removed)",
            "tau": "-(F_x ring + ring flange + lid) / area; the lid and the ring flange move "
            "with the ring",
            "servo_kp": f"{self.config.servo_kp:.6g}",
        }

    def _results_json(self) -> dict[str, Any]:
        results: dict[str, Any] = {}
        for (lb, pk), c in self.cases.items():
            dist = distribution(c.rotation, 30)
            results.setdefault(lb, {})[pk] = {
                "particles": c.particles,
                "mass_kg": c.mass,
                "porosity_initial": c.porosity_initial,
                "porosity_final": c.porosity_final,
                "porosity_change_percent": c.porosity_change_percent,
                "peak_friction_angle_deg": c.peak_friction_angle_deg,
                "tau_max_pa": c.tau_max,
                "residual_tau_pa": c.residual_tau,
                "escaped_particles": c.escaped,
                "shear_displacement_m": c.displacement,
                "lid_displacement_m": c.lid_displacement,
                "tau_pa": c.tau,
                "lid_load_shear_n": c.lid_load,
                "consolidation_time_s": c.consolidation_time,
                "consolidation_lid_load_n": c.consolidation_load,
                "target_force_n": c.target_force,
                "rotation_turns": c.rotation,
                "rotation_heights_m": c.rotation_heights,
                "rotation_histogram_edges": dist.edges,
                "rotation_histogram_share": dist.share,
                "dt_s": c.dt,
                "dt_initial_s": c.dt_initial,
                "dt_over_limit_max": c.limit_ratio_max,
                "dt_over_limit_max_since_step": c.limit_ratio_since,
                "wall_seconds": c.wall_seconds,
                "steps": c.steps,
            }
            if c.force_balance is not None:
                results[lb][pk]["force_balance"] = _balance_json(c.force_balance)
        return results

    def _timing_json(self) -> dict[str, Any]:
        return {
            "wall_seconds": self.wall_seconds,
            "cases": {f"{lb} {pk}": c.wall_seconds for (lb, pk), c in self.cases.items()},
            "steps": {f"{lb} {pk}": c.steps for (lb, pk), c in self.cases.items()},
            "particles": {f"{lb} {pk}": c.particles for (lb, pk), c in self.cases.items()},
        }

    def _save_fields(self, out: Path) -> None:
        arrays: dict[str, Any] = {
            f"{slug(lb)}_{pk}_{k}": v
            for (lb, pk), c in self.cases.items()
            for k, v in c.section.items()
        }
        if arrays:
            np.savez(out / "jenike_fields.npz", allow_pickle=False, **arrays)
            self.plot_fields(out / "jenike_fields.png")
        else:  # no sections (cases read back without them): no other run's fields beside it
            for f in ("jenike_fields.npz", "jenike_fields.png"):
                (out / f).unlink(missing_ok=True)


def jenike(
    config: JenikeConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    checkpoint_dir: str | Path | None = None,
    resume: bool = False,
    **overrides: Any,
) -> JenikeResult:
    """Shear tests for each shape and packing of ``config`` (default ``JenikeConfig.study()``,
    with ``quick`` ``JenikeConfig.quick()``; ``overrides`` replace its fields by name), as
    independent cases on ``processes`` spawned processes."""
    cfg = resolve(JenikeConfig, config, quick, overrides)
    t0 = time.perf_counter()
    ck = None if checkpoint_dir is None else str(checkpoint_dir)
    one = bool(progress) and runs_in_process(processes, len(cfg.labels) * len(cfg.packings))
    cases = [(lb, pk, cfg, one, ck, resume) for lb in cfg.labels for pk in cfg.packings]
    res = run_cases(jenike_case, cases, processes, "jenike" if progress else False)
    return JenikeResult({(c.label, c.packing): c for c in res}, cfg, time.perf_counter() - t0)


def _balance_json(b: CellForceBalance) -> dict[str, Any]:
    """A force balance as its record and its summary (N, Pa)."""
    return {
        "displacement_m": b.displacement,
        "tau_parts_pa": b.tau_parts,
        "horizontal_residual_n": b.horizontal_residual,
        "vertical_residual_n": b.vertical_residual,
        "sigma_plane_pa": b.sigma_plane,
        "ring_carries_n": b.ring_carries,
        "weight_n": b.weight,
    }


def _balance_from(fb: dict[str, Any]) -> CellForceBalance:
    return CellForceBalance(
        displacement=arr(fb["displacement_m"]),
        tau_parts={k: arr(v) for k, v in fb["tau_parts_pa"].items()},
        horizontal_residual=arr(fb["horizontal_residual_n"]),
        vertical_residual=arr(fb["vertical_residual_n"]),
        sigma_plane=arr(fb["sigma_plane_pa"]),
        ring_carries=arr(fb["ring_carries_n"]),
        weight=num(fb["weight_n"]),
    )
