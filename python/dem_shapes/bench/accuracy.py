"""What accuracy costs in time: error against cost for each fidelity knob.

``dem-shapes bench accuracy --out DIR`` writes DIR/accuracy.json and DIR/accuracy.png.

Knobs and their measures (times are medians of repeated runs, measured in this run):

- Newton tolerance (1e-4 … 1e-12): overlap error of SQ–SQ contacts against a reference overlap
  (``reference``: a callable given by the caller, e.g. the tests' independent high-precision
  solver; by default the engine at tolerance 1e-14, and the JSON says which) vs the time of one
  cold contact query.
- contact method (midway; tracked at residual tolerances 1e-5 … 1e-10): the overlap and normal
  errors of SQ–SQ contacts a step after they were solved (B moved by up to 1e-3 r and turned by
  up to 1e-3 rad), warm-started as a world carries them, against the full solve at tolerance
  1e-14 at the stepped pose, vs the time of one warm-started query.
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
  ``SCENE_HOOKS`` names them (a name without a callable is recorded as pending). Adding a
  callable there adds its rows to the table.

``accuracy()`` returns an :class:`AccuracyReport`, typed as the scenes' results are: one frozen
dataclass per knob (``newton``: :class:`NewtonKnob` of :class:`NewtonRow`,
``contact_method``: :class:`ContactMethodKnob` of :class:`ContactMethodRow`, ``time_step``:
:class:`TimeStepKnob`, ``bulk_time_step``: :class:`BulkTimeStepKnob`, ``representations``:
:class:`Representations` of :class:`RepresentationRow`, ``scene_errors``: :class:`SceneError`
by hook and label), ``config`` (:class:`AccuracyConfig`), ``wall_seconds``, and ``table()``,
``plot(path=None)``, ``save(out_dir)`` (``DIR/accuracy.json`` and ``DIR/accuracy.png``) and
``from_json(path)``, which reads back what ``save`` wrote.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, ClassVar, Literal, TypeVar, get_args

import numpy as np

from .. import _core, quaternions
from ..output import fields_dict, finish, num, read_scene, reading, subplots, write_json
from ..quaternions import random as random_quaternions
from ..scenes.impact import impact_case
from ..shapes import EDGE, study_shape
from ..world import TimeStepPolicy

R = EDGE / 2
TOLERANCES = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12)
DTS = (8e-6, 4e-6, 2e-6, 1e-6, 5e-7)
DT_REF = 1.25e-7
# (dt, World.time_step): fixed steps, and the scenes' adaptive one (dt its largest step)
BULK_DTS: tuple[tuple[float, TimeStepPolicy], ...] = (
    (2e-6, "fixed"),
    (4e-6, "fixed"),
    (1e-5, "adaptive"),
    (1e-5, "fixed"),
)
BULK_LABEL = "MS(8)"
SQ_NS = (2, 4, 6, 8, 10, 14, 20)
MS_KS = (2, 3, 4, 5)
HOOK_LABELS = ("SQ(N4)", "SQ(N10)", "MS(27)", "MS(125)")
"""The shapes the scene hooks run (full report only)."""

Hook = Literal["rotating_plate_II_critical_angle_vs_arctan_mu", "sliding_work_vs_1"]
"""The scene errors of the full report (``SCENE_HOOKS``)."""
PlateMode = Literal["slide", "tilt", "none"]
"""How a particle on the rotating plate went (``scenes.plates.Mode``)."""


def _float(x: Any) -> float:
    """A float of the saved JSON (null: a non-finite value, NaN again); not a bool or text."""
    if isinstance(x, bool) or not (x is None or isinstance(x, int | float)):
        raise TypeError(f"{x!r} is not a number")
    return num(x)


@dataclass(frozen=True)
class SceneError:
    """One shape's error in a whole scene (a ``SCENE_HOOKS`` entry): the error, what it is
    measured in, the wall time of the run and, for the rotating plate, the mode."""

    error: float
    what: str
    seconds: float
    mode: PlateMode | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"error": self.error, "what": self.what}
        if self.mode is not None:
            d["mode"] = self.mode
        d["seconds"] = self.seconds
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SceneError:
        mode = d.get("mode")
        if mode is not None and mode not in get_args(PlateMode):
            raise ValueError(f"mode = {mode!r}")
        return cls(_float(d["error"]), str(d["what"]), _float(d["seconds"]), mode)


def _plate2_error(label: str) -> SceneError:
    """|critical angle − arctan μ_pp| of rotating plate II (μ_pp = 0.3, quick start 4° below)."""
    import math

    from ..scenes.plates import L_DEFAULT, OMEGA, plate2_case

    mu = 0.3
    t = time.perf_counter()
    o = plate2_case((label, mu, L_DEFAULT, math.atan(mu) - math.radians(4.0), OMEGA))
    err = abs(o.critical_angle_deg - math.degrees(math.atan(mu)))
    return SceneError(err, "deg, plate II, mu_pp = 0.3", time.perf_counter() - t, o.mode)


def _sliding_error(label: str) -> SceneError:
    """|W − 1| of the sliding test (μ_pp = 0.3, driven at 20 mm/s)."""
    from ..scenes.sliding import sliding_case

    t = time.perf_counter()
    c = sliding_case((label, 0.3, 0.02, 400))
    return SceneError(
        abs(c.work_ratio - 1.0), "|W - 1|, sliding, mu_pp = 0.3", time.perf_counter() - t
    )


# name -> callable(label) giving its SceneError, or None for a scene not built yet (pending);
# these run whole scenes (tens of seconds each), so only in the full report, not in --quick.
SCENE_HOOKS: dict[Hook, Callable[[str], SceneError] | None] = {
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


T = TypeVar("T", bound="_Row")


@dataclass(frozen=True)
class _Row:
    """A row of a knob: its fields (floats, bools, text) are the keys of its JSON row."""

    def to_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def from_dict(cls: type[T], d: Mapping[str, Any]) -> T:
        kw: dict[str, Any] = {}
        for f in fields(cls):
            v = d[f.name]
            if f.type == "float":
                kw[f.name] = _float(v)
            elif f.type == "bool":
                if not isinstance(v, bool):
                    raise TypeError(f"{f.name} = {v!r} is not a bool")
                kw[f.name] = v
            else:
                kw[f.name] = str(v)
        return cls(**kw)


@dataclass(frozen=True)
class NewtonRow(_Row):
    """One Newton tolerance: the overlap error (max and median over the cases, / r), the median
    time of one cold contact query and the median iteration count."""

    tolerance: float
    overlap_error_max_r: float
    overlap_error_median_r: float
    seconds_per_contact: float
    iterations_median: float


@dataclass(frozen=True)
class NewtonKnob:
    """The Newton tolerances against ``reference`` (which overlap they were measured against),
    over ``cases`` random SQ–SQ contacts."""

    reference: str
    cases: int
    rows: tuple[NewtonRow, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "reference": self.reference,
            "cases": self.cases,
            "rows": [r.to_dict() for r in self.rows],
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> NewtonKnob:
        rows = tuple(NewtonRow.from_dict(r) for r in d["rows"])
        return cls(str(d["reference"]), int(d["cases"]), rows)


@dataclass(frozen=True)
class ContactMethodRow(_Row):
    """One contact method for a persisting contact (``World.set_contact_method``): the overlap
    error (max and median over the cases, / r) and the normal's largest angle error [rad] a
    step after each case against the reference there, the median time of one warm-started
    contact query, the median count of Newton and chord steps (every solve's) and the
    fraction of cases the tracked correction settled without the full solve."""

    method: str
    tracked_tolerance: float
    overlap_error_max_r: float
    overlap_error_median_r: float
    angle_error_max: float
    seconds_per_contact: float
    iterations_median: float
    short_path_fraction: float


@dataclass(frozen=True)
class ContactMethodKnob:
    """The contact methods, over ``cases`` random SQ–SQ contacts each carried one step (B moved
    by up to ``STEP_MOVE`` r and turned by up to ``STEP_TURN`` rad), against the engine's full
    solve at tolerance 1e-14 at the stepped pose."""

    cases: int
    rows: tuple[ContactMethodRow, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"cases": self.cases, "rows": [r.to_dict() for r in self.rows]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ContactMethodKnob:
        return cls(int(d["cases"]), tuple(ContactMethodRow.from_dict(r) for r in d["rows"]))


@dataclass(frozen=True)
class TimeStepRow(_Row):
    """One time step of the impact: its rebound ratio, the error against the small-dt rebound
    and the wall seconds per simulated second."""

    dt: float
    rebound: float
    error_vs_small_dt: float
    wall_s_per_simulated_s: float


@dataclass(frozen=True)
class TimeStepKnob:
    """The time step on one impact (``scene``), against the rebound at ``reference_dt``."""

    scene: str
    reference_dt: float
    reference_rebound: float
    rows: tuple[TimeStepRow, ...]

    def to_dict(self) -> dict[str, Any]:
        return {
            "scene": self.scene,
            "reference_dt": self.reference_dt,
            "reference_rebound": self.reference_rebound,
            "rows": [r.to_dict() for r in self.rows],
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> TimeStepKnob:
        rows = tuple(TimeStepRow.from_dict(r) for r in d["rows"])
        return cls(str(d["scene"]), _float(d["reference_dt"]), _float(d["reference_rebound"]), rows)


@dataclass(frozen=True)
class BulkTimeStepRow(_Row):
    """One time step of the consolidated packing (``automatic``: the scenes' own step): the
    largest mean |v| and the lid's creep after consolidation, and the wall seconds per simulated
    second."""

    dt: float
    automatic: bool
    mean_speed_max: float
    lid_creep: float
    wall_s_per_simulated_s: float


@dataclass(frozen=True)
class BulkTimeStepKnob:
    """The time step in bulk (``scene``), or why it was not run (``skipped``: the quick report
    leaves it out)."""

    rows: tuple[BulkTimeStepRow, ...] = ()
    scene: str | None = None
    skipped: str | None = None

    def to_dict(self) -> dict[str, Any]:
        if self.skipped is not None:
            return {"skipped": self.skipped}
        return {"scene": self.scene, "rows": [r.to_dict() for r in self.rows]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> BulkTimeStepKnob:
        if "skipped" in d:
            return cls(skipped=str(d["skipped"]))
        return cls(tuple(BulkTimeStepRow.from_dict(r) for r in d["rows"]), str(d["scene"]))


@dataclass(frozen=True)
class RepresentationRow(_Row):
    """One shape against the ideal cube: volume error, wall-contact (support function) error,
    mean and max over wall orientations (/ r), |rebound − 0.5| and the impact's wall seconds per
    simulated second."""

    label: str
    volume_error: float
    wall_contact_error_mean_r: float
    wall_contact_error_max_r: float
    rebound_error: float
    wall_s_per_simulated_s: float


@dataclass(frozen=True)
class Representations:
    """The SQ blockiness rows (``sq``) and the MS sub-sphere count rows (``ms_standard``, the
    standard rule)."""

    sq: tuple[RepresentationRow, ...]
    ms_standard: tuple[RepresentationRow, ...]

    @property
    def rows(self) -> tuple[RepresentationRow, ...]:
        """The SQ rows, then the MS rows."""
        return self.sq + self.ms_standard

    def to_dict(self) -> dict[str, Any]:
        return {
            "sq": [r.to_dict() for r in self.sq],
            "ms_standard": [r.to_dict() for r in self.ms_standard],
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Representations:
        return cls(
            tuple(RepresentationRow.from_dict(r) for r in d["sq"]),
            tuple(RepresentationRow.from_dict(r) for r in d["ms_standard"]),
        )


def newton_tolerance(
    quick: bool = False,
    repeats: int = 5,
    reference: Reference | None = None,
    reference_name: str = "independent reference",
) -> NewtonKnob:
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
            NewtonRow(
                tolerance=tol,
                overlap_error_max_r=max(errs),
                overlap_error_median_r=statistics.median(errs),
                seconds_per_contact=statistics.median(times),
                iterations_median=statistics.median(its),
            )
        )
    return NewtonKnob(
        reference=reference_name if reference is not None else "engine at tolerance 1e-14",
        cases=len(cases),
        rows=tuple(rows),
    )


STEP_MOVE = 1e-3
STEP_TURN = 1e-3
# (method, tracked tolerance); the midway row's tolerance is unused
CONTACT_METHODS: tuple[tuple[Literal["tracked", "midway"], float], ...] = (
    ("midway", 0.0),
    ("tracked", 1e-5),
    ("tracked", 1e-6),
    ("tracked", 1e-7),
    ("tracked", 1e-8),
    ("tracked", 1e-10),
)


def _angle(a: Any, b: Any) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    c = float(a @ b) / float(np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.arccos(min(1.0, max(-1.0, c))))


def contact_method(quick: bool = False, repeats: int = 5) -> ContactMethodKnob:
    """The error and the cost of each contact method on SQ–SQ contacts a step after they were
    solved: each case is solved in full, B moved and turned by one step's worth, and the contact
    there queried warm-started from the first solution, as a world carries it."""
    rng = np.random.default_rng(11)
    cases = []
    for c in _contact_cases(4 if quick else 12):
        sq = _core.Superquadric.cube(R, c["n"])
        e0 = _core.sq_contact(sq, [0, 0, 0], c["qa"], sq, c["pos_b"], c["qb"])
        assert e0 is not None
        ra = quaternions.matrices(c["qa"])
        d = rng.normal(size=3)
        d *= rng.uniform(0, STEP_MOVE) * R / np.linalg.norm(d)
        axis = rng.normal(size=3)
        half = 0.5 * rng.uniform(0, STEP_TURN)
        turn = np.array([np.cos(half), *(np.sin(half) * axis / np.linalg.norm(axis))])
        qb = list(quaternions.multiply(turn, c["qb"]))
        pos_b = list(np.asarray(c["pos_b"]) + d)
        ref = _core.sq_contact(sq, [0, 0, 0], c["qa"], sq, pos_b, qb, tolerance=1e-14)
        assert ref is not None
        warm = list(ra.T @ np.asarray(e0["midway"]))
        cases.append((sq, c["qa"], pos_b, qb, warm, e0["lambda"], ref))
    rows = []
    for method, tol in CONTACT_METHODS:
        errs, angles, times, its, short = [], [], [], [], []
        for sq, qa, pos_b, qb, warm, lam, ref in cases:
            kw: dict[str, Any] = {"method": method, "warm_point": warm, "warm_lambda": lam}
            if method == "tracked":
                kw["tracked_tolerance"] = tol
            res = [
                _core.sq_contact(sq, [0, 0, 0], qa, sq, pos_b, qb, repeat=50, **kw)
                for _ in range(repeats)
            ]
            first = res[0]
            assert first is not None
            times.append(statistics.median(r["seconds"] for r in res if r is not None))
            errs.append(abs(first["overlap"] - ref["overlap"]) / R)
            angles.append(_angle(first["normal"], ref["normal"]))
            its.append(first["iterations"])
            short.append(first["short_path"])
        rows.append(
            ContactMethodRow(
                method=method,
                tracked_tolerance=tol,
                overlap_error_max_r=max(errs),
                overlap_error_median_r=statistics.median(errs),
                angle_error_max=max(angles),
                seconds_per_contact=statistics.median(times),
                iterations_median=statistics.median(its),
                short_path_fraction=sum(short) / len(short),
            )
        )
    return ContactMethodKnob(cases=len(cases), rows=tuple(rows))


def _impact_cost(label: str, dt: float, repeats: int) -> tuple[float, float]:
    """(rebound ratio, median wall seconds per simulated second) of the impact scene."""
    cases = [impact_case(label, dt=dt) for _ in range(repeats)]
    per_sim = [c.wall_seconds / (c.steps * dt) for c in cases]
    return cases[0].rebound_ratio, statistics.median(per_sim)


def time_step(quick: bool = False, repeats: int = 3) -> TimeStepKnob:
    """The impact's rebound (SQ(N6), face first) at each dt against its rebound at ``DT_REF``,
    and the wall time per simulated second."""
    label = "SQ(N6)"
    ref, _ = _impact_cost(label, DT_REF, 1)
    rows = []
    for dt in DTS[1:4] if quick else DTS:
        e, cost = _impact_cost(label, dt, repeats)
        rows.append(TimeStepRow(dt, e, abs(e - ref), cost))
    return TimeStepKnob(f"impact {label}", DT_REF, ref, tuple(rows))


def bulk_time_step(quick: bool = False) -> BulkTimeStepKnob:
    """Rest of a consolidated packing against dt (skipped in the quick report: minutes)."""
    if quick:
        return BulkTimeStepKnob(skipped="quick report")
    from dataclasses import replace

    from ..scenes.jenike import JenikeConfig, consolidated_rest

    rows = []
    for dt, policy in BULK_DTS:
        cfg = replace(JenikeConfig.quick(), dt=dt, time_step=policy)
        r = consolidated_rest(BULK_LABEL, cfg)
        rows.append(
            BulkTimeStepRow(
                dt=r.dt,
                automatic=policy == "adaptive",
                mean_speed_max=r.mean_speed_max,
                lid_creep=r.lid_creep,
                wall_s_per_simulated_s=r.wall_seconds_per_simulated_second,
            )
        )
    return BulkTimeStepKnob(tuple(rows), f"Jenike quick cell, {BULK_LABEL}, 10 kPa")


def _support_error(h: Callable[[np.ndarray], float], n_dirs: int = 400) -> tuple[float, float]:
    """Mean and max over random wall normals of |h(u) - h_cube(u)| / r."""
    rng = np.random.default_rng(3)
    errs = []
    for _ in range(n_dirs):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        errs.append(abs(h(u) - R * np.abs(u).sum()) / R)
    return float(np.mean(errs)), float(np.max(errs))


def representations(quick: bool = False, repeats: int = 3) -> Representations:
    """SQ(N) for each blockiness and MS(k³) for each sub-sphere count (standard rule) against
    the ideal cube: volume, wall contact and impact rebound, and the impact's cost."""
    sq_rows, ms_rows = [], []
    for n in (2, 6, 10) if quick else SQ_NS:
        sq = _core.Superquadric.cube(R, float(n))

        def h_sq(u: np.ndarray, sq: Any = sq) -> float:
            return float(np.dot(sq.support_point(list(u)), u))

        mean_e, max_e = _support_error(h_sq)
        e, cost = _impact_cost(f"SQ(N{n})", 2e-6, repeats)
        sq_rows.append(
            RepresentationRow(
                label=f"SQ(N{n})",
                volume_error=abs(sq.volume / (2 * R) ** 3 - 1),
                wall_contact_error_mean_r=mean_e,
                wall_contact_error_max_r=max_e,
                rebound_error=abs(e - 0.5),
                wall_s_per_simulated_s=cost,
            )
        )
    for k in (2, 3) if quick else MS_KS:
        label = f"MS({k**3})"
        ms = study_shape(label)
        centres, radii = np.asarray(ms.centres), np.asarray(ms.radii)  # type: ignore[union-attr]

        def h_ms(u: np.ndarray, c: Any = centres, r: Any = radii) -> float:
            return float(np.max(c @ u + r))

        mean_e, max_e = _support_error(h_ms)
        e, cost = _impact_cost(label, 2e-6, repeats)
        ms_rows.append(
            RepresentationRow(
                label=label,
                volume_error=abs(ms.volume / (2 * R) ** 3 - 1),
                wall_contact_error_mean_r=mean_e,
                wall_contact_error_max_r=max_e,
                rebound_error=abs(e - 0.5),
                wall_s_per_simulated_s=cost,
            )
        )
    return Representations(tuple(sq_rows), tuple(ms_rows))


def _policy(p: Any) -> TimeStepPolicy:
    """A saved time-step policy name, checked."""
    if p not in get_args(TimeStepPolicy):
        raise TypeError(f"time_step = {p!r} is not one of {get_args(TimeStepPolicy)}")
    return p  # type: ignore[no-any-return]


@dataclass(frozen=True)
class AccuracyConfig:
    """What the report ran: ``quick`` (the small report the tests run: fewer cases and steps, no
    bulk time step, no scene errors), the cube's half-edge ``r_m`` and the knobs' values."""

    quick: bool = False
    r_m: float = R
    tolerances: tuple[float, ...] = TOLERANCES
    dts: tuple[float, ...] = DTS
    dt_ref: float = DT_REF
    bulk_dts: tuple[tuple[float, TimeStepPolicy], ...] = BULK_DTS

    @property
    def variant(self) -> Literal["quick", "full"]:
        """``quick`` or ``full``: which report this is."""
        return "quick" if self.quick else "full"

    def to_dict(self) -> dict[str, Any]:
        """The fields by name, tuples as lists (the ``config`` of the saved JSON)."""
        return fields_dict(self)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> AccuracyConfig:
        """The config ``to_dict`` wrote."""
        if not isinstance(d["quick"], bool):
            raise TypeError(f"quick = {d['quick']!r} is not a bool")
        return cls(
            quick=d["quick"],
            r_m=_float(d["r_m"]),
            tolerances=tuple(_float(x) for x in d["tolerances"]),
            dts=tuple(_float(x) for x in d["dts"]),
            dt_ref=_float(d["dt_ref"]),
            bulk_dts=tuple((_float(x), _policy(p)) for x, p in d["bulk_dts"]),
        )


@dataclass
class AccuracyReport:
    """Error against cost for every fidelity knob (see the module's docs), as the scenes'
    results are: ``table()``, ``plot(path=None)``, ``save(out_dir)`` and ``from_json(path)``.
    ``scene_errors``: the ``SCENE_HOOKS`` that ran, by hook and shape label (none in the quick
    report); ``pending_hooks``: those without a scene yet, with the reason."""

    newton: NewtonKnob
    contact_method: ContactMethodKnob
    time_step: TimeStepKnob
    bulk_time_step: BulkTimeStepKnob
    representations: Representations
    config: AccuracyConfig = field(default_factory=AccuracyConfig)
    scene_errors: dict[Hook, dict[str, SceneError]] = field(default_factory=dict)
    pending_hooks: dict[Hook, str] = field(default_factory=dict)
    wall_seconds: float = 0.0

    SCENE: ClassVar[str] = "accuracy"

    def table(self) -> str:
        lines = ["Newton tolerance (overlap error vs " + self.newton.reference + ")"]
        lines.append(f"{'tol':>8}{'max err/r':>12}{'med err/r':>12}{'µs/contact':>12}{'it':>5}")
        for r in self.newton.rows:
            lines.append(
                f"{r.tolerance:>8.0e}{r.overlap_error_max_r:>12.2e}"
                f"{r.overlap_error_median_r:>12.2e}{r.seconds_per_contact * 1e6:>12.2f}"
                f"{r.iterations_median:>5.0f}"
            )
        cm = self.contact_method
        lines.append(
            f"\nContact method (a step after {cm.cases} contacts, vs the full solve at 1e-14)"
        )
        lines.append(
            f"{'method':<9}{'tol':>8}{'max err/r':>12}{'med err/r':>12}{'angle':>10}"
            f"{'µs/contact':>12}{'it':>5}{'short':>7}"
        )
        for m in cm.rows:
            tol = f"{m.tracked_tolerance:>8.0e}" if m.method == "tracked" else f"{'':>8}"
            lines.append(
                f"{m.method:<9}{tol}{m.overlap_error_max_r:>12.2e}"
                f"{m.overlap_error_median_r:>12.2e}{m.angle_error_max:>10.1e}"
                f"{m.seconds_per_contact * 1e6:>12.2f}{m.iterations_median:>5.1f}"
                f"{m.short_path_fraction:>7.0%}"
            )
        ts = self.time_step
        lines.append(f"\nTime step ({ts.scene}, rebound vs dt = {ts.reference_dt:.2e})")
        lines.append(f"{'dt':>8}{'rebound':>10}{'error':>11}{'wall s/sim s':>14}")
        for t in ts.rows:
            lines.append(
                f"{t.dt:>8.1e}{t.rebound:>10.5f}{t.error_vs_small_dt:>11.2e}"
                f"{t.wall_s_per_simulated_s:>14.3f}"
            )
        bt = self.bulk_time_step
        if bt.rows:
            lines.append(f"\nTime step in bulk ({bt.scene}: still after 0.1 s under the lid?)")
            lines.append(f"{'dt':>9}{'mean |v| max':>14}{'lid creep':>11}{'wall s/sim s':>14}")
            for b in bt.rows:
                mark = "*" if b.automatic else " "
                lines.append(
                    f"{b.dt:>8.2e}{mark}{b.mean_speed_max:>12.2e}m/s{b.lid_creep:>9.2e}m"
                    f"{b.wall_s_per_simulated_s:>14.3f}"
                )
            lines.append("(* the scenes' adaptive step, at the end)")
        lines.append("\nRepresentation (errors vs the ideal cube; impact at dt = 2e-6)")
        lines.append(
            f"{'shape':<10}{'volume':>10}{'wall mean/r':>12}{'wall max/r':>11}{'|e-0.5|':>9}"
            f"{'wall s/sim s':>14}"
        )
        for p in self.representations.rows:
            lines.append(
                f"{p.label:<10}{p.volume_error:>10.2e}{p.wall_contact_error_mean_r:>12.2e}"
                f"{p.wall_contact_error_max_r:>11.2e}{p.rebound_error:>9.4f}"
                f"{p.wall_s_per_simulated_s:>14.3f}"
            )
        for name, per in self.scene_errors.items():
            if not per:
                continue
            first = next(iter(per.values()))
            lines.append(f"\n{name} ({first.what})")
            lines.append(f"{'shape':<10}{'error':>10}{'wall s':>10}")
            for lab, s in per.items():
                lines.append(f"{lab:<10}{s.error:>10.4f}{s.seconds:>10.1f}")
        if self.pending_hooks:
            lines.append("\nPending (scenes not built yet): " + ", ".join(self.pending_hooks))
        return "\n".join(lines)

    def figure_notes(self) -> list[str]:
        """The lines under the figure: which report it shows, and what it leaves out."""
        notes = [f"{self.config.variant} report"]
        if self.bulk_time_step.skipped is not None:
            notes.append(f"time step in bulk: not run ({self.bulk_time_step.skipped})")
        return notes

    def plot(self, path: str | Path | None = None) -> Any:
        """The figure: error against cost for each knob; with ``path``, saved there."""
        bt = self.bulk_time_step.rows
        fig, ax = subplots(1, 4 if bt else 3, figsize=(20 if bt else 15, 4.4))
        nr = self.newton.rows
        ax[0].loglog(
            [r.seconds_per_contact * 1e6 for r in nr],
            [max(r.overlap_error_max_r, 1e-17) for r in nr],
            "o-",
        )
        for r in nr:
            ax[0].annotate(
                f"{r.tolerance:.0e}",
                (r.seconds_per_contact * 1e6, max(r.overlap_error_max_r, 1e-17)),
                fontsize=7,
            )
        for m in self.contact_method.rows:
            tag = m.method if m.method == "midway" else f"tracked {m.tracked_tolerance:.0e}"
            ax[0].loglog(
                [m.seconds_per_contact * 1e6],
                [max(m.overlap_error_max_r, 1e-17)],
                "^" if m.method == "tracked" else "v",
                color="C3",
            )
            ax[0].annotate(
                tag, (m.seconds_per_contact * 1e6, max(m.overlap_error_max_r, 1e-17)), fontsize=7
            )
        ax[0].set_xlabel("time per SQ–SQ contact query [µs] (o cold; ^ v a step later, warm)")
        ax[0].set_ylabel("max overlap error / r")
        ax[0].set_title("Newton tolerance")
        tr = self.time_step.rows
        ax[1].loglog(
            [t.wall_s_per_simulated_s for t in tr],
            [max(t.error_vs_small_dt, 1e-12) for t in tr],
            "s-",
        )
        for t in tr:
            ax[1].annotate(
                f"{t.dt:.0e}",
                (t.wall_s_per_simulated_s, max(t.error_vs_small_dt, 1e-12)),
                fontsize=7,
            )
        ax[1].set_xlabel("wall seconds per simulated second")
        ax[1].set_ylabel("|rebound − rebound(dt → 0)|")
        ax[1].set_title(f"time step ({self.time_step.scene})")
        rep = self.representations
        for rows, mk, name in ((rep.sq, "o", "SQ(N)"), (rep.ms_standard, "s", "MS(k³)")):
            x = [p.wall_s_per_simulated_s for p in rows]
            ax[2].loglog(
                x,
                [p.wall_contact_error_mean_r for p in rows],
                mk + "-",
                label=f"{name}: wall contact vs cube",
            )
            for p, xx in zip(rows, x, strict=True):
                ax[2].annotate(p.label, (xx, p.wall_contact_error_mean_r), fontsize=7)
        ax[2].loglog(
            [p.wall_s_per_simulated_s for p in rep.ms_standard],
            [max(p.rebound_error, 1e-6) for p in rep.ms_standard],
            "s--",
            label="MS(k³) standard: |rebound − 0.5|",
        )
        ax[2].loglog(
            [p.wall_s_per_simulated_s for p in rep.sq],
            [max(p.rebound_error, 1e-6) for p in rep.sq],
            "o--",
            label="SQ(N): |rebound − 0.5|",
        )
        ax[2].set_xlabel("wall seconds per simulated second (impact, one particle)")
        ax[2].set_ylabel("error")
        ax[2].set_title("SQ vs MS: error against cost")
        ax[2].legend(fontsize=7)
        if bt:
            x = [b.wall_s_per_simulated_s for b in bt]
            ax[3].loglog(x, [max(b.mean_speed_max, 1e-12) for b in bt], "d-", label="mean |v| max")
            ax[3].loglog(x, [max(b.lid_creep, 1e-12) for b in bt], "^--", label="lid creep [m]")
            for b, xx in zip(bt, x, strict=True):
                tag = f"{b.dt:.1e}" + (" (adaptive)" if b.automatic else "")
                ax[3].annotate(tag, (xx, max(b.mean_speed_max, 1e-12)), fontsize=7)
            ax[3].set_xlabel("wall seconds per simulated second")
            ax[3].set_ylabel("motion left under the lid")
            ax[3].set_title(f"time step in bulk ({BULK_LABEL} at 10 kPa)")
            ax[3].legend(fontsize=7)
        for a in ax:
            a.grid(alpha=0.3, which="both")
        return finish(fig, path, dpi=130, notes=self.figure_notes())

    def _results_json(self) -> dict[str, Any]:
        results: dict[str, Any] = {
            "newton": self.newton.to_dict(),
            "contact_method": self.contact_method.to_dict(),
            "time_step": self.time_step.to_dict(),
            "bulk_time_step": self.bulk_time_step.to_dict(),
            "representations": self.representations.to_dict(),
            "pending_hooks": dict(self.pending_hooks),
        }
        for name, per in self.scene_errors.items():
            results[name] = {lab: s.to_dict() for lab, s in per.items()}
        return results

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        """Write ``OUT/accuracy.json`` and ``OUT/accuracy.png``; returns (json path, png
        path)."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        timing = {"wall_seconds": self.wall_seconds}
        j = write_json(
            out / f"{self.SCENE}.json",
            self.SCENE,
            self._results_json(),
            self.config.to_dict(),
            timing,
        )
        p = out / f"{self.SCENE}.png"
        self.plot(p)
        return j, p

    @classmethod
    def from_json(cls, path: str | Path) -> AccuracyReport:
        """A saved ``accuracy.json`` (``save``) read back. A file of another scene, or one that
        lacks an entry, raises ``InvalidParameterError`` naming the path."""
        p = Path(path)
        with reading(p):
            doc = read_scene(p, cls.SCENE)
            res = doc["results"]
            hooks: tuple[Hook, ...] = get_args(Hook)
            pending: dict[Hook, str] = {}
            for k, v in res["pending_hooks"].items():
                if k not in hooks:
                    raise ValueError(f"pending_hooks: {k!r} is not a scene hook")
                pending[k] = str(v)
            errors = {
                h: {lab: SceneError.from_dict(s) for lab, s in res[h].items()}
                for h in hooks
                if h in res
            }
            return cls(
                newton=NewtonKnob.from_dict(res["newton"]),
                contact_method=ContactMethodKnob.from_dict(res["contact_method"]),
                time_step=TimeStepKnob.from_dict(res["time_step"]),
                bulk_time_step=BulkTimeStepKnob.from_dict(res["bulk_time_step"]),
                representations=Representations.from_dict(res["representations"]),
                config=AccuracyConfig.from_dict(doc["config"]),
                scene_errors=errors,
                pending_hooks=pending,
                wall_seconds=_float(doc["timing"]["wall_seconds"]),
            )


def accuracy(
    out: str | Path | None = None,
    quick: bool = False,
    reference: Reference | None = None,
    reference_name: str = "independent reference",
) -> AccuracyReport:
    """Run every knob; with ``out``, write OUT/accuracy.json and OUT/accuracy.png
    (``AccuracyReport.save``). ``reference``: the SQ–SQ overlap the Newton tolerances are
    measured against (default: the engine at tolerance 1e-14), named ``reference_name`` in the
    report."""
    t0 = time.perf_counter()
    reps = 2 if quick else 5
    newton = newton_tolerance(quick, reps, reference, reference_name)
    method = contact_method(quick, reps)
    steps = time_step(quick, 1 if quick else 3)
    bulk = bulk_time_step(quick)
    reps_ = representations(quick, 1 if quick else 3)
    errors: dict[Hook, dict[str, SceneError]] = {}
    for name, hook in SCENE_HOOKS.items():
        if hook is not None and not quick:
            errors[name] = {lab: hook(lab) for lab in HOOK_LABELS}
    report = AccuracyReport(
        newton=newton,
        contact_method=method,
        time_step=steps,
        bulk_time_step=bulk,
        representations=reps_,
        config=AccuracyConfig(quick=quick),
        scene_errors=errors,
        pending_hooks={k: "scene not built yet" for k, v in SCENE_HOOKS.items() if v is None},
        wall_seconds=time.perf_counter() - t0,
    )
    if out is not None:
        report.save(out)
    return report
