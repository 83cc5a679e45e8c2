"""Scenes 4 and 5, rotating plate I and II (the study's §3.4–3.5, Figs. 8–11).

A flat plate turns about a horizontal axis (the y axis through (−L, 0, 0)) at ω = π/50 rad/s,
lifting the side where the particles sit. Plate I: one particle whose centre projects onto the
plate L = 24 mm from the axis. Plate II: the three-particle set-up of scene 2 with particle 3 over
the gap, L measured to the gap; particle–wall friction 1.

Critical-angle rule (documented, used for every case): the particle's position and orientation
are followed in the plate's frame; motion starts when its speed relative to the plate exceeds
5e-4 m/s or its angular speed relative to the plate exceeds 0.5 rad/s (the slow elastic creep and
the quasi-static rocking of rounded particles stay far below); the plate angle at that moment is
the critical angle (the detection lag is below 0.2° at ω = π/50 rad/s). The motion is followed on
until it has moved 0.1 r or turned 0.1 rad relative to the plate: a *slide* if it has then turned
less than 0.02 rad relative to the plate, else a *tilt*.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np

from .. import materials
from .. import quaternions as quat
from ..errors import InvalidParameterError
from ..output import finish, num, subplots
from ..shapes import EDGE, lowest_extent, study_shape
from ..world import World
from ._common import MS_LABELS, SQ_LABELS, run_cases, settle
from ._scene import SceneConfig, SceneResult, Source, mark_undefined, resolve

OMEGA = math.pi / 50
L_DEFAULT = 24e-3
PLATE1_LABELS = SQ_LABELS + MS_LABELS
PLATE2_LABELS = SQ_LABELS + MS_LABELS + ["MS(216)", "MS(343)", "MS(729)"]
PLATE2_FRICTIONS = [0.1, 0.2, 0.3, 0.4, 0.56]


def motion_table(
    start_angle: float, omega: float, fast: float = 0.3, ramp: float = 0.1
) -> np.ndarray:
    """Rows [t, v, ω] turning the plate about −y: quickly (``fast`` rad/s, with ``ramp`` s ramps)
    to ``start_angle``, then at ``omega``. A zero start angle ramps up to ``omega`` over
    ``ramp`` s (0.18° at the study's ω; the critical angle is monitored after the ramp)."""

    def row(t: float, w: float) -> list[float]:
        return [t, 0.0, 0.0, 0.0, 0.0, -w, 0.0]

    if start_angle <= 0:  # ramp up to ω (a jump start jolts particle 3 of plate II off)
        return np.array([row(0.0, 0.0), row(ramp, omega)])
    ramps = 0.5 * fast * ramp + 0.5 * (fast + omega) * ramp
    if start_angle < ramps:
        raise InvalidParameterError(
            f"start_angle = {start_angle} is out of range: must be 0 or >= {ramps:.4f} rad"
        )
    hold = (start_angle - ramps) / fast
    return np.array(
        [row(0.0, 0.0), row(ramp, fast), row(ramp + hold, fast), row(2 * ramp + hold, omega)]
    )


Mode = Literal["slide", "tilt", "none"]
"""How a particle moved off: slid (orientation kept), tilted (rolled), or not at all."""


@dataclass
class TiltOutcome:
    """One case's outcome: the critical plate angle (NaN where it did not move up to the
    largest angle, mode "none"), the mode and the plate angle the monitoring started at."""

    critical_angle_deg: float
    mode: Mode
    moved: bool
    steps: int
    start_angle_deg: float = 0.0


def tilt_until_motion(
    w: World,
    plate: int,
    axis_point: np.ndarray,
    index: int,
    r: float,
    monitor_from: float = 0.0,
    max_angle: float = math.radians(60),
    v_onset: float = 5e-4,
    w_onset: float = 0.5,
    sample_steps: int = 250,
) -> TiltOutcome:
    """Step the (already moving) plate until particle ``index`` moves relative to it.

    Onset: the particle's speed relative to the plate exceeds ``v_onset`` m/s or its angular speed
    relative to the plate exceeds ``w_onset`` rad/s (quasi-static rocking of a rounded particle
    as the plate turns stays far below both), checked from time ``monitor_from`` on (the end of
    the fast approach to the start angle). Mode: followed on until the particle has moved 0.1 r or
    turned 0.1 rad relative to the plate — a slide if it has then turned less than 0.02 rad
    (orientation kept), else a tilt (rolling over an edge or a rounded face)."""
    q_plate0 = w.wall_quaternions[plate].copy()

    def rel_state() -> tuple[np.ndarray, np.ndarray, float]:
        qp = w.wall_quaternions[plate]
        qc = quat.multiply(qp, quat.conjugate(q_plate0))  # plate rotation since the start
        x = quat.rotate(quat.conjugate(qc), w.positions[index] - axis_point)
        qrel = quat.multiply(quat.conjugate(qc), w.quaternions[index])
        return x, qrel, float(quat.angle(qc))

    x_prev, q_prev, _ = rel_state()
    x0 = q0 = None
    onset = None
    interval = sample_steps * w.dt
    while True:
        w.step(sample_steps)
        x, q, ang = rel_state()
        v = float(np.linalg.norm(x - x_prev)) / interval
        om = float(quat.angle(quat.multiply(quat.conjugate(q_prev), q))) / interval
        x_prev, q_prev = x, q
        if onset is None and w.time >= monitor_from and (v > v_onset or om > w_onset):
            onset, x0, q0 = ang, x, q
        if onset is not None and x0 is not None and q0 is not None:
            disp = float(np.linalg.norm(x - x0)) / r
            rot = float(quat.angle(quat.multiply(quat.conjugate(q0), q)))
            if disp > 0.1 or rot > 0.1:
                mode: Mode = "slide" if rot < 0.02 else "tilt"
                return TiltOutcome(math.degrees(onset), mode, True, w.steps)
        if ang > max_angle:
            return TiltOutcome(float("nan"), "none", False, w.steps)


def _plate_world(mu_pw: float, mu_pp: float, label: str) -> tuple[World, int, int]:
    w = World(dt=materials.TABLE1.dt, gravity=(0.0, 0.0, -9.81))
    mp, mw = materials.setup(w)
    w.set_pair(mp, mp, materials.TABLE1.restitution_pp, mu_pp)
    w.set_pair(mp, mw, materials.TABLE1.restitution_pw, mu_pw)
    if label.endswith(" adv"):
        w.ms_rule = "advanced"
    return w, mp, mw


def plate1_case(args: tuple[str, float, float, float, float]) -> TiltOutcome:
    """(label, μ_pw, L, start angle [rad], ω) → outcome of rotating plate I."""
    label, mu, length, start, omega = args
    w, mp, mw = _plate_world(mu, materials.TABLE1.friction_pp, label)
    shape = study_shape(label)
    sid = w.add_shape(shape)
    h = lowest_extent(shape)
    axis = np.array([-length, 0.0, 0.0])
    w.add_particles(sid, mp, [[0.0, 0.0, h]])
    plate = w.add_plane((-length, 0.0, 0.0), (0.0, 0.0, 1.0), mw)
    settle(w, 0.05)
    table = motion_table(start, omega)
    w.set_wall_motion(plate, table=table, axis_point=list(axis))
    return tilt_until_motion(w, plate, axis, 0, EDGE / 2, monitor_from=w.time + table[-1, 0])


def plate2_case(args: tuple[str, float, float, float, float]) -> TiltOutcome:
    """(label, μ_pp, L, start angle [rad], ω) → outcome of rotating plate II (particle 3).

    A case started above a flat plate that moves already during the fast approach (its onset
    within 0.5° of the start angle) is run again from a flat plate."""
    label, mu, length, start, omega = args
    w, mp, mw = _plate_world(1.0, mu, label)
    shape = study_shape(label)
    sid = w.add_shape(shape)
    r = EDGE / 2
    h = lowest_extent(shape)
    axis = np.array([-length, 0.0, 0.0])
    w.add_particles(sid, mp, [[-r, 0, h], [r, 0, h], [0.0, 0, h + 2 * r]])
    plate = w.add_plane((-length, 0.0, 0.0), (0.0, 0.0, 1.0), mw)
    settle(w, 0.1)
    table = motion_table(start, omega)
    w.set_wall_motion(plate, table=table, axis_point=list(axis))
    out = tilt_until_motion(w, plate, axis, 2, r, monitor_from=w.time + table[-1, 0])
    out.start_angle_deg = math.degrees(start)
    if start > 0 and out.moved and out.critical_angle_deg < out.start_angle_deg + 0.5:
        again = plate2_case((label, mu, length, 0.0, omega))
        again.steps += out.steps
        return again
    return out


@dataclass(frozen=True)
class PlateConfig(SceneConfig):
    """The rotating plates' parameters: ``frictions`` (plate I: particle–wall, plate II:
    particle–particle), ``length`` L (m) from the axis, ``omega`` (rad/s), and where the slow
    turn starts: ``start_deg`` (°) for every case, or ``margin_deg`` below arctan μ (None: from
    a flat plate). The full variant of plate II turns fast (0.3 rad/s) to its start angle."""

    labels: tuple[str, ...] = tuple(SQ_LABELS + MS_LABELS)
    frictions: tuple[float, ...] = (0.45, 0.56)
    length: float = L_DEFAULT
    omega: float = OMEGA
    start_deg: float | None = None
    margin_deg: float | None = None

    SCENE: ClassVar[str] = ""
    PARTICLES: ClassVar[int] = 1

    def validate(self) -> None:
        super().validate()
        if not self.frictions or not all(mu >= 0 for mu in self.frictions):
            raise InvalidParameterError(f"frictions = {self.frictions}: each must be >= 0")
        for name in ("length", "omega"):
            if not getattr(self, name) > 0:
                raise InvalidParameterError(f"{name} = {getattr(self, name)}: must be > 0")
        if self.start_deg is not None and not 0 <= self.start_deg < 60:
            raise InvalidParameterError(f"start_deg = {self.start_deg}: must be in [0, 60)")
        if self.margin_deg is not None and not self.margin_deg > 0:
            raise InvalidParameterError(f"margin_deg = {self.margin_deg}: must be > 0")

    def start_angle(self, mu: float) -> float:
        """The plate angle (rad) the slow turn starts at for friction ``mu``."""
        if self.start_deg is not None:
            return math.radians(self.start_deg)
        if self.margin_deg is None:
            return 0.0
        start = max(0.0, math.atan(mu) - math.radians(self.margin_deg))
        return start if start >= 0.06 else 0.0  # motion_table's shortest approach


@dataclass(frozen=True)
class Plate1Config(PlateConfig):
    """Rotating plate I: one particle, particle–wall friction ``frictions``."""

    SCENE: ClassVar[str] = "plate1"
    PARTICLES: ClassVar[int] = 1

    @classmethod
    def quick(cls) -> Plate1Config:
        """Three shapes at μ_pw = 0.45, the slow turn from 3° below arctan μ."""
        return cls(
            variant="quick",
            labels=("SQ(N4)", "SQ(N10)", "MS(27)"),
            frictions=(0.45,),
            margin_deg=3.0,
        )

    @classmethod
    def study(cls) -> Plate1Config:
        """Every SQ and MS shape at μ_pw = 0.45 and 0.56, from a flat plate (as the study)."""
        return cls(variant="study")


@dataclass(frozen=True)
class Plate2Config(PlateConfig):
    """Rotating plate II: three particles, particle–particle friction ``frictions``,
    particle–wall friction 1."""

    labels: tuple[str, ...] = tuple(PLATE2_LABELS)
    frictions: tuple[float, ...] = tuple(PLATE2_FRICTIONS)
    margin_deg: float | None = 12.0

    SCENE: ClassVar[str] = "plate2"
    PARTICLES: ClassVar[int] = 3

    @classmethod
    def quick(cls) -> Plate2Config:
        """SQ(N10) at μ_pp = 0.3 and 0.56, the slow turn from 4° below arctan μ."""
        return cls(variant="quick", labels=("SQ(N10)",), frictions=(0.3, 0.56), margin_deg=4.0)

    @classmethod
    def study(cls) -> Plate2Config:
        """Every SQ and MS shape (up to MS(729)) at five μ_pp, turned fast to 12° below arctan
        μ_pp and at the study's ω from there (a case that moves on the approach is rerun from
        a flat plate): a turn from flat at ω would be 4 million steps of the costliest
        three-particle set-ups."""
        return cls(variant="study")


class PlateResult(SceneResult):
    """The outcomes by (shape label, μ) of a rotating plate (``Plate1Result``,
    ``Plate2Result``)."""

    cases: dict[tuple[str, float], TiltOutcome]
    config: PlateConfig
    PARTICLES: ClassVar[int] = 1

    @property
    def critical_angles(self) -> dict[tuple[str, float], float]:
        """The critical plate angle (°) by (shape label, μ); NaN where it did not move."""
        return {k: c.critical_angle_deg for k, c in self.cases.items()}

    def table(self) -> str:
        mus = sorted({m for _, m in self.cases})
        labels = list(dict.fromkeys(k for k, _ in self.cases))
        lines = [
            "shape        "
            + "".join(f"{f'mu={m:g}':>16}" for m in mus)
            + f"   (arctan mu: {', '.join(f'{math.degrees(math.atan(m)):.2f}' for m in mus)})"
        ]
        for lb in labels:
            cells = []
            for m in mus:
                c = self.cases.get((lb, m))
                cells.append(f"{c.critical_angle_deg:>9.2f} {c.mode:<6}" if c else " " * 16)
            lines.append(f"{lb:<13}" + "".join(cells))
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        mus = sorted({m for _, m in self.cases})
        fig, axes = subplots(1, 2, figsize=(10, 4), sharey=True)
        undefined = []
        for m in mus:
            for ax, prefix in zip(axes, ["SQ", "MS"], strict=True):
                pts = []
                for (lb, mu), c in self.cases.items():
                    if mu != m or not lb.startswith(prefix):
                        continue
                    x = float(lb[4:-1]) if prefix == "SQ" else float(lb[3:].split(")")[0])
                    pts.append((x, c.critical_angle_deg, c.mode))
                    if not c.moved:
                        mark_undefined(ax, x, f"{lb}, μ = {m:g}: no motion")
                        undefined.append(
                            f"{lb} at μ = {m:g}: no critical angle, the particle did not move "
                            "before the plate reached 60°"
                        )
                if not pts:
                    continue
                pts.sort()
                xs, ys, modes = zip(*pts, strict=True)
                line = ax.plot(xs, ys, "-", label=f"μ = {m:g}")[0]
                for x, y, mode in pts:
                    ax.plot(x, y, "o" if mode == "slide" else "^", color=line.get_color())
                ax.axhline(math.degrees(math.atan(m)), color=line.get_color(), ls=":", lw=0.8)
        axes[0].set_xlabel("blockiness N")
        axes[1].set_xlabel("sub-spheres per particle")
        axes[1].set_xscale("log")
        axes[0].set_ylabel("critical plate angle [°]  (○ slide, △ tilt; dotted: arctan μ)")
        for ax in axes:
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        fig.suptitle(f"Rotating plate {'I' if self.SCENE == 'plate1' else 'II'}")
        return finish(fig, path, dpi=130, notes=self.figure_notes(undefined))

    def _method(self) -> dict[str, str]:
        return {
            "critical_angle_rule": "speed relative to the plate > 5e-4 m/s or angular speed "
            "> 0.5 rad/s; slide if, once it moved 0.1 r or turned 0.1 rad, it turned < 0.02 rad",
            "axis": "the y axis through (-length, 0, 0)",
        }

    def _results_json(self) -> dict[str, Any]:
        results: dict[str, Any] = {}
        for (lb, mu), c in self.cases.items():
            results.setdefault(lb, {})[f"mu_{mu:g}"] = {
                "friction": mu,
                "critical_angle_deg": c.critical_angle_deg,
                "mode": c.mode,
                "moved": c.moved,
                "sliding_angle_deg": math.degrees(math.atan(mu)),
                "start_angle_deg": c.start_angle_deg,
                "steps": c.steps,
            }
        return results

    def _timing_json(self) -> dict[str, Any]:
        steps = sum(c.steps for c in self.cases.values())
        return {"wall_seconds": self.wall_seconds, "steps": steps, "particles": self.PARTICLES}

    @classmethod
    def _cases_from(
        cls, doc: dict[str, Any], fields_: dict[str, Any]
    ) -> dict[tuple[str, float], TiltOutcome]:
        out: dict[tuple[str, float], TiltOutcome] = {}
        for lb, per in doc["results"].items():
            for r in per.values():
                if r["mode"] not in ("slide", "tilt", "none"):
                    raise ValueError(f"mode = {r['mode']!r}")
                out[(lb, float(r["friction"]))] = TiltOutcome(
                    critical_angle_deg=num(r["critical_angle_deg"]),
                    mode=r["mode"],
                    moved=bool(r["moved"]),
                    steps=int(r["steps"]),
                    start_angle_deg=num(r["start_angle_deg"]),
                )
        return out


@dataclass
class Plate1Result(PlateResult):
    """Rotating plate I's outcomes by (shape label, μ_pw)."""

    cases: dict[tuple[str, float], TiltOutcome]
    config: Plate1Config
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "plate1"
    CONFIG: ClassVar[type[SceneConfig]] = Plate1Config
    PARTICLES: ClassVar[int] = 1


@dataclass
class Plate2Result(PlateResult):
    """Rotating plate II's outcomes by (shape label, μ_pp)."""

    cases: dict[tuple[str, float], TiltOutcome]
    config: Plate2Config
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "plate2"
    CONFIG: ClassVar[type[SceneConfig]] = Plate2Config
    PARTICLES: ClassVar[int] = 3


def _cases(cfg: PlateConfig) -> list[tuple[str, float, float, float, float]]:
    return [
        (lb, mu, cfg.length, cfg.start_angle(mu), cfg.omega)
        for lb in cfg.labels
        for mu in cfg.frictions
    ]


def plate1(
    config: Plate1Config | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    **overrides: Any,
) -> Plate1Result:
    """Rotating plate I for each shape and particle–wall friction of ``config`` (default
    ``Plate1Config.study()``, with ``quick`` ``Plate1Config.quick()``; ``overrides`` replace its
    fields by name)."""
    cfg = resolve(Plate1Config, config, quick, overrides)
    t0 = time.perf_counter()
    cases = _cases(cfg)
    res = run_cases(plate1_case, cases, processes, "plate1" if progress else False)
    out = {(c[0], c[1]): o for c, o in zip(cases, res, strict=True)}
    return Plate1Result(out, cfg, time.perf_counter() - t0)


def plate2(
    config: Plate2Config | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    **overrides: Any,
) -> Plate2Result:
    """Rotating plate II for each shape and particle–particle friction of ``config`` (default
    ``Plate2Config.study()``, with ``quick`` ``Plate2Config.quick()``; ``overrides`` replace its
    fields by name)."""
    cfg = resolve(Plate2Config, config, quick, overrides)
    t0 = time.perf_counter()
    cases = _cases(cfg)
    res = run_cases(plate2_case, cases, processes, "plate2" if progress else False)
    out = {(c[0], c[1]): o for c, o in zip(cases, res, strict=True)}
    return Plate2Result(out, cfg, time.perf_counter() - t0)
