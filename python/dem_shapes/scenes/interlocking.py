"""Scene 2, degree of interlocking (the study's §3.2, Figs. 5–6).

Particles 1 and 2 rest on the floor touching at (0, 0, r); particle 3 starts at (x0, 0, 3r) with
zero overlap and falls onto them under gravity. Interlocking δz = 3r − z_final.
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

LABELS = SQ_LABELS + MS_LABELS  # a sphere rolls off its neighbours: not meaningful
QUICK_LABELS = ["SQ(N4)", "SQ(N8)", "MS(8)"]


def interlock_case(args: tuple[str, float, float]) -> tuple[float, float, int]:
    """(label, x0/r, max settle time) → (δz/r, settle time, steps)."""
    label, x0r, t_max = args
    r = EDGE / 2
    w, _, _ = three_particles(label, x0r * r)
    t = settle(w, t_max)
    return (3 * r - w.positions[2, 2]) / r, t, w.steps


@dataclass
class InterlockingResult:
    x0_over_r: NDArray[np.float64]
    dz_over_r: dict[str, NDArray[np.float64]]
    config: dict[str, Any] = field(default_factory=dict)
    wall_seconds: float = 0.0
    steps: int = 0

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
            ax.legend(fontsize=8)
        axes[0].set_ylabel("interlocking δz / r")
        fig.suptitle("Degree of interlocking: particle 3 dropped onto particles 1 and 2")
        return finish(fig, path, dpi=130)

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        out = Path(out_dir)
        mid = int(np.argmin(np.abs(self.x0_over_r)))
        results = {
            k: {
                "x0_over_r": self.x0_over_r,
                "dz_over_r": v,
                "max_dz_over_r": float(v.max()),
                "dz_over_r_at_gap": float(v[mid]),
            }
            for k, v in self.dz_over_r.items()
        }
        timing = {"wall_seconds": self.wall_seconds, "steps": self.steps, "particles": 3}
        j = write_json(out / "interlocking.json", "interlocking", results, self.config, timing)
        p = out / "interlocking.png"
        self.plot(p)
        return j, p


def interlocking(
    labels: list[str] | None = None,
    quick: bool = False,
    n_x0: int | None = None,
    max_settle_time: float | None = None,
    processes: int | None = None,
    progress: bool = True,
) -> InterlockingResult:
    """Sweep x0 from −r to r for each shape (quick: 5 positions, 3 shapes, 0.1 s to settle)."""
    labels = labels or (QUICK_LABELS if quick else LABELS)
    if max_settle_time is None:
        max_settle_time = 0.1 if quick else 0.3
    n = n_x0 or (5 if quick else 21)
    x0 = np.linspace(-1.0, 1.0, n)
    t0 = time.perf_counter()
    cases = [(lb, float(x), max_settle_time) for lb in labels for x in x0]
    res = run_cases(interlock_case, cases, processes, "interlocking" if progress else False)
    dz = {lb: np.array([res[i * n + k][0] for k in range(n)]) for i, lb in enumerate(labels)}
    config = {
        "labels": labels,
        "x0_over_r": x0,
        "max_settle_time_s": max_settle_time,
        "settle_rule": "all speeds < 1e-5 m/s for 5 ms",
        "quick": quick,
        "particles_1_2": "free, on the floor",
        "edge_m": EDGE,
    }
    return InterlockingResult(x0, dz, config, time.perf_counter() - t0, int(sum(r[2] for r in res)))
