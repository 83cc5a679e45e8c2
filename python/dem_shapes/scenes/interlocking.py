"""Scene 2, degree of interlocking (the study's §3.2, Figs. 5–6).

Particles 1 and 2 rest on the floor touching at (0, 0, r); particle 3 starts at (x0, 0, 3r) with
zero overlap and falls onto them under gravity. Interlocking δz = 3r − z_final.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..output import arr, finish, subplots
from ..shapes import EDGE
from ._common import MS_LABELS, SQ_LABELS, run_cases, settle, three_particles
from ._scene import SceneConfig, SceneResult, Source, resolve

LABELS = SQ_LABELS + MS_LABELS  # a sphere rolls off its neighbours: not meaningful
QUICK_LABELS = ["SQ(N4)", "SQ(N8)", "MS(8)"]


@dataclass(frozen=True)
class InterlockingConfig(SceneConfig):
    """Scene 2's parameters: ``n_x0`` start positions x0 from −r to r, ``max_settle_time`` (s)
    for particle 3 to come to rest (all speeds < 1e-5 m/s for 5 ms)."""

    labels: tuple[str, ...] = tuple(LABELS)
    n_x0: int = 21
    max_settle_time: float = 0.3

    SCENE: ClassVar[str] = "interlocking"

    @classmethod
    def quick(cls) -> InterlockingConfig:
        """Three shapes, five positions, 0.1 s to settle."""
        return cls(variant="quick", labels=tuple(QUICK_LABELS), n_x0=5, max_settle_time=0.1)

    @classmethod
    def study(cls) -> InterlockingConfig:
        """Every SQ and MS shape, 21 positions, 0.3 s to settle."""
        return cls(variant="study")

    def validate(self) -> None:
        super().validate()
        if self.n_x0 < 2:
            raise InvalidParameterError(f"n_x0 = {self.n_x0}: must be >= 2")
        if not self.max_settle_time > 0:
            raise InvalidParameterError(f"max_settle_time = {self.max_settle_time}: must be > 0")


def interlock_case(args: tuple[str, float, float]) -> tuple[float, float, int]:
    """(label, x0/r, max settle time) → (δz/r, settle time, steps)."""
    label, x0r, t_max = args
    r = EDGE / 2
    w, _, _ = three_particles(label, x0r * r)
    t = settle(w, t_max)
    return (3 * r - w.positions[2, 2]) / r, t, w.steps


@dataclass
class InterlockingResult(SceneResult):
    """δz / r against x0 / r by shape label."""

    cases: dict[str, NDArray[np.float64]]  # δz / r at each x0 / r
    config: InterlockingConfig
    x0_over_r: NDArray[np.float64]
    wall_seconds: float = 0.0
    steps: int = 0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "interlocking"
    CONFIG: ClassVar[type[SceneConfig]] = InterlockingConfig

    @property
    def dz_over_r(self) -> dict[str, NDArray[np.float64]]:
        """δz / r against ``x0_over_r`` by shape label (``cases``)."""
        return self.cases

    def table(self) -> str:
        lines = ["shape          max dz/r   dz/r at gap   mean dz/r"]
        mid = int(np.argmin(np.abs(self.x0_over_r)))
        for k, v in self.dz_over_r.items():
            lines.append(f"{k:<14}{v.max():>9.4f}{v[mid]:>13.4f}{v.mean():>12.4f}")
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        fig, axes = subplots(1, 2, figsize=(10, 4), sharey=True)
        for k, v in self.dz_over_r.items():
            ax = axes[1] if k.startswith("MS") else axes[0]
            ax.plot(self.x0_over_r, v, "o-", ms=3, label=k)
        for ax, title in zip(axes, ["SQ (and sphere)", "MS"], strict=True):
            ax.set_xlabel("x0 / r")
            ax.set_title(title)
            ax.grid(alpha=0.3)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        axes[0].set_ylabel("interlocking δz / r")
        fig.suptitle("Degree of interlocking: particle 3 dropped onto particles 1 and 2")
        return finish(fig, path, dpi=130, notes=self.figure_notes())

    def _method(self) -> dict[str, str]:
        return {
            "settle_rule": "all speeds < 1e-5 m/s for 5 ms",
            "particles_1_2": "free, on the floor",
            "edge_m": f"{EDGE:g}",
        }

    def _results_json(self) -> dict[str, Any]:
        mid = int(np.argmin(np.abs(self.x0_over_r)))
        return {
            k: {
                "x0_over_r": self.x0_over_r,
                "dz_over_r": v,
                "max_dz_over_r": float(v.max()),
                "dz_over_r_at_gap": float(v[mid]),
            }
            for k, v in self.dz_over_r.items()
        }

    def _timing_json(self) -> dict[str, Any]:
        return {"wall_seconds": self.wall_seconds, "steps": self.steps, "particles": 3}

    @classmethod
    def _cases_from(
        cls, doc: dict[str, Any], fields_: dict[str, Any]
    ) -> dict[str, NDArray[np.float64]]:
        return {k: arr(r["dz_over_r"]) for k, r in doc["results"].items()}

    @classmethod
    def _extra_from(cls, doc: dict[str, Any]) -> dict[str, Any]:
        res = doc["results"]
        x0 = arr(next(iter(res.values()))["x0_over_r"]) if res else np.zeros(0)
        return {"x0_over_r": x0, "steps": int(doc["timing"]["steps"])}


def interlocking(
    config: InterlockingConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    **overrides: Any,
) -> InterlockingResult:
    """Sweep x0 from −r to r for each shape of ``config`` (default ``InterlockingConfig.study()``,
    with ``quick`` ``InterlockingConfig.quick()``; ``overrides`` replace its fields by name)."""
    cfg = resolve(InterlockingConfig, config, quick, overrides)
    n = cfg.n_x0
    x0 = np.linspace(-1.0, 1.0, n)
    t0 = time.perf_counter()
    cases = [(lb, float(x), cfg.max_settle_time) for lb in cfg.labels for x in x0]
    res = run_cases(interlock_case, cases, processes, "interlocking" if progress else False)
    dz = {lb: np.array([res[i * n + k][0] for k in range(n)]) for i, lb in enumerate(cfg.labels)}
    return InterlockingResult(
        dz, cfg, x0, time.perf_counter() - t0, steps=int(sum(r[2] for r in res))
    )
