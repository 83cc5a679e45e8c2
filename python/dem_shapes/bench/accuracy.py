"""What accuracy costs in time: error against cost for each fidelity knob.

``dem-shapes bench accuracy --out DIR`` writes DIR/accuracy.json and DIR/accuracy.png.

Knobs and their measures (times are medians of repeated runs, measured in this run):

- Newton tolerance (1e-4 … 1e-12): overlap error of SQ–SQ contacts against a reference overlap
  (``reference``: a callable given by the caller, e.g. the tests' independent high-precision
  solver; by default the engine at tolerance 1e-14, and the JSON says which) vs the time of one
  cold contact query.
- time step: the impact rebound ratio (SQ(N6), face first) against a converged small-dt answer
  vs the wall time per simulated second.
- time step in bulk (full report only): how still an MS(8) packing is under the Jenike lid at
  10 kPa (``scenes.jenike.consolidated_rest``: the largest mean |v| and the lid's creep over
  0.1 s after 0.1 s of consolidation) vs the wall time per simulated second, for dt = 2e-6 …
  1e-5 s. A loaded packing must come to rest. The impact test cannot show this error: one
  particle on a wall rebounds correctly at 8e-6 s.
- MS sub-sphere count k (standard rule): impact rebound vs 0.5, and the deviation of the MS
  cube's contact with a flat wall from the ideal cube (support function h(u) = max over the
  surface of u·x vs the cube's r(|u_x| + |u_y| + |u_z|), mean over random wall orientations).
- SQ blockiness N: the same support-function deviation, the volume error against the cube, and
  the impact rebound vs 0.5.
- Hook for the rotating plate II (critical angle vs arctan μ) and sliding (work W vs 1) errors:
  those scenes do not exist yet; ``SCENE_HOOKS`` names them and the JSON records them as
  pending. Adding a callable there adds its rows and points to the table and the figure.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .. import _core
from ..output import write_json
from ..quaternions import random as random_quaternions
from ..scenes.impact import impact_case
from ..shapes import EDGE, study_shape
from ..world import TimeStepPolicy

R = EDGE / 2
TOLERANCES = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
DTS = [8e-6, 4e-6, 2e-6, 1e-6, 5e-7]
DT_REF = 1.25e-7
# (dt, World.time_step): fixed steps, and the scenes' adaptive one (dt its largest step)
BULK_DTS: list[tuple[float, TimeStepPolicy]] = [
    (2e-6, "fixed"),
    (4e-6, "fixed"),
    (1e-5, "adaptive"),
    (1e-5, "fixed"),
]
BULK_LABEL = "MS(8)"
SQ_NS = [2, 4, 6, 8, 10, 14, 20]
MS_KS = [2, 3, 4, 5]


def _plate2_error(label: str) -> dict[str, Any]:
    """|critical angle − arctan μ_pp| of rotating plate II (μ_pp = 0.3, quick start 4° below)."""
    import math

    from ..scenes.plates import L_DEFAULT, OMEGA, plate2_case

    mu = 0.3
    t = time.perf_counter()
    o = plate2_case((label, mu, L_DEFAULT, math.atan(mu) - math.radians(4.0), OMEGA))
    err = abs(o.critical_angle_deg - math.degrees(math.atan(mu)))
    return {
        "error": err,
        "what": "deg, plate II, mu_pp = 0.3",
        "mode": o.mode,
        "seconds": time.perf_counter() - t,
    }


def _sliding_error(label: str) -> dict[str, Any]:
    """|W − 1| of the sliding test (μ_pp = 0.3, driven at 20 mm/s)."""
    from ..scenes.sliding import sliding_case

    t = time.perf_counter()
    c = sliding_case((label, 0.3, 0.02, 400))
    return {
        "error": abs(c.work_ratio - 1.0),
        "what": "|W - 1|, sliding, mu_pp = 0.3",
        "seconds": time.perf_counter() - t,
    }


# name -> callable(label) returning {"error": float, "what": str, "seconds": float}; these run
# whole scenes (tens of seconds each), so only in the full report, not in --quick.
SCENE_HOOKS: dict[str, Callable[[str], dict[str, Any]] | None] = {
    "rotating_plate_II_critical_angle_vs_arctan_mu": _plate2_error,
    "sliding_work_vs_1": _sliding_error,
}


def _median_time(f: Callable[[], Any], repeats: int) -> float:
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


Reference = Callable[[float, list[float], list[float], list[float]], float]
"""An independent SQ–SQ overlap: (blockiness n, quaternion of A, quaternion of B, centre of B)
for two cubes of half-edge ``R``, A at the origin → the overlap (m)."""


def _random_quat(rng: np.random.Generator) -> list[float]:
    return [float(x) for x in random_quaternions(rng, 1)[0]]


def _contact_cases(n_cases: int, seed: int = 7) -> list[dict[str, Any]]:
    """Random SQ cube pairs in contact (blockiness 4…12, overlap up to ~0.05 r)."""
    rng = np.random.default_rng(seed)
    out: list[dict[str, Any]] = []
    while len(out) < n_cases:
        n = float(rng.choice([4, 6, 8, 12]))
        qa, qb = _random_quat(rng), _random_quat(rng)
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        sq = _core.Superquadric.cube(R, n)
        # distance: bisect on the engine's (tight) answer for ~0.01 r overlap; only placement
        lo, hi = 0.5 * R, 4.0 * R
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            c = _core.sq_contact(sq, [0, 0, 0], qa, sq, list(mid * u), qb, tolerance=1e-13)
            if c is not None and c["overlap"] > 0.01 * R:
                lo = mid
            else:
                hi = mid
        out.append({"n": n, "qa": qa, "qb": qb, "pos_b": list(lo * u)})
    return out


def newton_tolerance(
    quick: bool = False,
    repeats: int = 5,
    reference: Reference | None = None,
    reference_name: str = "independent reference",
) -> dict[str, Any]:
    """The overlap error and the cost of SQ–SQ contacts at each Newton tolerance, against
    ``reference`` (default: the engine at tolerance 1e-14)."""
    cases = _contact_cases(4 if quick else 12)
    refs = []
    for c in cases:
        if reference is not None:
            refs.append(reference(c["n"], c["qa"], c["qb"], c["pos_b"]))
        else:
            sq = _core.Superquadric.cube(R, c["n"])
            e = _core.sq_contact(sq, [0, 0, 0], c["qa"], sq, c["pos_b"], c["qb"], tolerance=1e-14)
            assert e is not None
            refs.append(e["overlap"])
    rows = []
    for tol in TOLERANCES:
        errs, times, its = [], [], []
        for c, ref in zip(cases, refs, strict=True):
            sq = _core.Superquadric.cube(R, c["n"])

            def q(tol: float = tol, c: dict[str, Any] = c, sq: Any = sq) -> Any:
                return _core.sq_contact(
                    sq, [0, 0, 0], c["qa"], sq, c["pos_b"], c["qb"], tolerance=tol, repeat=50
                )

            res = [q() for _ in range(repeats)]
            times.append(statistics.median(r["seconds"] for r in res))
            errs.append(abs(res[0]["overlap"] - ref) / R)
            its.append(res[0]["iterations"])
        rows.append(
            {
                "tolerance": tol,
                "overlap_error_max_r": max(errs),
                "overlap_error_median_r": statistics.median(errs),
                "seconds_per_contact": statistics.median(times),
                "iterations_median": statistics.median(its),
            }
        )
    return {
        "reference": reference_name if reference is not None else "engine at tolerance 1e-14",
        "cases": len(cases),
        "rows": rows,
    }


def _impact_cost(label: str, dt: float, repeats: int) -> tuple[float, float]:
    """(rebound ratio, median wall seconds per simulated second) of the impact scene."""
    cases = [impact_case(label, dt=dt) for _ in range(repeats)]
    per_sim = [c.wall_seconds / (c.steps * dt) for c in cases]
    return cases[0].rebound_ratio, statistics.median(per_sim)


def time_step(quick: bool = False, repeats: int = 3) -> dict[str, Any]:
    label = "SQ(N6)"
    ref, _ = _impact_cost(label, DT_REF, 1)
    rows = []
    for dt in DTS[1:4] if quick else DTS:
        e, cost = _impact_cost(label, dt, repeats)
        rows.append(
            {
                "dt": dt,
                "rebound": e,
                "error_vs_small_dt": abs(e - ref),
                "wall_s_per_simulated_s": cost,
            }
        )
    return {
        "scene": f"impact {label}",
        "reference_dt": DT_REF,
        "reference_rebound": ref,
        "rows": rows,
    }


def bulk_time_step(quick: bool = False) -> dict[str, Any]:
    """Rest of a consolidated packing against dt (skipped in the quick report: minutes)."""
    if quick:
        return {"skipped": "quick report"}
    from dataclasses import replace

    from ..scenes.jenike import JenikeConfig, consolidated_rest

    rows = []
    for dt, policy in BULK_DTS:
        cfg = replace(JenikeConfig.quick(), dt=dt, time_step=policy)
        r = consolidated_rest(BULK_LABEL, cfg)
        rows.append(
            {
                "dt": r.dt,
                "time_step": policy,
                "automatic": policy == "adaptive",
                "mean_speed_max": r.mean_speed_max,
                "lid_creep": r.lid_creep,
                "wall_s_per_simulated_s": r.wall_seconds_per_simulated_second,
            }
        )
    return {"scene": f"Jenike quick cell, {BULK_LABEL}, 10 kPa", "rows": rows}


def _support_error(h: Callable[[np.ndarray], float], n_dirs: int = 400) -> tuple[float, float]:
    """Mean and max over random wall normals of |h(u) - h_cube(u)| / r."""
    rng = np.random.default_rng(3)
    errs = []
    for _ in range(n_dirs):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        errs.append(abs(h(u) - R * np.abs(u).sum()) / R)
    return float(np.mean(errs)), float(np.max(errs))


def representations(quick: bool = False, repeats: int = 3) -> dict[str, Any]:
    sq_rows, ms_rows = [], []
    for n in [2, 6, 10] if quick else SQ_NS:
        sq = _core.Superquadric.cube(R, float(n))

        def h_sq(u: np.ndarray, sq: Any = sq) -> float:
            return float(np.dot(sq.support_point(list(u)), u))

        mean_e, max_e = _support_error(h_sq)
        e, cost = _impact_cost(f"SQ(N{n})", 2e-6, repeats)
        sq_rows.append(
            {
                "label": f"SQ(N{n})",
                "volume_error": abs(sq.volume / (2 * R) ** 3 - 1),
                "wall_contact_error_mean_r": mean_e,
                "wall_contact_error_max_r": max_e,
                "rebound_error": abs(e - 0.5),
                "wall_s_per_simulated_s": cost,
            }
        )
    for k in [2, 3] if quick else MS_KS:
        label = f"MS({k**3})"
        ms = study_shape(label)
        centres, radii = np.asarray(ms.centres), np.asarray(ms.radii)  # type: ignore[union-attr]

        def h_ms(u: np.ndarray, c: Any = centres, r: Any = radii) -> float:
            return float(np.max(c @ u + r))

        mean_e, max_e = _support_error(h_ms)
        e, cost = _impact_cost(label, 2e-6, repeats)
        ms_rows.append(
            {
                "label": label,
                "volume_error": abs(ms.volume / (2 * R) ** 3 - 1),
                "wall_contact_error_mean_r": mean_e,
                "wall_contact_error_max_r": max_e,
                "rebound_error": abs(e - 0.5),
                "wall_s_per_simulated_s": cost,
            }
        )
    return {"sq": sq_rows, "ms_standard": ms_rows}


def table(result: dict[str, Any]) -> str:
    lines = ["Newton tolerance (overlap error vs " + result["newton"]["reference"] + ")"]
    lines.append(f"{'tol':>8}{'max err/r':>12}{'med err/r':>12}{'µs/contact':>12}{'it':>5}")
    for r in result["newton"]["rows"]:
        lines.append(
            f"{r['tolerance']:>8.0e}{r['overlap_error_max_r']:>12.2e}"
            f"{r['overlap_error_median_r']:>12.2e}{r['seconds_per_contact'] * 1e6:>12.2f}"
            f"{r['iterations_median']:>5.0f}"
        )
    ts = result["time_step"]
    lines.append(f"\nTime step ({ts['scene']}, rebound vs dt = {ts['reference_dt']:.2e})")
    lines.append(f"{'dt':>8}{'rebound':>10}{'error':>11}{'wall s/sim s':>14}")
    for r in ts["rows"]:
        lines.append(
            f"{r['dt']:>8.1e}{r['rebound']:>10.5f}{r['error_vs_small_dt']:>11.2e}"
            f"{r['wall_s_per_simulated_s']:>14.3f}"
        )
    bt = result.get("bulk_time_step", {})
    if bt.get("rows"):
        lines.append(f"\nTime step in bulk ({bt['scene']}: still after 0.1 s under the lid?)")
        lines.append(f"{'dt':>9}{'mean |v| max':>14}{'lid creep':>11}{'wall s/sim s':>14}")
        for r in bt["rows"]:
            mark = "*" if r["automatic"] else " "
            lines.append(
                f"{r['dt']:>8.2e}{mark}{r['mean_speed_max']:>12.2e}m/s{r['lid_creep']:>9.2e}m"
                f"{r['wall_s_per_simulated_s']:>14.3f}"
            )
        lines.append("(* the scenes' adaptive step, at the end)")
    lines.append("\nRepresentation (errors vs the ideal cube; impact at dt = 2e-6)")
    lines.append(
        f"{'shape':<10}{'volume':>10}{'wall mean/r':>12}{'wall max/r':>11}{'|e-0.5|':>9}"
        f"{'wall s/sim s':>14}"
    )
    for r in result["representations"]["sq"] + result["representations"]["ms_standard"]:
        lines.append(
            f"{r['label']:<10}{r['volume_error']:>10.2e}{r['wall_contact_error_mean_r']:>12.2e}"
            f"{r['wall_contact_error_max_r']:>11.2e}{r['rebound_error']:>9.4f}"
            f"{r['wall_s_per_simulated_s']:>14.3f}"
        )
    for name in SCENE_HOOKS:
        rows = result.get(name)
        if not rows:
            continue
        first = next(iter(rows.values()))
        lines.append(f"\n{name} ({first['what']})")
        lines.append(f"{'shape':<10}{'error':>10}{'wall s':>10}")
        for lab, r in rows.items():
            lines.append(f"{lab:<10}{r['error']:>10.4f}{r['seconds']:>10.1f}")
    pending = [k for k, v in SCENE_HOOKS.items() if v is None]
    if pending:
        lines.append("\nPending (scenes not built yet): " + ", ".join(pending))
    return "\n".join(lines)


def plot(result: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    bt = result.get("bulk_time_step", {}).get("rows")
    fig, ax = plt.subplots(1, 4 if bt else 3, figsize=(20 if bt else 15, 4.4))
    nr = result["newton"]["rows"]
    ax[0].loglog(
        [r["seconds_per_contact"] * 1e6 for r in nr],
        [max(r["overlap_error_max_r"], 1e-17) for r in nr],
        "o-",
    )
    for r in nr:
        ax[0].annotate(
            f"{r['tolerance']:.0e}",
            (r["seconds_per_contact"] * 1e6, max(r["overlap_error_max_r"], 1e-17)),
            fontsize=7,
        )
    ax[0].set_xlabel("time per SQ–SQ contact query [µs]")
    ax[0].set_ylabel("max overlap error / r")
    ax[0].set_title("Newton tolerance")
    tr = result["time_step"]["rows"]
    ax[1].loglog(
        [r["wall_s_per_simulated_s"] for r in tr],
        [max(r["error_vs_small_dt"], 1e-12) for r in tr],
        "s-",
    )
    for r in tr:
        ax[1].annotate(
            f"{r['dt']:.0e}",
            (r["wall_s_per_simulated_s"], max(r["error_vs_small_dt"], 1e-12)),
            fontsize=7,
        )
    ax[1].set_xlabel("wall seconds per simulated second")
    ax[1].set_ylabel("|rebound − rebound(dt → 0)|")
    ax[1].set_title(f"time step ({result['time_step']['scene']})")
    rep = result["representations"]
    for rows, mk, name in ((rep["sq"], "o", "SQ(N)"), (rep["ms_standard"], "s", "MS(k³)")):
        x = [r["wall_s_per_simulated_s"] for r in rows]
        ax[2].loglog(
            x,
            [r["wall_contact_error_mean_r"] for r in rows],
            mk + "-",
            label=f"{name}: wall contact vs cube",
        )
        for r, xx in zip(rows, x, strict=True):
            ax[2].annotate(r["label"], (xx, r["wall_contact_error_mean_r"]), fontsize=7)
    ax[2].loglog(
        [r["wall_s_per_simulated_s"] for r in rep["ms_standard"]],
        [max(r["rebound_error"], 1e-6) for r in rep["ms_standard"]],
        "s--",
        label="MS(k³) standard: |rebound − 0.5|",
    )
    ax[2].loglog(
        [r["wall_s_per_simulated_s"] for r in rep["sq"]],
        [max(r["rebound_error"], 1e-6) for r in rep["sq"]],
        "o--",
        label="SQ(N): |rebound − 0.5|",
    )
    ax[2].set_xlabel("wall seconds per simulated second (impact, one particle)")
    ax[2].set_ylabel("error")
    ax[2].set_title("SQ vs MS: error against cost")
    ax[2].legend(fontsize=7)
    if bt:
        x = [r["wall_s_per_simulated_s"] for r in bt]
        ax[3].loglog(x, [max(r["mean_speed_max"], 1e-12) for r in bt], "d-", label="mean |v| max")
        ax[3].loglog(x, [max(r["lid_creep"], 1e-12) for r in bt], "^--", label="lid creep [m]")
        for r, xx in zip(bt, x, strict=True):
            tag = f"{r['dt']:.1e}" + (" (adaptive)" if r["automatic"] else "")
            ax[3].annotate(tag, (xx, max(r["mean_speed_max"], 1e-12)), fontsize=7)
        ax[3].set_xlabel("wall seconds per simulated second")
        ax[3].set_ylabel("motion left under the lid")
        ax[3].set_title(f"time step in bulk ({BULK_LABEL} at 10 kPa)")
        ax[3].legend(fontsize=7)
    for a in ax:
        a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def accuracy(
    out: str | Path = "results",
    quick: bool = False,
    reference: Reference | None = None,
    reference_name: str = "independent reference",
) -> dict[str, Any]:
    """Run every knob, write OUT/accuracy.json and OUT/accuracy.png; returns the results.
    ``reference``: the SQ–SQ overlap the Newton tolerances are measured against (default: the
    engine at tolerance 1e-14), named ``reference_name`` in the JSON."""
    t0 = time.perf_counter()
    reps = 2 if quick else 5
    result: dict[str, Any] = {
        "newton": newton_tolerance(quick, reps, reference, reference_name),
        "time_step": time_step(quick, 1 if quick else 3),
        "bulk_time_step": bulk_time_step(quick),
        "representations": representations(quick, 1 if quick else 3),
        "pending_hooks": {k: "scene not built yet" for k, v in SCENE_HOOKS.items() if v is None},
    }
    for name, hook in SCENE_HOOKS.items():
        if hook is not None and not quick:
            result[name] = {lab: hook(lab) for lab in ("SQ(N4)", "SQ(N10)", "MS(27)", "MS(125)")}
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    config = {
        "quick": quick,
        "r_m": R,
        "tolerances": TOLERANCES,
        "dts": DTS,
        "dt_ref": DT_REF,
        "bulk_dts": BULK_DTS,
    }
    timing = {"wall_seconds": time.perf_counter() - t0}
    write_json(out_dir / "accuracy.json", "accuracy", result, config, timing)
    plot(result, out_dir / "accuracy.png")
    result["table"] = table(result)
    return result
