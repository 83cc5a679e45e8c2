"""Scene 6's sphere variant, the angle of repose, here and in LIGGGHTS-PUBLIC (``in.repose``).

Both codes start from the scene's own fill (``scenes.repose.build``: the jittered lattice in
the funnel and its column), step at the same fixed dt, settle on the closed outlet, discharge
onto the floor, and their final particles go through the same measurement
(``scenes.repose.measure_heap``): the heap profile and its angle, and how many particles are on
the heap, still in the funnel, in the stream and beyond the floor. The angles are compared
(within 1°, issue's target), each code's the mean over the seeds; the profiles are drawn.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidParameterError
from ..shapes import study_shape
from .peers import (
    LIGGGHTS,
    OURS,
    Curve,
    Metric,
    PeerComparison,
    TimingSum,
    cylinder_side,
    run_liggghts,
    write_atoms,
    write_stl,
)

ANGLE_TOLERANCE_DEG = 1.0
"""The heap angles' largest difference."""

ROLLING_FRICTION = 0.5
"""Both codes' rolling-resistance coefficient (constant directional torque) by default: spheres
without rolling resistance roll flat into a monolayer, which has no angle."""


def cone_side(
    r0: float, z0: float, r1: float, z1: float, k: int = 96
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The side of a vertical cone frustum about the z axis, radius r0 at z0 to r1 at z1, as k
    flat facets whose mid-lines touch the circles (vertices on the circumscribed polygons)."""
    t = 2 * np.pi * (np.arange(k) + 0.5) / k
    c, s = np.cos(t) / np.cos(np.pi / k), np.sin(t) / np.cos(np.pi / k)
    v = np.concatenate(
        [
            np.column_stack([r0 * c, r0 * s, np.full(k, z0)]),
            np.column_stack([r1 * c, r1 * s, np.full(k, z1)]),
        ]
    )
    i = np.arange(k)
    j = (i + 1) % k
    tri = np.concatenate([np.stack([i, j, k + j], 1), np.stack([i, k + j, k + i], 1)])
    return v, tri.astype(np.int64)


def read_dump(path: Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Positions and velocities (n, 3) from a LIGGGHTS ``dump custom`` of ``id x y z vx vy vz``
    (one snapshot)."""
    lines = path.read_text().splitlines()
    start = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS")) + 1
    rows = np.array([[float(x) for x in ln.split()] for ln in lines[start:] if ln.strip()])
    if rows.size == 0:
        return np.zeros((0, 3)), np.zeros((0, 3))
    return rows[:, 1:4], rows[:, 4:7]


def _mean_profile(
    profiles: list[tuple[NDArray[np.float64], NDArray[np.float64]]], z: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The mean over seeds of each profile's r at the heights ``z`` (discs without a hull left
    out of each)."""
    out = []
    for r, zz in profiles:
        ok = r > 0
        out.append(np.interp(z, zz[ok], r[ok]) if ok.sum() >= 2 else np.full(z.shape, np.nan))
    return np.nanmean(out, axis=0)


def repose_peer(
    decks: Path,
    workdir: Path,
    binary: str | None = None,
    seeds: Sequence[int] = (1,),
    variant: str = "quick",
    rolling_friction: float = ROLLING_FRICTION,
    rolling: str = "cdt",
    overrides: dict[str, Any] | None = None,
) -> PeerComparison:
    """Scene 6's sphere case in both codes at a fixed dt, each seed from the same fill: the heap
    angle (mean over ``seeds``, compared within 1°), the profiles, and what is left in the
    funnel. ``variant``: the ReposeConfig preset; ``rolling_friction``: both codes' CDT
    coefficient (spheres without one roll flat); ``rolling``: the engine's CDT, "cdt" (Ai et
    al.'s constant torque) or "cdt_liggghts" (LIGGGHTS's form); ``overrides``: ReposeConfig
    fields to change."""
    from ..scenes.repose import ReposeConfig, build, measure_heap, repose_case

    if not seeds:
        raise InvalidParameterError("seeds = (): give at least one seed", parameter="seeds")
    if rolling not in ("cdt", "cdt_liggghts"):
        raise InvalidParameterError(
            f"rolling = {rolling!r}: must be 'cdt' or 'cdt_liggghts'", parameter="rolling"
        )
    if not rolling_friction >= 0:
        raise InvalidParameterError(
            f"rolling_friction = {rolling_friction}: must be >= 0", parameter="rolling_friction"
        )
    base = ReposeConfig.preset(variant).with_overrides(
        labels=("sphere",),
        time_step="fixed",
        rolling=rolling,
        rolling_friction=rolling_friction,
        **(overrides or {}),
    )
    angles: dict[str, list[float]] = {OURS: [], LIGGGHTS: []}
    counts: dict[str, list[tuple[int, int, int, int]]] = {OURS: [], LIGGGHTS: []}
    profiles: dict[str, list[tuple[NDArray[np.float64], NDArray[np.float64]]]] = {
        OURS: [],
        LIGGGHTS: [],
    }
    timing = TimingSum(OURS, LIGGGHTS)
    filled = []
    for sd in seeds:
        cfg = base.with_overrides(seed=int(sd))
        cfg.validate()
        w0, _, fill_top = build("sphere", cfg)
        pos, dt = w0.positions.copy(), w0.dt
        rb = study_shape("sphere", cfg.edge).bounding_radius
        del w0
        filled.append(int(pos.shape[0]))
        t0 = time.perf_counter()
        ours = repose_case(("sphere", cfg, False, None, False))
        wall = time.perf_counter() - t0
        profiles[OURS].append((ours.profile_r, ours.profile_z))
        angles[OURS].append(ours.angle_deg)
        counts[OURS].append((ours.on_heap, ours.in_funnel, ours.in_stream, ours.beyond_floor))
        timing.add(OURS, wall, ours.wall_seconds, ours.steps, ours.steps * ours.particles)

        wd = workdir / f"seed{sd}"
        wd.mkdir(parents=True, exist_ok=True)
        top = cfg.outlet_height + cfg.funnel_height
        v, tri = cone_side(cfg.outlet_radius, cfg.outlet_height, cfg.funnel_top_radius, top)
        if fill_top > top:  # the fill column, as the scene builds it
            cv, ct = cylinder_side(cfg.funnel_top_radius, top, fill_top + rb)
            v, tri = np.concatenate([v, cv]), np.concatenate([tri, ct + len(v)])
        write_stl(wd / "funnel.stl", v, tri)
        write_atoms(wd / "atoms.in", pos)
        span = 1.5 * cfg.floor_radius
        lg = run_liggghts(
            decks / "in.repose",
            {
                "r": cfg.edge / 2,
                "xlo": -span,
                "xhi": span,
                "ylo": -span,
                "yhi": span,
                "zhi": fill_top + 4 * rb,
                "dt": dt,
                "skin": 0.3 * rb,
                "mupp": cfg.friction_pp,
                "mupw": cfg.friction_pw,
                "mur": cfg.rolling_friction,
                "zout": cfg.outlet_height,
                "tsettle": cfg.settle_time,
                "tdis": cfg.discharge_time,
                "out": "final.txt",
            },
            wd,
            binary,
        )
        lp, lv = read_dump(wd / "final.txt")
        theirs = measure_heap(lp, lv, "sphere", cfg)
        profiles[LIGGGHTS].append((theirs.profile.r, theirs.profile.z))
        angles[LIGGGHTS].append(theirs.angle_deg)
        lost = pos.shape[0] - lp.shape[0]  # left LIGGGHTS's box: beyond the floor
        counts[LIGGGHTS].append(
            (theirs.on_heap, theirs.in_funnel, theirs.in_stream, theirs.beyond_floor + lost)
        )
        timing.add_run(lg.timing)

    z_all = np.concatenate([z for _, z in profiles[OURS] + profiles[LIGGGHTS]])
    z = np.linspace(float(z_all.min()), float(z_all.max()), 40)
    n = len(seeds)
    mean_count = {c: np.mean(counts[c], axis=0) for c in (OURS, LIGGGHTS)}
    names = ("particles on the heap", "particles left in the funnel", "particles in the stream")
    return PeerComparison(
        case="repose",
        curves={
            "profile": {
                c: Curve(_mean_profile(profiles[c], z) * 1e3, z * 1e3) for c in (OURS, LIGGGHTS)
            },
            "angle": {
                c: Curve(np.asarray(seeds, dtype=np.float64), np.asarray(angles[c]))
                for c in (OURS, LIGGGHTS)
            },
        },
        axes={
            "profile": ("heap radius r [mm] (mean of the seeds)", "height z [mm]"),
            "angle": ("seed", "angle of repose [°]"),
        },
        metrics=[
            Metric(
                f"angle of repose (mean of {n} seeds)",
                float(np.mean(angles[OURS])),
                float(np.mean(angles[LIGGGHTS])),
                ANGLE_TOLERANCE_DEG,
                "deg",
            ),
            *(
                Metric(name, float(mean_count[OURS][k]), float(mean_count[LIGGGHTS][k]), None)
                for k, name in enumerate(names)
            ),
            Metric(
                "particles beyond the floor (or out of LIGGGHTS's box)",
                float(mean_count[OURS][3]),
                float(mean_count[LIGGGHTS][3]),
                None,
            ),
        ],
        timing=timing.timings(),
        parameters={
            "variant": variant,
            "seeds": [int(s) for s in seeds],
            "particles_filled": filled,
            "dt": base.dt,
            "outlet_radius_m": base.outlet_radius,
            "settle_time_s": base.settle_time,
            "discharge_time_s": base.discharge_time,
            "rolling_friction_cdt": base.rolling_friction,
            "rolling_ours": base.rolling,
            "overrides": dict(overrides or {}),
            "angles_deg": {c: [float(a) for a in angles[c]] for c in angles},
        },
        notes=[
            f"{variant} funnel, seeds {list(seeds)}, each from the same fill in both codes, both "
            f"at the fixed dt = {base.dt:g} s, rolling resistance CDT mu_r = "
            f"{base.rolling_friction:g} (LIGGGHTS's on k_n delta and the whole relative omega; "
            + (
                "ours the same form"
                if base.rolling == "cdt_liggghts"
                else "ours Ai et al.'s, on |F_n| and omega's tangential part"
            )
            + "); the funnel and its column faceted (96) in "
            "LIGGGHTS, analytic here; floor and outlet plane analytic in both; the heap measured "
            "by the scene's rule on both codes' final particles"
        ],
    )
