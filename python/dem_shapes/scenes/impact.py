"""Scene 1, particle–wall impact (the study's §3.1, Fig. 4).

One particle, no gravity, frictionless, moves at 0.01 m/s normal to a flat wall, face first and
without spin. Records v_n/v_pre through the contact and the rebound ratio v_post/v_pre.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import materials
from ..errors import InvalidParameterError
from ..output import finish, subplots, write_json
from ..shapes import EDGE, lowest_extent, study_shape
from ..world import World

IMPACT_LABELS = [
    "sphere",
    "SQ(N2)",
    "SQ(N4)",
    "SQ(N6)",
    "SQ(N8)",
    "SQ(N10)",
    "MS(8)",
    "MS(27)",
    "MS(64)",
    "MS(125)",
    "MS(8) adv",
    "MS(27) adv",
    "MS(64) adv",
    "MS(125) adv",
]
QUICK_LABELS = [
    "sphere",
    "SQ(N2)",
    "SQ(N6)",
    "SQ(N10)",
    "MS(8)",
    "MS(27)",
    "MS(8) adv",
    "MS(27) adv",
]


@dataclass
class ImpactCase:
    label: str
    rebound_ratio: float
    contact_duration_s: float
    peak_overlap_m: float
    peak_velocity_ratio: float
    contact_ended: bool
    time_s: NDArray[np.float64]
    velocity_ratio: NDArray[np.float64]
    steps: int
    wall_seconds: float

    def summary(self) -> dict[str, float]:
        return {
            "rebound_ratio": self.rebound_ratio,
            "contact_duration_s": self.contact_duration_s,
            "peak_overlap_m": self.peak_overlap_m,
            "peak_velocity_ratio": self.peak_velocity_ratio,
            "contact_ended": self.contact_ended,
        }


@dataclass
class ImpactResult:
    cases: dict[str, ImpactCase]
    config: dict[str, Any] = field(default_factory=dict)
    wall_seconds: float = 0.0

    @property
    def rebound_ratios(self) -> dict[str, float]:
        return {k: c.rebound_ratio for k, c in self.cases.items()}

    def table(self) -> str:
        lines = [f"{'shape':<13}{'rebound':>9}{'t_contact [s]':>15}{'max overlap [m]':>17}"]
        for k, c in self.cases.items():
            lines.append(
                f"{k:<13}{c.rebound_ratio:>9.4f}{c.contact_duration_s:>15.3e}"
                f"{c.peak_overlap_m:>17.3e}"
            )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        fig, axes = subplots(1, 2, figsize=(11, 4.2), sharey=True)
        for k, c in self.cases.items():
            ax = axes[0] if not k.startswith("MS") else axes[1]
            style = "--" if k.endswith("adv") else "-"
            ax.plot(c.time_s * 1e3, c.velocity_ratio, style, label=k, lw=1.3)
        for ax, title in zip(axes, ["sphere and SQ", "MS (standard —, advanced - -)"], strict=True):
            ax.axhline(0.5, color="k", lw=0.6, ls=":")
            ax.set_xlabel("time since first contact [ms]")
            ax.set_xlim(0, 2.0)
            ax.set_title(title)
            ax.legend(fontsize=7, ncol=2)
            ax.grid(alpha=0.3)
        axes[0].set_ylabel("v_z / |v_pre| (positive: away from the wall)")
        fig.suptitle("Particle–wall impact at 0.01 m/s, face first (e_pw = 0.5)")
        return finish(fig, path, dpi=130)

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        results = {k: c.summary() for k, c in self.cases.items()}
        steps = sum(c.steps for c in self.cases.values())
        timing = {
            "wall_seconds": self.wall_seconds,
            "steps": steps,
            "particles": 1,
            "per_shape_wall_seconds": {k: c.wall_seconds for k, c in self.cases.items()},
        }
        series = {
            k: {"time_s": c.time_s, "velocity_ratio": c.velocity_ratio}
            for k, c in self.cases.items()
        }
        j = write_json(
            out / "impact.json", "impact", results, self.config, timing, {"series": series}
        )
        p = out / "impact.png"
        self.plot(p)
        return j, p


def impact_case(
    label: str,
    speed: float = 0.01,
    dt: float = 2e-6,
    gap: float = 1e-6,
    edge: float = EDGE,
    m: materials.StudyMaterials = materials.TABLE1,
) -> ImpactCase:
    """One impact. ``gap``: initial distance between the particle's lowest point and the wall.
    The velocity series is v_z / |v_pre| (−1 before contact, the rebound ratio after)."""
    if not speed > 0:
        raise InvalidParameterError(f"speed = {speed} is out of range: must be > 0")
    if not gap >= 0:
        raise InvalidParameterError(f"gap = {gap} is out of range: must be >= 0")
    t0 = time.perf_counter()
    world = World(dt=dt, gravity=(0.0, 0.0, 0.0))
    mp, mw = materials.setup(world, m)
    world.set_pair(mp, mw, m.restitution_pw, 0.0)  # frictionless
    world.ms_rule = "advanced" if label.endswith(" adv") else "standard"
    shape = study_shape(label, edge)
    sid = world.add_shape(shape)
    z0 = lowest_extent(shape) + gap
    world.add_particles(sid, mp, [[0.0, 0.0, z0]], velocities=[[0.0, 0.0, -speed]])
    world.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), mw)
    # The Hertz contact time is ~0.5 ms. An overdamped contact (standard MS with many
    # sub-spheres) creeps back to zero overlap and may never separate: stop tracking 10 ms
    # after first contact and report contact_ended = False.
    max_steps = int((gap / speed + 0.002) / dt)
    track_steps = int(0.01 / dt)
    ts: list[float] = []
    vs: list[float] = []
    overlap = 0.0
    t_first = None
    steps = 0
    ended = False
    while True:
        world.step(1)
        steps += 1
        c = world.contacts()
        in_contact = c["i"].size > 0
        if in_contact:
            if t_first is None:
                t_first = world.time - dt
            overlap = max(overlap, float(c["overlap"].max()))
        if t_first is not None:
            ts.append(world.time - t_first)
            vs.append(world.velocities[0, 2] / speed)
            if not in_contact:
                ended = True
                break
            if len(ts) >= track_steps:
                break
        elif steps >= max_steps:
            break
    if t_first is None:
        raise RuntimeError(f"impact {label}: no contact within {max_steps} steps")
    t_arr = np.array(ts)
    v_arr = np.array(vs)
    return ImpactCase(
        label=label,
        rebound_ratio=float(v_arr[-1]),
        contact_duration_s=float(t_arr[-1] - dt) if ended else float("nan"),
        peak_overlap_m=overlap,
        peak_velocity_ratio=float(np.max(v_arr)),
        contact_ended=ended,
        time_s=t_arr,
        velocity_ratio=v_arr,
        steps=steps,
        wall_seconds=time.perf_counter() - t0,
    )


def impact(
    labels: list[str] | None = None,
    quick: bool = False,
    speed: float = 0.01,
    dt: float = 2e-6,
    progress: bool = True,
) -> ImpactResult:
    """Run the impact test for each shape label (default: all of IMPACT_LABELS; quick: a subset)."""
    if labels is None:
        labels = QUICK_LABELS if quick else IMPACT_LABELS
    t0 = time.perf_counter()
    cases: dict[str, ImpactCase] = {}
    it: Any = labels
    if progress:
        from tqdm.auto import tqdm

        it = tqdm(labels, desc="impact", unit="shape")
    for label in it:
        cases[label] = impact_case(label, speed=speed, dt=dt)
    config = {
        "speed_m_s": speed,
        "dt": dt,
        "gravity": [0.0, 0.0, 0.0],
        "friction": 0.0,
        "restitution_pw": materials.TABLE1.restitution_pw,
        "edge_m": EDGE,
        "materials": materials.TABLE1.as_dict(),
        "orientation": "face first",
        "labels": labels,
        "quick": quick,
    }
    return ImpactResult(cases=cases, config=config, wall_seconds=time.perf_counter() - t0)
