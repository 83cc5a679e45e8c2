"""Scene 3, particle–particle sliding (the study's §3.3, Fig. 7).

Particles 1 and 2 fixed on the floor; particle 3 starts on top at x = −r and is driven along x at
a constant speed to x = +r, free only along z, under gravity. F_t = −F_x on particle 3; the work
ratio W = ∫F_t dx / (2 μ m g r) is 1 for an ideal cube sliding on a flat.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..output import finish, subplots, write_json
from ..shapes import EDGE
from ._common import MS_LABELS, SQ_LABELS, run_cases, settle, three_particles

LABELS = SQ_LABELS + MS_LABELS
QUICK_LABELS = ["SQ(N4)", "SQ(N10)", "MS(27)"]
FRICTIONS = [0.1, 0.3, 0.56]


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
class SlidingResult:
    cases: dict[tuple[str, float], SlidingCase]
    config: dict[str, Any] = field(default_factory=dict)
    wall_seconds: float = 0.0

    def work_ratio(self, label: str, mu: float) -> float:
        return self.cases[(label, mu)].work_ratio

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
        fig.suptitle("Particle 3 driven over particles 1 and 2 at constant speed")
        return finish(fig, path, dpi=120)

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        out = Path(out_dir)
        results: dict[str, Any] = {}
        for (lb, mu), c in self.cases.items():
            results.setdefault(lb, {})[f"mu_{mu:g}"] = {
                "work_ratio": c.work_ratio,
                "x_over_r": c.x_over_r,
                "ft_over_mu_m_g": c.ft_over_mumg,
            }
        steps = sum(c.steps for c in self.cases.values())
        timing = {"wall_seconds": self.wall_seconds, "steps": steps, "particles": 3}
        j = write_json(out / "sliding.json", "sliding", results, self.config, timing)
        p = out / "sliding.png"
        self.plot(p)
        return j, p


def sliding(
    labels: list[str] | None = None,
    frictions: list[float] | None = None,
    quick: bool = False,
    speed: float | None = None,
    samples: int = 400,
    processes: int | None = None,
    progress: bool = True,
) -> SlidingResult:
    """Drive particle 3 across for each shape and friction. The study's speed is 1 mm/s; the quick
    variant drives at 20 mm/s (still quasi-static: the inertial force is negligible)."""
    labels = labels or (QUICK_LABELS if quick else LABELS)
    frictions = frictions or ([0.3] if quick else FRICTIONS)
    speed = speed or (0.02 if quick else 1e-3)
    t0 = time.perf_counter()
    cases = [(lb, mu, speed, samples) for lb in labels for mu in frictions]
    res = run_cases(sliding_case, cases, processes, "sliding" if progress else False)
    config = {
        "labels": labels,
        "frictions": frictions,
        "speed_m_s": speed,
        "samples": samples,
        "quick": quick,
        "locks": "1, 2 fixed; 3: x prescribed, z free, no rotation",
        "edge_m": EDGE,
    }
    return SlidingResult({(c.label, c.friction): c for c in res}, config, time.perf_counter() - t0)
