"""The cost study (the study's Fig. 15) on a bed that other codes can run side by side.

15 × 15 × 9 = 2025 particles on a simple cubic lattice of spacing 2.08 × the particle's bounding
radius, each displaced at random by up to ±0.035 bounding radii and randomly oriented (seeded), in
an open-topped box of five plane walls of side 15 lattice spacings; particle Y = 2.5e7 Pa, wall
Y = 2.5e10 Pa, Poisson 0.25, density 4100, e = 0.5 and friction 0.5 for every pair, gravity 9.81,
dt = 2e-6 s; settle, then time. The baseline, ``sphere_volume_equivalent``, is the sphere of the
cube's volume (edge 2 mm; diameter 2.48 mm): not the study label ``sphere``, the sphere of
diameter = edge (SQ(N2)), which the bench runs too when asked for it.

``cost()`` returns a :class:`CostResult`, typed as the scenes' results are: ``cases``
(:class:`CostCase` by label), ``config`` (:class:`CostConfig`), ``wall_seconds``, and
``table()``, ``plot(path=None)``, ``save(out_dir)`` (``DIR/cost.json`` and ``DIR/cost.png``) and
``from_json(path)``, which reads back what ``save`` wrote. ``targets()`` judges the run against
the project's cost targets (a list of :class:`Target`).
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, ClassVar, Literal, get_args

import numpy as np

from .._core import Sphere
from ..errors import InvalidParameterError
from ..output import fields_dict, finish, num, read_scene, reading, subplots, write_json
from ..quaternions import random as random_quaternions
from ..shapes import EDGE, parse_label, study_shape
from ..world import World

BASELINE = "sphere_volume_equivalent"
"""The label of the cost baseline: the sphere of the cube's volume."""

COST_LABELS = [
    BASELINE,
    "SQ(N2)",
    "SQ(N3)",
    "SQ(N4)",
    "SQ(N5)",
    "SQ(N6)",
    "SQ(N7)",
    "SQ(N8)",
    "SQ(N9)",
    "SQ(N10)",
    "MS(8)",
    "MS(27)",
    "MS(64)",
    "MS(125)",
    "MS(64) hollow",
    "MS(125) hollow",
]
Size = Literal["small", "large"]
"""The cost beds: small = 15 × 15 × 9 = 2025 particles, large = 32 × 32 × 20 = 20480."""
SIZES: dict[Size, tuple[int, int, int]] = {"small": (15, 15, 9), "large": (32, 32, 20)}
QUICK_DIMS = (4, 4, 3)
"""The quick bed (what the tests run)."""
TIMING = (
    "every bed settled first; then `repeats` rounds over all shapes (and variants), "
    "timed_steps // repeats steps each; medians"
)
TargetName = Literal["sq_us_per_particle_step", "sq_over_sphere", "sq_flat_in_n", "ms_slope"]
"""The cost targets of issue 3 that the bench judges (``targets``)."""


def _shape(label: str) -> Any:
    """The particle a cost label names: the baseline sphere, else a study label's shape."""
    if label == BASELINE:
        return Sphere(EDGE * (3 / (4 * math.pi)) ** (1 / 3))
    return study_shape(label)


def cost_bed(label: str, dims: tuple[int, int, int] = SIZES["small"], seed: int = 1) -> World:
    """Build the bed for one shape (not yet settled)."""
    shape = _shape(label)
    rb = shape.bounding_radius
    s = 2.08 * rb
    nx, ny, nz = dims
    w = World(dt=2e-6, gravity=(0.0, 0.0, -9.81))
    mp = w.add_material(density=4100.0, poisson=0.25, young=2.5e7)
    mw = w.add_material(density=4100.0, poisson=0.25, young=2.5e10)
    for a, b in ((mp, mp), (mp, mw), (mw, mw)):
        w.set_pair(a, b, 0.5, 0.5)
    w.ms_rule = "standard"
    rng = np.random.default_rng(seed)
    ii, jj, kk = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = (np.stack([ii, jj, kk], -1).reshape(-1, 3) + 0.5) * s
    pos += rng.uniform(-0.035 * rb, 0.035 * rb, size=pos.shape)
    sid = w.add_shape(shape)
    w.add_particles(sid, mp, pos, quaternions=random_quaternions(rng, pos.shape[0]))
    side = 15 * s if dims == SIZES["small"] else max(nx, ny) * s
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    w.add_plane((0, 0, 0), (1, 0, 0), mw)
    w.add_plane((0, 0, 0), (0, 1, 0), mw)
    w.add_plane((side, side, 0), (-1, 0, 0), mw)
    w.add_plane((side, side, 0), (0, -1, 0), mw)
    return w


