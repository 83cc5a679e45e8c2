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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import materials
from ..errors import InvalidParameterError
from ..output import finish, subplots, write_json
from ..shapes import EDGE, lowest_extent, study_shape
from ..world import World
from ._common import MS_LABELS, SQ_LABELS, run_cases, settle

OMEGA = math.pi / 50
L_DEFAULT = 24e-3
PLATE1_LABELS = SQ_LABELS + MS_LABELS
PLATE2_LABELS = SQ_LABELS + MS_LABELS + ["MS(216)", "MS(343)", "MS(729)"]
PLATE2_FRICTIONS = [0.1, 0.2, 0.3, 0.4, 0.56]


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def _quat_conj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    p = np.concatenate([[0.0], v])
    return _quat_mul(_quat_mul(q, p), _quat_conj(q))[1:]


def _angle(q: np.ndarray) -> float:
    return 2.0 * math.acos(min(1.0, abs(float(q[0]))))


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


@dataclass
class TiltOutcome:
    critical_angle_deg: float
    mode: str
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
        qc = _quat_mul(qp, _quat_conj(q_plate0))  # plate rotation since the start
        x = _rotate(_quat_conj(qc), w.positions[index] - axis_point)
        qrel = _quat_mul(_quat_conj(qc), w.quaternions[index])
        return x, qrel, _angle(qc)

    x_prev, q_prev, _ = rel_state()
    x0 = q0 = None
    onset = None
    interval = sample_steps * w.dt
    while True:
        w.step(sample_steps)
        x, q, ang = rel_state()
        v = float(np.linalg.norm(x - x_prev)) / interval
        om = _angle(_quat_mul(_quat_conj(q_prev), q)) / interval
        x_prev, q_prev = x, q
        if onset is None and w.time >= monitor_from and (v > v_onset or om > w_onset):
            onset, x0, q0 = ang, x, q
        if onset is not None and x0 is not None and q0 is not None:
            disp = float(np.linalg.norm(x - x0)) / r
            rot = _angle(_quat_mul(_quat_conj(q0), q))
            if disp > 0.1 or rot > 0.1:
                mode = "slide" if rot < 0.02 else "tilt"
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


@dataclass
class PlateResult:
    scene: str
    cases: dict[tuple[str, float], TiltOutcome]
    config: dict[str, Any] = field(default_factory=dict)
    wall_seconds: float = 0.0

    def critical_angle(self, label: str, mu: float) -> float:
        return self.cases[(label, mu)].critical_angle_deg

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
        for m in mus:
            for ax, prefix in zip(axes, ["SQ", "MS"], strict=True):
                pts = []
                for (lb, mu), c in self.cases.items():
                    if mu != m or not lb.startswith(prefix):
                        continue
                    x = float(lb[4:-1]) if prefix == "SQ" else float(lb[3:].split(")")[0])
                    pts.append((x, c.critical_angle_deg, c.mode))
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
        fig.suptitle(f"Rotating plate {'I' if self.scene == 'plate1' else 'II'}")
        return finish(fig, path, dpi=130)

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        out = Path(out_dir)
        results: dict[str, Any] = {}
        for (lb, mu), c in self.cases.items():
            results.setdefault(lb, {})[f"mu_{mu:g}"] = {
                "critical_angle_deg": c.critical_angle_deg,
                "mode": c.mode,
                "sliding_angle_deg": math.degrees(math.atan(mu)),
                "start_angle_deg": c.start_angle_deg,
            }
        steps = sum(c.steps for c in self.cases.values())
        particles = 1 if self.scene == "plate1" else 3
        timing = {"wall_seconds": self.wall_seconds, "steps": steps, "particles": particles}
        j = write_json(out / f"{self.scene}.json", self.scene, results, self.config, timing)
        p = out / f"{self.scene}.png"
        self.plot(p)
        return j, p


def _run(
    scene: str,
    fn: Any,
    labels: list[str],
    frictions: list[float],
    length: float,
    start_deg: float | None,
    quick: bool,
    processes: int | None,
    progress: bool,
    quick_margin_deg: float = 3.0,
    full_margin_deg: float | None = None,
) -> PlateResult:
    t0 = time.perf_counter()
    cases = []
    for lb in labels:
        for mu in frictions:
            if start_deg is not None:
                start = math.radians(start_deg)
            elif quick:  # start below the sliding angle (plate I: μ_pw; plate II: μ_pp)
                start = max(0.0, math.atan(mu) - math.radians(quick_margin_deg))
            elif full_margin_deg is not None:
                start = max(0.0, math.atan(mu) - math.radians(full_margin_deg))
                start = start if start >= 0.06 else 0.0  # motion_table's shortest approach
            else:
                start = 0.0
            cases.append((lb, mu, length, start, OMEGA))
    res = run_cases(fn, cases, processes, scene if progress else False)
    config = {
        "labels": labels,
        "frictions": frictions,
        "omega_rad_s": OMEGA,
        "L_m": length,
        "start_angles_rad": [c[3] for c in cases],
        "quick": quick,
        "edge_m": EDGE,
        "critical_angle_rule": "speed relative to the plate > 5e-4 m/s or angular speed "
        "> 0.5 rad/s; slide if, once it moved 0.1 r or turned 0.1 rad, it turned < 0.02 rad",
    }
    return PlateResult(
        scene,
        {(c[0], c[1]): o for c, o in zip(cases, res, strict=True)},
        config,
        time.perf_counter() - t0,
    )


def plate1(
    labels: list[str] | None = None,
    frictions: list[float] | None = None,
    quick: bool = False,
    length: float = L_DEFAULT,
    start_deg: float | None = None,
    processes: int | None = None,
    progress: bool = True,
) -> PlateResult:
    """Rotating plate I for each shape and particle–wall friction (default 0.45 and 0.56). The
    full variant starts from a flat plate as the study; the quick one 3° below arctan μ."""
    labels = labels or (["SQ(N4)", "SQ(N10)", "MS(27)"] if quick else PLATE1_LABELS)
    frictions = frictions or ([0.45] if quick else [0.45, 0.56])
    return _run(
        "plate1", plate1_case, labels, frictions, length, start_deg, quick, processes, progress
    )


def plate2(
    labels: list[str] | None = None,
    frictions: list[float] | None = None,
    quick: bool = False,
    length: float = L_DEFAULT,
    start_deg: float | None = None,
    processes: int | None = None,
    progress: bool = True,
) -> PlateResult:
    """Rotating plate II for each shape and particle–particle friction. The quick variant starts
    4° below arctan μ_pp; the full one turns fast (0.3 rad/s) to 12° below arctan μ_pp and at the
    study's ω from there (a case that moves already on the approach is rerun from a flat plate):
    a turn from flat at ω would be 4 million steps of the costliest three-particle set-ups."""
    labels = labels or (["SQ(N10)"] if quick else PLATE2_LABELS)
    frictions = frictions or ([0.3, 0.56] if quick else PLATE2_FRICTIONS)
    return _run(
        "plate2",
        plate2_case,
        labels,
        frictions,
        length,
        start_deg,
        quick,
        processes,
        progress,
        quick_margin_deg=4.0,
        full_margin_deg=12.0,
    )
