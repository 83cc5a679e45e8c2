"""Scene 8's sphere variant, the flat-bottom silo, here and in LIGGGHTS-PUBLIC (``in.silo``).

Both codes start from the scene's own fill (``scenes.silo.build``: the jittered lattice in the
box, periodic in y), step at the same fixed dt, settle on the closed floor, strike off above
the truncation height, settle again and open the slot. Discharged is what has left the box
(the engine removes particles below its catch plane; LIGGGHTS's fall out of its domain). Both
series are cut where ``stop_fraction`` of the bed has left (where the scene stops) and their
steady flow rates taken by the scene's rule (``analysis.steady_flow_rate``, 20 % to 80 %);
the rates are compared within 3 %, each code's the mean over the seeds.
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..analysis import steady_flow_rate
from ..errors import InvalidParameterError
from ..shapes import study_shape
from .peers import (
    LIGGGHTS,
    OURS,
    Curve,
    Metric,
    PeerComparison,
    PeerRunError,
    TimingSum,
    read_columns,
    run_liggghts,
    write_atoms,
    write_stl,
)

RATE_TOLERANCE = 0.03
"""The steady flow rates' largest relative difference."""

_M0 = re.compile(r"mass at the opening ([0-9.eE+-]+)")


def _cut(
    t: NDArray[np.float64], dm: NDArray[np.float64], limit: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The series up to its first sample with at least ``limit`` discharged (all of it if it
    never gets there)."""
    hit = np.nonzero(dm >= limit)[0]
    end = int(hit[0]) + 1 if hit.size else t.size
    return t[:end], dm[:end]


def _rate(t: NDArray[np.float64], dm: NDArray[np.float64]) -> float:
    try:
        return steady_flow_rate(t, dm).rate
    except InvalidParameterError:  # too little discharged
        return float("nan")


def silo_peer(
    decks: Path,
    workdir: Path,
    binary: str | None = None,
    seeds: Sequence[int] = (1,),
    variant: str = "quick",
    overrides: dict[str, Any] | None = None,
) -> PeerComparison:
    """Scene 8's sphere case in both codes at a fixed dt, each seed from the same fill: the
    cumulative discharged mass, the steady flow rate (mean over ``seeds``, compared within 3 %)
    and the bed at the opening. ``variant``: the SiloConfig preset; ``overrides``: its fields
    to change."""
    from ..scenes.silo import SiloConfig, build, silo_case

    if not seeds:
        raise InvalidParameterError("seeds = (): give at least one seed", parameter="seeds")
    base = SiloConfig.preset(variant).with_overrides(
        labels=("sphere",), time_step="fixed", **(overrides or {})
    )
    if not base.periodic_y:
        raise InvalidParameterError(
            "periodic_y = False: the LIGGGHTS deck is periodic in y", parameter="periodic_y"
        )
    series: dict[str, list[tuple[NDArray[np.float64], NDArray[np.float64]]]] = {
        OURS: [],
        LIGGGHTS: [],
    }
    rates: dict[str, list[float]] = {OURS: [], LIGGGHTS: []}
    at_open: dict[str, list[tuple[int, float]]] = {OURS: [], LIGGGHTS: []}
    timing = TimingSum(OURS, LIGGGHTS)
    filled = []
    rb = study_shape("sphere", base.edge).bounding_radius
    for sd in seeds:
        cfg = base.with_overrides(seed=int(sd))
        cfg.validate()
        w0, _, _ = build("sphere", cfg)
        pos, dt, mass = w0.positions.copy(), w0.dt, float(w0.masses[0])
        del w0
        filled.append(int(pos.shape[0]))
        t0 = time.perf_counter()
        ours = silo_case(("sphere", cfg, False, None, False))
        wall = time.perf_counter() - t0
        limit = cfg.stop_fraction * ours.initial_mass
        t_o, dm_o = _cut(ours.times, ours.discharged_mass, limit)  # sampled from the opening
        series[OURS].append((t_o, dm_o))
        rates[OURS].append(_rate(t_o, dm_o))
        at_open[OURS].append((ours.particles, ours.initial_mass))
        particle_steps = ours.steps * pos.shape[0]  # an upper bound: the bed shrinks
        timing.add(OURS, wall, ours.wall_seconds, ours.steps, particle_steps)

        wd = workdir / f"seed{sd}"
        wd.mkdir(parents=True, exist_ok=True)
        a = 0.5 * (cfg.width - cfg.orifice_width)
        b = 0.5 * (cfg.width + cfg.orifice_width)
        ext = 2 * rb
        v = np.array(
            [
                [-ext, 0, 0],
                [a, 0, 0],
                [a, cfg.depth, 0],
                [-ext, cfg.depth, 0],
                [b, 0, 0],
                [cfg.width + ext, 0, 0],
                [cfg.width + ext, cfg.depth, 0],
                [b, cfg.depth, 0],
            ],
            dtype=np.float64,
        )
        tri = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]], dtype=np.int64)
        write_stl(wd / "slotted.stl", v, tri)
        write_atoms(wd / "atoms.in", pos)
        lg = run_liggghts(
            decks / "in.silo",
            {
                "r": cfg.edge / 2,
                "W": cfg.width,
                "L": cfg.depth,
                "xlo": -ext,
                "xhi": cfg.width + ext,
                "zlo": -cfg.catch_depth - 4 * rb,
                "zhi": float(pos[:, 2].max()) + 4 * rb,
                "dt": dt,
                "skin": 0.3 * rb,
                "mupp": cfg.friction_pp,
                "mupw": cfg.friction_pw,
                "tsettle": cfg.settle_time,
                "ztrunc": cfg.truncate_height,
                "tafter": cfg.after_truncation_time,
                "tdis": cfg.max_discharge_time,
                "catch": cfg.catch_depth,
                "every": cfg.sample_every,
                "out": "silo.txt",
            },
            wd,
            binary,
        )
        m0_match = _M0.search(lg.log)
        if m0_match is None:
            raise PeerRunError("silo: LIGGGHTS's output lacks the mass at the opening")
        m0 = float(m0_match.group(1))
        rows = read_columns(wd / "silo.txt", 2)
        t_l, dm_l = _cut(
            np.concatenate([[0.0], rows[:, 0]]),
            np.concatenate([[0.0], m0 - rows[:, 1]]),
            cfg.stop_fraction * m0,
        )
        series[LIGGGHTS].append((t_l, dm_l))
        rates[LIGGGHTS].append(_rate(t_l, dm_l))
        at_open[LIGGGHTS].append((round(m0 / mass), m0))
        timing.add_run(lg.timing)

    t_end = min(float(t[-1]) for c in series for t, _ in series[c])
    grid = np.linspace(0.0, t_end, 200)
    n = len(seeds)

    def mean_curve(c: str) -> NDArray[np.float64]:
        return np.mean([np.interp(grid, t, dm) for t, dm in series[c]], axis=0)

    opened = {c: np.mean(at_open[c], axis=0) for c in (OURS, LIGGGHTS)}
    return PeerComparison(
        case="silo",
        curves={"discharge": {c: Curve(grid, mean_curve(c) * 1e3) for c in (OURS, LIGGGHTS)}},
        axes={"discharge": ("time since the opening [s]", f"discharged mass [g] (mean of {n})")},
        metrics=[
            Metric(
                f"steady flow rate, 20-80 % (mean of {n} seeds)",
                float(np.mean(rates[OURS])) * 1e3,
                float(np.mean(rates[LIGGGHTS])) * 1e3,
                RATE_TOLERANCE,
                "g/s",
                relative=True,
            ),
            Metric(
                "particles at the opening",
                float(opened[OURS][0]),
                float(opened[LIGGGHTS][0]),
                None,
                relative=True,
            ),
            Metric(
                "mass at the opening",
                float(opened[OURS][1]) * 1e3,
                float(opened[LIGGGHTS][1]) * 1e3,
                None,
                "g",
                relative=True,
            ),
        ],
        timing=timing.timings(),
        parameters={
            "variant": variant,
            "seeds": [int(s) for s in seeds],
            "particles_filled": filled,
            "dt": base.dt,
            "orifice_width_m": base.orifice_width,
            "stop_fraction": base.stop_fraction,
            "overrides": dict(overrides or {}),
            "rates_kg_per_s": {c: [float(r) for r in rates[c]] for c in rates},
        },
        notes=[
            f"{variant} silo, seeds {list(seeds)}, each from the same fill in both codes, both at "
            f"the fixed dt = {base.dt:g} s, periodic in y; the slotted floor a mesh in both, the "
            "closed floor and the side walls planes; discharged: what left the box (removed "
            "below the catch plane here, out of the domain in LIGGGHTS); both series cut at "
            f"{base.stop_fraction:.0%} discharged; the engine's particle-steps an upper bound "
            "(counted at the fill)"
        ],
    )