@dataclass(frozen=True)
class CostConfig:
    """What a cost run ran: the bed (``size``, ``dims``; ``size`` is "quick" for the quick
    bed), the steps, the model's parameters, the shapes (``labels``) and how it was timed."""

    size: Literal["quick", "small", "large"] = "small"
    dims: tuple[int, int, int] = SIZES["small"]
    settle_steps: int = 30_000
    timed_steps: int = 20_000
    repeats: int = 3
    dt: float = 2e-6
    young_particle: float = 2.5e7
    young_wall: float = 2.5e10
    poisson: float = 0.25
    density: float = 4100.0
    restitution: float = 0.5
    friction: float = 0.5
    spacing_over_bounding_radius: float = 2.08
    jitter_over_bounding_radius: float = 0.035
    labels: tuple[str, ...] = ()
    quick: bool = False
    timing: str = TIMING

    def note(self) -> str:
        """What a figure says about the run: "quick bed, 4 × 4 × 3 lattice"."""
        return f"{self.size} bed, {' × '.join(map(str, self.dims))} lattice"

    def to_dict(self) -> dict[str, Any]:
        """The fields by name, tuples as lists (the ``config`` of the saved JSON)."""
        return fields_dict(self)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> CostConfig:
        """The config ``to_dict`` wrote; every field must be there, and nothing else."""
        names = [f.name for f in fields(cls)]
        missing = [n for n in names if n not in d]
        extra = [k for k in d if k not in names]
        if missing or extra:
            raise ValueError(f"config: missing {missing}, unknown {extra}")
        if d["size"] not in ("quick", *get_args(Size)):
            raise ValueError(f"size = {d['size']!r}")
        nx, ny, nz = (int(x) for x in d["dims"])
        return cls(
            **{n: d[n] for n in names if n not in ("dims", "labels")},
            dims=(nx, ny, nz),
            labels=tuple(str(x) for x in d["labels"]),
        )


@dataclass(frozen=True)
class CostCase:
    """One shape (or effect variant) on the bed: the median µs per particle-step and each timed
    run's, contacts per particle, the Newton solves' iterations and fallbacks, the shape's
    sub-spheres and blockiness, and the seconds its bed took to settle."""

    label: str
    particles: int
    us_per_particle_step: float
    us_per_particle_step_runs: tuple[float, ...]
    contacts_per_particle: float
    newton_iterations_mean: float
    newton_iterations_max: int
    newton_fallbacks: int
    sub_spheres: int
    blockiness: float
    settle_seconds: float


