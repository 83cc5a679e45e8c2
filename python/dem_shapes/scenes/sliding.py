"""Scene 3, particle–particle sliding (the study's §3.3, Fig. 7).

Particles 1 and 2 fixed on the floor; particle 3 starts on top at x = −r and is driven along x at
a constant speed to x = +r, free only along z, under gravity. F_t = −F_x on particle 3; the work
ratio W = ∫F_t dx / (2 μ m g r) is 1 for an ideal cube sliding on a flat.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..output import arr, finish, num, subplots
from ..shapes import EDGE
from ._common import MS_LABELS, SQ_LABELS, run_cases, settle, three_particles
from ._scene import SceneConfig, SceneResult, Source, resolve

LABELS = SQ_LABELS + MS_LABELS
QUICK_LABELS = ["SQ(N4)", "SQ(N10)", "MS(27)"]
FRICTIONS = [0.1, 0.3, 0.56]


@dataclass(frozen=True)
class SlidingConfig(SceneConfig):
    """Scene 3's parameters: particle–particle ``frictions``, drive ``speed`` (m/s) and the
    force trace's ``samples``."""

    labels: tuple[str, ...] = tuple(LABELS)
    frictions: tuple[float, ...] = tuple(FRICTIONS)
    speed: float = 1e-3
    samples: int = 400

    SCENE: ClassVar[str] = "sliding"

    @classmethod
    def quick(cls) -> SlidingConfig:
        """Three shapes at μ_pp = 0.3, driven at 20 mm/s (still quasi-static: the inertial
        force is negligible)."""
        return cls(variant="quick", labels=tuple(QUICK_LABELS), frictions=(0.3,), speed=0.02)

    @classmethod
    def study(cls) -> SlidingConfig:
        """Every SQ and MS shape at μ_pp = 0.1, 0.3, 0.56, driven at the study's 1 mm/s."""
        return cls(variant="study")

    def validate(self) -> None:
        super().validate()
        if not self.frictions or not all(mu > 0 for mu in self.frictions):
            raise InvalidParameterError(f"frictions = {self.frictions}: each must be > 0")
        if not self.speed > 0:
            raise InvalidParameterError(f"speed = {self.speed}: must be > 0")
        if self.samples < 2:
            raise InvalidParameterError(f"samples = {self.samples}: must be >= 2")


@dataclass
class SlidingCase:
    label: str
    friction: float
    x_over_r: NDArray[np.float64]
    ft_over_mumg: NDArray[np.float64]
    work_ratio: float
    steps: int


