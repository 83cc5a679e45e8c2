"""Scene 1, particle–wall impact (the study's §3.1, Fig. 4).

One particle, no gravity, frictionless, moves at 0.01 m/s normal to a flat wall, face first and
without spin. Records v_n/v_pre through the contact and the rebound ratio v_post/v_pre.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from .. import materials
from ..errors import InvalidParameterError
from ..output import arr, finish, num, subplots
from ..shapes import EDGE, lowest_extent, study_shape
from ..world import World
from ._common import run_cases
from ._scene import SceneConfig, SceneResult, Source, resolve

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


@dataclass(frozen=True)
class ImpactConfig(SceneConfig):
    """Scene 1's parameters: ``speed`` (m/s, towards the wall), ``dt`` (s), ``gap`` (m, from
    the particle's lowest point to the wall at the start), ``edge`` (m, the cube edge)."""

    labels: tuple[str, ...] = tuple(IMPACT_LABELS)
    speed: float = 0.01
    dt: float = 2e-6
    gap: float = 1e-6
    edge: float = EDGE

    SCENE: ClassVar[str] = "impact"

    @classmethod
    def quick(cls) -> ImpactConfig:
        """Eight of the shapes (sphere, SQ(N2, N6, N10), MS(8, 27) standard and advanced)."""
        return cls(variant="quick", labels=tuple(QUICK_LABELS))

    @classmethod
    def study(cls) -> ImpactConfig:
        """Every shape of the study's Fig. 4 (``IMPACT_LABELS``)."""
        return cls(variant="study")

    def validate(self) -> None:
        super().validate()
        for name in ("speed", "dt", "edge"):
            if not getattr(self, name) > 0:
                raise InvalidParameterError(f"{name} = {getattr(self, name)}: must be > 0")
        if not self.gap >= 0:
            raise InvalidParameterError(f"gap = {self.gap}: must be >= 0")


@dataclass
class ImpactCase:
    """One shape's impact. ``contact_duration_s`` is NaN where the contact never ended
    (``contact_ended`` False: an overdamped contact creeping back to zero overlap)."""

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


@dataclass
class ImpactResult(SceneResult):
    """The impacts by shape label."""

    cases: dict[str, ImpactCase]
    config: ImpactConfig
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "impact"
    CONFIG: ClassVar[type[SceneConfig]] = ImpactConfig

    @property
    def rebound_ratios(self) -> dict[str, float]:
        """v_post / v_pre by shape label."""
        return {k: c.rebound_ratio for k, c in self.cases.items()}

    def table(self) -> str:
        lines = [f"{'shape':<13}{'rebound':>9}{'t_contact [s]':>15}{'max overlap [m]':>17}"]
        for k, c in self.cases.items():
            t = f"{c.contact_duration_s:>15.3e}" if c.contact_ended else f"{'not ended':>15}"
            lines.append(f"{k:<13}{c.rebound_ratio:>9.4f}{t}{c.peak_overlap_m:>17.3e}")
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
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7, ncol=2)
            ax.grid(alpha=0.3)
        axes[0].set_ylabel("v_z / |v_pre| (positive: away from the wall)")
        fig.suptitle(
            f"Particle–wall impact at {self.config.speed:g} m/s, face first (e_pw = "
            f"{materials.TABLE1.restitution_pw:g})"
        )
        undefined = [
            f"{k}: the contact did not end within 10 ms (overdamped; it creeps back to zero "
            "overlap), so its rebound ratio is the velocity at 10 ms and its duration undefined"
            for k, c in self.cases.items()
            if not c.contact_ended
        ]
        return finish(fig, path, dpi=130, notes=self.figure_notes(undefined))

    def _method(self) -> dict[str, str]:
        return {
            "set_up": "one particle, no gravity, frictionless, face first, no spin",
            "restitution_pw": f"{materials.TABLE1.restitution_pw:g}",
            "tracking": "stopped 10 ms after first contact if the contact has not ended",
        }

    def _results_json(self) -> dict[str, Any]:
        return {
            k: {
                "rebound_ratio": c.rebound_ratio,
                "contact_duration_s": c.contact_duration_s,
                "peak_overlap_m": c.peak_overlap_m,
                "peak_velocity_ratio": c.peak_velocity_ratio,
                "contact_ended": c.contact_ended,
                "time_s": c.time_s,
                "velocity_ratio": c.velocity_ratio,
                "steps": c.steps,
                "wall_seconds": c.wall_seconds,
            }
            for k, c in self.cases.items()
        }

    def _timing_json(self) -> dict[str, Any]:
        return {
            "wall_seconds": self.wall_seconds,
            "steps": sum(c.steps for c in self.cases.values()),
            "particles": 1,
        }

    @classmethod
    def _cases_from(cls, doc: dict[str, Any], fields_: dict[str, Any]) -> dict[str, ImpactCase]:
        return {
            k: ImpactCase(
                label=k,
                rebound_ratio=num(r["rebound_ratio"]),
                contact_duration_s=num(r["contact_duration_s"]),
                peak_overlap_m=num(r["peak_overlap_m"]),
                peak_velocity_ratio=num(r["peak_velocity_ratio"]),
                contact_ended=bool(r["contact_ended"]),
                time_s=arr(r["time_s"]),
                velocity_ratio=arr(r["velocity_ratio"]),
                steps=int(r["steps"]),
                wall_seconds=num(r["wall_seconds"]),
            )
            for k, r in doc["results"].items()
        }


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


def _case(args: tuple[str, ImpactConfig]) -> ImpactCase:
    label, cfg = args
    return impact_case(label, speed=cfg.speed, dt=cfg.dt, gap=cfg.gap, edge=cfg.edge)


def impact(
    config: ImpactConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = 1,
    progress: bool = True,
    **overrides: Any,
) -> ImpactResult:
    """Run the impact test for each shape of ``config`` (default ``ImpactConfig.study()``, with
    ``quick`` ``ImpactConfig.quick()``; ``overrides`` replace its fields by name)."""
    cfg = resolve(ImpactConfig, config, quick, overrides)
    t0 = time.perf_counter()
    res = run_cases(_case, [(lb, cfg) for lb in cfg.labels], processes, progress and "impact")
    cases = {c.label: c for c in res}
    return ImpactResult(cases=cases, config=cfg, wall_seconds=time.perf_counter() - t0)