@dataclass
class CostResult:
    """The cost bed's cases by label (effect variants "LABEL [variant]"), as the scenes'
    results are: ``table()``, ``plot(path=None)``, ``save(out_dir)``, ``from_json(path)``."""

    cases: dict[str, CostCase]
    config: CostConfig
    wall_seconds: float = 0.0

    SCENE: ClassVar[str] = "cost"

    @property
    def particles(self) -> int:
        """The bed's particle count (0 without cases)."""
        return next(iter(self.cases.values())).particles if self.cases else 0

    @property
    def relative_costs(self) -> dict[str, float]:
        """Cost per particle-step over the baseline's (``BASELINE``) by label (none without
        it)."""
        base = self.cases.get(BASELINE)
        if base is None:
            return {}
        return {
            k: c.us_per_particle_step / base.us_per_particle_step for k, c in self.cases.items()
        }

    def table(self) -> str:
        rel = self.relative_costs
        lines = [
            f"{'shape':<16}{'us/particle-step':>17}{'x sph_V':>10}{'contacts/p':>12}"
            f"{'newton it':>11}"
        ]
        for k, c in self.cases.items():
            lines.append(
                f"{k:<16}{c.us_per_particle_step:>17.3f}{rel.get(k, float('nan')):>10.2f}"
                f"{c.contacts_per_particle:>12.2f}{c.newton_iterations_mean:>11.2f}"
            )
        t = targets_table(self.targets())
        return "\n".join(lines) + ("\n" + t if t else "")

    def rows(self) -> list[CostRow]:
        """The shapes of the figure and the targets: those with a ratio to the baseline."""
        rel = self.relative_costs
        return [
            CostRow(k, c.sub_spheres, c.blockiness, rel[k], c.us_per_particle_step)
            for k, c in self.cases.items()
            if k in rel
        ]

    def targets(self) -> list[Target]:
        """Issue 3's cost targets against this run (see ``targets``)."""
        return targets(self.rows())

    def plot(self, path: str | Path | None = None) -> Any:
        return _draw(self.rows(), f"{self.particles} particles", path, [self.config.note()])

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        """Write ``OUT/cost.json`` and ``OUT/cost.png``; returns (json path, png path)."""
        out = Path(out_dir)
        rel = self.relative_costs
        results = {
            k: {
                "us_per_particle_step": c.us_per_particle_step,
                "us_per_particle_step_runs": c.us_per_particle_step_runs,
                "contacts_per_particle": c.contacts_per_particle,
                "relative_to_sphere": rel.get(k),
                "newton_iterations_mean": c.newton_iterations_mean,
                "newton_iterations_max": c.newton_iterations_max,
                "newton_fallbacks": c.newton_fallbacks,
                "sub_spheres": c.sub_spheres,
                "blockiness": c.blockiness,
                "settle_seconds": c.settle_seconds,
            }
            for k, c in self.cases.items()
        }
        timing = {
            "wall_seconds": self.wall_seconds,
            "particles": self.particles,
            "steps": self.config.settle_steps + self.config.timed_steps,
        }
        tg = {t.name: t.to_dict() for t in self.targets()}
        j = write_json(
            out / f"{self.SCENE}.json",
            self.SCENE,
            results,
            self.config.to_dict(),
            timing,
            {"targets": tg},
        )
        p = out / f"{self.SCENE}.png"
        self.plot(p)
        return j, p

    @classmethod
    def from_json(cls, path: str | Path) -> CostResult:
        """A saved ``cost.json`` (``save``) read back. A file of another scene, one that lacks
        an entry, or one whose ratios are not to ``BASELINE`` (files from before the baseline
        had its own label called it "sphere"; ``plot_files`` and ``bench cost --combine`` still
        draw them) raises ``InvalidParameterError`` naming the path."""
        p = Path(path)
        with reading(p):
            doc = read_scene(p, cls.SCENE)
            particles = int(doc["timing"]["particles"])
            cases = {
                k: CostCase(
                    label=_case_label(k),
                    particles=particles,
                    us_per_particle_step=num(r["us_per_particle_step"]),
                    us_per_particle_step_runs=tuple(num(x) for x in r["us_per_particle_step_runs"]),
                    contacts_per_particle=num(r["contacts_per_particle"]),
                    newton_iterations_mean=num(r["newton_iterations_mean"]),
                    newton_iterations_max=int(r["newton_iterations_max"]),
                    newton_fallbacks=int(r["newton_fallbacks"]),
                    sub_spheres=int(r["sub_spheres"]),
                    blockiness=num(r["blockiness"]),
                    settle_seconds=num(r.get("settle_seconds")),
                )
                for k, r in doc["results"].items()
            }
            res = cls(
                cases, CostConfig.from_dict(doc["config"]), num(doc["timing"]["wall_seconds"])
            )
        rel = res.relative_costs
        for k, r in doc["results"].items():
            saved = r.get("relative_to_sphere")
            if saved is not None and not math.isclose(saved, rel.get(k, math.nan), rel_tol=1e-12):
                raise InvalidParameterError(
                    f"path = {str(p)!r}: relative_to_sphere of {k} = {saved} is not its cost "
                    f"over that of {BASELINE} (a file from before the baseline had its own "
                    "label; `dem-shapes bench cost --combine` draws it)",
                    parameter="path",
                )
        return res


def _case_label(key: str) -> str:
    """The shape label of a case key ("LABEL [variant]" for an effect variant)."""
    return key.split(" [", 1)[0]


