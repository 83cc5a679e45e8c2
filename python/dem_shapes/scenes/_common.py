"""Shared pieces of the single-particle scenes: the three-particle set-up of the study's §3.2–3.5,
settling, and running independent cases on several processes."""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

import numpy as np

from .. import materials
from ..errors import CasesFailedError
from ..shapes import EDGE, study_shape
from ..world import World

T = TypeVar("T")
R = TypeVar("R")

SQ_LABELS = ["SQ(N4)", "SQ(N5)", "SQ(N6)", "SQ(N7)", "SQ(N8)", "SQ(N9)", "SQ(N10)"]
MS_LABELS = ["MS(8)", "MS(27)", "MS(64)", "MS(125)"]


def three_particles(
    label: str,
    x0: float,
    z3: float | None = None,
    mu_pp: float = materials.TABLE1.friction_pp,
    mu_pw: float = materials.TABLE1.friction_pw,
    gravity: float = 9.81,
    edge: float = EDGE,
) -> tuple[World, int, int]:
    """Particles 1 and 2 on the floor at (−r, 0, r) and (r, 0, r), touching at (0, 0, r);
    particle 3 at (x0, 0, z3) (default 3r: zero overlap). Returns (world, particle mat, wall mat).
    Particle ids are 0, 1, 2; the floor is wall 0."""
    r = edge / 2
    w = World(dt=materials.TABLE1.dt, gravity=(0.0, 0.0, -gravity))
    mp, mw = materials.setup(w)
    w.set_pair(mp, mp, materials.TABLE1.restitution_pp, mu_pp)
    w.set_pair(mp, mw, materials.TABLE1.restitution_pw, mu_pw)
    if label.endswith(" adv"):
        w.ms_rule = "advanced"
    sid = w.add_shape(study_shape(label, edge))
    z3 = 3 * r if z3 is None else z3
    w.add_particles(sid, mp, [[-r, 0, r], [r, 0, r], [x0, 0, z3]])
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    return w, mp, mw


def settle(
    w: World, max_time: float, speed_tol: float = 1e-5, quiet_time: float = 5e-3, chunk: int = 500
) -> float:
    """Step until every particle's speed stayed below ``speed_tol`` for ``quiet_time`` (or
    ``max_time`` elapsed); returns the simulated time spent."""
    t0 = w.time
    quiet = 0.0
    while w.time - t0 < max_time:
        w.step(chunk)
        v = np.linalg.norm(w.velocities, axis=1).max()
        quiet = quiet + chunk * w.dt if v < speed_tol else 0.0
        if quiet >= quiet_time:
            break
    return w.time - t0


def _workers(processes: int | None) -> int:
    """``run_cases``' worker count: ``processes``, by default the CPU count."""
    return processes if processes is not None else (os.cpu_count() or 1)


def runs_in_process(processes: int | None, n_cases: int) -> bool:
    """Whether ``run_cases`` runs ``n_cases`` cases in this process (``processes`` = 1, one CPU,
    or a single case), where each case can show its own progress bars."""
    return _workers(processes) <= 1 or n_cases <= 1


def run_cases(
    fn: Callable[[T], R],
    cases: Iterable[T],
    processes: int | None = None,
    progress: bool | str = False,
) -> list[R]:
    """Run independent cases, in order, on ``processes`` worker processes (default: CPU count;
    1 runs in this process). Workers are spawned, so a script that calls a scene with several
    processes must guard its entry point with ``if __name__ == "__main__":``.

    A failing case does not stop the others: when every case has run, ``CasesFailedError`` is
    raised with the finished results (``None`` for the failed ones) and each failure. A single
    case's error is raised as it is."""
    items = list(cases)
    bar: Any = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(items), desc=progress if isinstance(progress, str) else "cases")
    out: list[R | None] = [None] * len(items)
    errors: dict[int, Exception] = {}
    if runs_in_process(processes, len(items)):
        for i, it in enumerate(items):
            try:
                out[i] = fn(it)
            except Exception as e:  # the other cases still run: a sweep keeps what it computed
                if len(items) == 1:
                    raise
                errors[i] = e
            if bar is not None:
                bar.update(1)
    else:
        # Spawn, not fork: a child forked after the engine's thread pool started would inherit
        # the pool without its threads and hang in the first parallel step.
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=_workers(processes), mp_context=ctx) as ex:
            futures = [ex.submit(fn, it) for it in items]
            for i, fut in enumerate(futures):
                try:
                    out[i] = fut.result()
                except Exception as e:
                    errors[i] = e
                if bar is not None:
                    bar.update(1)
    if bar is not None:
        bar.close()
    if errors:
        raise CasesFailedError(out, errors, items)
    return out  # type: ignore[return-value]  # no case failed, so none is None