def sliding_case(args: tuple[str, float, float, int]) -> SlidingCase:
    """(label, μ_pp, drive speed, samples) → the force trace and W."""
    label, mu, speed, samples = args
    r = EDGE / 2
    w, _, _ = three_particles(label, -r, mu_pp=mu)
    w.set_locks([0, 1], (True, True, True), rotation=True)
    # Let particle 3 come to rest on particle 1 before driving it.
    w.set_locks([2], (True, True, False), rotation=True)
    settle(w, 0.05)
    m = float(w.masses[2])
    g = -w.gravity[2]
    w.set_velocities([2], [[speed, 0.0, 0.0]])
    n_steps = int(round(2 * r / speed / w.dt))
    every = max(1, n_steps // samples)
    xs, fs = [], []
    done = 0
    while done < n_steps:
        # First sample one step in, so the trace covers (−r, r].
        k = 1 if done == 0 else min(every, n_steps - done)
        w.step(k)
        done += k
        xs.append(w.positions[2, 0] / r)
        fs.append(-w.forces[2, 0] / (mu * m * g))
    x = np.array(xs)
    f = np.array(fs)
    # A = ∫F_t dx from −r to r (trapezoid on the samples), A0 = 2 μ m g r.
    work = float(np.trapezoid(f, x) / 2.0)
    return SlidingCase(label, mu, x, f, work, w.steps)


@dataclass
class SlidingResult(SceneResult):
    """The traces by (shape label, μ_pp)."""

    cases: dict[tuple[str, float], SlidingCase]
    config: SlidingConfig
    wall_seconds: float = 0.0
    sources: tuple[Source, ...] = ()

    SCENE: ClassVar[str] = "sliding"
    CONFIG: ClassVar[type[SceneConfig]] = SlidingConfig

    @property
    def work_ratios(self) -> dict[tuple[str, float], float]:
        """W by (shape label, μ_pp)."""
        return {k: c.work_ratio for k, c in self.cases.items()}

    def table(self) -> str:
        mus = sorted({m for _, m in self.cases})
        labels = list(dict.fromkeys(k for k, _ in self.cases))
        head = "shape        " + "".join(f"  W(μ={m:g})" for m in mus)
        lines = [head]
        for lb in labels:
            lines.append(
                f"{lb:<13}"
                + "".join(
                    f"{self.cases[(lb, m)].work_ratio:>11.4f}" for m in mus if (lb, m) in self.cases
                )
            )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        mus = sorted({m for _, m in self.cases})
        fig, axes = subplots(2, len(mus), figsize=(4 * len(mus), 6.5), sharex=True, squeeze=False)
        for (lb, mu), c in self.cases.items():
            row = 1 if lb.startswith("MS") else 0
            ax = axes[row][mus.index(mu)]
            ax.plot(c.x_over_r, c.ft_over_mumg, lw=1, label=f"{lb} W={c.work_ratio:.3f}")
        for row, name in enumerate(["SQ", "MS"]):
            for col, mu in enumerate(mus):
                ax = axes[row][col]
                ax.axhline(1.0, color="k", lw=0.6, ls=":")
                ax.set_title(f"{name}, μ_pp = {mu:g}")
                ax.grid(alpha=0.3)
                if ax.lines[1:]:
                    ax.legend(fontsize=7)
                if row == 1:
                    ax.set_xlabel("x / r")
                if col == 0:
                    ax.set_ylabel("F_t / (μ m g)")
        fig.suptitle(
            f"Particle 3 driven over particles 1 and 2 at {self.config.speed * 1e3:g} mm/s"
        )
        return finish(fig, path, dpi=120, notes=self.figure_notes())

    def _method(self) -> dict[str, str]:
        return {
            "locks": "1, 2 fixed; 3: x prescribed, z free, no rotation",
            "work_ratio": "W = integral of F_t dx over (-r, r] / (2 mu m g r), trapezoid",
        }

    def _results_json(self) -> dict[str, Any]:
        results: dict[str, Any] = {}
        for (lb, mu), c in self.cases.items():
            results.setdefault(lb, {})[f"mu_{mu:g}"] = {
                "friction": mu,
                "work_ratio": c.work_ratio,
                "x_over_r": c.x_over_r,
                "ft_over_mu_m_g": c.ft_over_mumg,
                "steps": c.steps,
            }
        return results

    def _timing_json(self) -> dict[str, Any]:
        steps = sum(c.steps for c in self.cases.values())
        return {"wall_seconds": self.wall_seconds, "steps": steps, "particles": 3}

    @classmethod
    def _cases_from(
        cls, doc: dict[str, Any], fields_: dict[str, Any]
    ) -> dict[tuple[str, float], SlidingCase]:
        out: dict[tuple[str, float], SlidingCase] = {}
        for lb, per in doc["results"].items():
            for r in per.values():
                mu = float(r["friction"])
                out[(lb, mu)] = SlidingCase(
                    label=lb,
                    friction=mu,
                    x_over_r=arr(r["x_over_r"]),
                    ft_over_mumg=arr(r["ft_over_mu_m_g"]),
                    work_ratio=num(r["work_ratio"]),
                    steps=int(r["steps"]),
                )
        return out


def sliding(
    config: SlidingConfig | None = None,
    *,
    quick: bool = False,
    processes: int | None = None,
    progress: bool = True,
    **overrides: Any,
) -> SlidingResult:
    """Drive particle 3 across for each shape and friction of ``config`` (default
    ``SlidingConfig.study()``, with ``quick`` ``SlidingConfig.quick()``; ``overrides`` replace
    its fields by name)."""
    cfg = resolve(SlidingConfig, config, quick, overrides)
    t0 = time.perf_counter()
    cases = [(lb, mu, cfg.speed, cfg.samples) for lb in cfg.labels for mu in cfg.frictions]
    res = run_cases(sliding_case, cases, processes, "sliding" if progress else False)
    return SlidingResult({(c.label, c.friction): c for c in res}, cfg, time.perf_counter() - t0)