@dataclass(frozen=True)
class CostRow:
    """One shape of a cost figure: its label, sub-spheres, blockiness, cost / sphere cost and
    µs per particle-step."""

    label: str
    sub_spheres: int
    blockiness: float
    relative: float
    us: float = float("nan")


def _draw(
    rows: list[CostRow], what: str, path: str | Path | None, notes: list[str] | None = None
) -> Any:
    """The study's Fig. 15: cost / sphere cost against sub-sphere count (MS, full and hollow) and
    against blockiness (SQ), one panel per family present. Effect variants ("LABEL [variant]")
    are left out."""
    rows = [r for r in rows if "[" not in r.label]
    ms = [r for r in rows if r.label.startswith("MS")]
    sq = sorted((r.blockiness, r.relative) for r in rows if r.label.startswith("SQ"))
    panels = [k for k, has in (("ms", ms), ("sq", sq)) if has] or ["sq"]
    fig, axes = subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    for ax, kind in zip(axes[0], panels, strict=True):
        if kind == "ms":
            for hollow, marker in ((False, "o-"), (True, "s--")):
                pts = sorted(
                    (r.sub_spheres, r.relative) for r in ms if ("hollow" in r.label) == hollow
                )
                if pts:
                    ax.plot(*zip(*pts, strict=True), marker, label="hollow" if hollow else "full")
            ax.set_xlabel("sub-spheres per particle")
            ax.set_title("multi-sphere")
            ax.legend()
        else:
            if sq:
                ax.plot(*zip(*sq, strict=True), "o-")
            ax.set_xlabel("blockiness N")
            ax.set_title("superquadric")
        ax.grid(alpha=0.3)
        ax.set_ylim(bottom=0)
    axes[0][0].set_ylabel("cost / volume-equivalent sphere's cost")
    fig.suptitle(f"Cost per particle-step relative to the volume-equivalent sphere ({what})")
    return finish(fig, path, dpi=130, notes=notes)


def load_rows(paths: list[str | Path]) -> tuple[list[CostRow], list[int]]:
    """The shapes of saved ``cost.json`` files, each with its own run's sphere ratio, and the
    files' particle counts."""
    rows: list[CostRow] = []
    sizes = []
    for f in paths:
        doc = json.loads(Path(f).read_text())
        sizes.append(doc.get("timing", {}).get("particles", 0))
        for k, r in doc["results"].items():
            if r.get("relative_to_sphere") is not None:
                rows.append(
                    CostRow(
                        k,
                        r["sub_spheres"],
                        r["blockiness"],
                        r["relative_to_sphere"],
                        r.get("us_per_particle_step", float("nan")),
                    )
                )
    return rows, sizes


def _draw_files(rows: list[CostRow], sizes: list[int], path: str | Path | None) -> Any:
    what = ", ".join(f"{n} particles" for n in sorted(set(sizes)))
    return _draw(rows, f"{what}; each file's own sphere run", path)


def plot_files(paths: list[str | Path], path: str | Path | None = None) -> Any:
    """Fig. 15 from saved ``cost.json`` files, e.g. an SQ run and an MS run made side by side:
    each shape keeps the ratio to the sphere of its own run (``relative_to_sphere``)."""
    return _draw_files(*load_rows(paths), path)


def combine(paths: list[str | Path], out_dir: str | Path) -> tuple[str, Path]:
    """``bench cost --combine``: the files read once, their Fig. 15 written to
    ``out_dir/cost.png``; returns the targets' table and the figure's path."""
    rows, sizes = load_rows(paths)
    out = Path(out_dir) / "cost.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    _draw_files(rows, sizes, out)
    return targets_table(targets(rows)), out


@dataclass(frozen=True)
class Target:
    """One cost target: its name, what it asks (``target``), the measured value and its limit;
    ``met`` and ``factor`` = measured / limit (> 1: missed by that factor)."""

    name: TargetName
    target: str
    measured: float
    limit: float

    @property
    def met(self) -> bool:
        return bool(self.measured <= self.limit)

    @property
    def factor(self) -> float:
        return self.measured / self.limit

    def to_dict(self) -> dict[str, Any]:
        """The entry of the saved JSON's ``targets`` (keyed by ``name``)."""
        return {
            "target": self.target,
            "measured": self.measured,
            "limit": self.limit,
            "met": self.met,
            "factor": self.factor,
        }


def targets(rows: list[CostRow]) -> list[Target]:
    """The cost targets of issue 3 that this bench measures (see ``Target``), in a fixed order.
    Only those whose shapes are present; effect variants are left out. The µs target is a
    one-core figure: run with ``RAYON_NUM_THREADS=1``."""
    rows = [r for r in rows if "[" not in r.label]
    sq = [r for r in rows if r.label.startswith("SQ")]
    sq_study = [r for r in sq if 4 <= r.blockiness <= 10]
    ms = sorted(
        (r.sub_spheres, r.relative)
        for r in rows
        if r.label.startswith("MS") and "hollow" not in r.label
    )
    out: list[Target] = []

    def put(name: TargetName, what: str, measured: float, limit: float) -> None:
        out.append(Target(name, what, measured, limit))

    if sq_study:
        put(
            "sq_us_per_particle_step",
            "SQ(N4 ... N10) us per particle-step (max) <= 0.4",
            max(r.us for r in sq_study),
            0.4,
        )
    if sq:
        put("sq_over_sphere", "SQ cost / sphere cost (max) <= 3", max(r.relative for r in sq), 3.0)
    if len(sq) >= 2:
        us = [r.us for r in sq]
        put("sq_flat_in_n", "SQ cost, max / min over N <= 1.2", max(us) / min(us), 1.2)
    if len(ms) >= 2:
        x, y = np.array(ms, dtype=float).T
        slope = float(np.polyfit(x, y, 1)[0])
        put("ms_slope", "MS cost / sphere cost per added sub-sphere <= 1.0", slope, 1.0)
    return out


def targets_table(ts: list[Target]) -> str:
    """One line per target: what it asks, the measured value, met or by what factor missed."""
    lines = []
    for t in ts:
        verdict = "met" if t.met else f"missed, {t.factor:.2f}x the limit"
        lines.append(f"target {t.target}: {t.measured:.3f} ({verdict})")
    return "\n".join(lines)


EFFECT_VARIANTS: dict[str, dict[str, Any]] = {
    "full": {},
    "frictionless": {"tangential": "none"},
    "no_rotation": {"rotation": False},
    "epsd": {"rolling": "epsd", "rolling_damping": 0.3},
}


@dataclass
class _Settled:
    """One shape's bed, settled once with the full model and checkpointed."""

    label: str
    world: World
    checkpoint: Path
    settle_seconds: float


def _settle(
    label: str, dims: tuple[int, int, int], settle_steps: int, ckpt: Path, progress: bool
) -> _Settled:
    """Build and settle one shape's bed (seed 1) and checkpoint it to ``ckpt``."""
    t0 = time.perf_counter()
    w = cost_bed(label, dims, seed=1)
    w.run(settle_steps, progress=f"settle {label}" if progress else False)
    settle_s = time.perf_counter() - t0
    w.save_checkpoint(ckpt)
    return _Settled(label, w, ckpt, settle_s)


def _time_variant(b: _Settled, v: str, steps: int) -> _Window:
    b.world.load_checkpoint(b.checkpoint)
    b.world.set_effects(**EFFECT_VARIANTS[v])
    if v == "epsd":
        b.world.set_pair(0, 0, 0.5, 0.5, rolling_friction=0.01)
        b.world.set_pair(0, 1, 0.5, 0.5, rolling_friction=0.01)
    return _window(b.world, steps)


@dataclass
class _Window:
    us: float
    contacts: list[float]
    it_sum: int
    solves: int
    it_max: int
    fallbacks: int


def _window(w: World, steps: int) -> _Window:
    """Time ``steps`` steps (in ten chunks, reading the counters between them)."""
    n = w.n_particles
    chunk = max(1, steps // 10)
    win = _Window(0.0, [], 0, 0, 0, 0)
    elapsed, done = 0.0, 0
    while done < steps:
        k = min(chunk, steps - done)
        t = time.perf_counter()
        w.step(k)
        elapsed += time.perf_counter() - t
        done += k
        st = w.stats()
        win.contacts.append(st["contacts"] / n)
        win.it_sum += st["newton_iterations"]
        win.solves += st["newton_solves"]
        win.it_max = max(win.it_max, st["newton_max_iterations"])
        win.fallbacks += st["newton_fallbacks"]
    win.us = elapsed / (n * steps) * 1e6
    return win


def _case(label: str, n: int, wins: list[_Window], settle_s: float) -> CostCase:
    kind, par, _ = ("sphere", 0.0, False) if label == BASELINE else parse_label(label)
    runs = [x.us for x in wins]
    solves = sum(x.solves for x in wins)
    shape = _shape(label)
    return CostCase(
        label=label,
        particles=n,
        us_per_particle_step=float(np.median(runs)),
        us_per_particle_step_runs=tuple(runs),
        contacts_per_particle=float(np.mean([c for x in wins for c in x.contacts])),
        newton_iterations_mean=sum(x.it_sum for x in wins) / solves if solves else 0.0,
        newton_iterations_max=max(x.it_max for x in wins),
        newton_fallbacks=sum(x.fallbacks for x in wins),
        sub_spheres=getattr(shape, "n_spheres", 1),
        blockiness=par if kind == "sq" else 0.0,
        settle_seconds=settle_s,
    )


def cost(
    labels: list[str] | None = None,
    size: Size = "small",
    settle_steps: int = 30_000,
    timed_steps: int = 20_000,
    repeats: int = 3,
    quick: bool = False,
    progress: bool = True,
    effects: bool = False,
    out_dir: str | Path | None = None,
) -> CostResult:
    """Run the cost bed for each shape; timings are medians of ``repeats`` timed runs. With
    ``effects``, each shape is also timed frictionless, without rotation and with EPSD rolling
    resistance (results keyed ``"LABEL [variant]"``). Every bed is settled first, then the timed
    windows go round all shapes and variants in turn (``repeats`` rounds of ``timed_steps //
    repeats`` steps), so the ratios between shapes come from windows measured side by side. With
    ``out_dir``, the table and plot are written after every round (a long run stopped part-way
    keeps what it measured; all shapes are settled before the first round)."""
    if size not in SIZES:
        raise InvalidParameterError(
            f"size = {size!r} is out of range: must be one of {list(SIZES)}"
        )
    dims = SIZES[size]
    if quick:
        dims, settle_steps, timed_steps = QUICK_DIMS, 8000, 300
        labels = labels or [BASELINE, "SQ(N4)", "MS(8)"]
    labels = labels or COST_LABELS
    for lb in labels:
        if lb != BASELINE:
            parse_label(lb)
    config = CostConfig(
        size="quick" if quick else size,
        dims=dims,
        settle_steps=settle_steps,
        timed_steps=timed_steps,
        repeats=repeats,
        labels=tuple(labels),
        quick=quick,
    )
    t0 = time.perf_counter()
    variants = list(EFFECT_VARIANTS) if effects else ["full"]
    per_run = max(1, timed_steps // repeats)
    cases: dict[str, CostCase] = {}
    bar: Any = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(labels) * (1 + repeats), desc="cost", unit="stage")
    # Every shape is settled first; the timed windows then go round the shapes ``repeats``
    # times, so that a slow spell of the machine falls on all shapes alike (the ratios to the
    # sphere are the figures that matter), and each timing is the median of its windows.
    with tempfile.TemporaryDirectory() as tmp:
        beds = []
        for k, lb in enumerate(labels):
            beds.append(_settle(lb, dims, settle_steps, Path(tmp) / f"{k}.ckpt", progress))
            if bar is not None:
                bar.update()
        windows: dict[tuple[str, str], list[_Window]] = {}
        for _ in range(repeats):
            for b in beds:
                for v in variants:
                    windows.setdefault((b.label, v), []).append(_time_variant(b, v, per_run))
                if bar is not None:
                    bar.update()
            for b in beds:
                for v in variants:
                    key = b.label if v == "full" else f"{b.label} [{v}]"
                    cases[key] = _case(
                        b.label, b.world.n_particles, windows[(b.label, v)], b.settle_seconds
                    )
            if out_dir is not None:
                CostResult(dict(cases), config, time.perf_counter() - t0).save(out_dir)
    if bar is not None:
        bar.close()
    return CostResult(cases=cases, config=config, wall_seconds=time.perf_counter() - t0)
