"""The sphere variants of the scenes side by side with a peer code, LIGGGHTS-PUBLIC 3.8.

Each case runs the same set-up in both codes, one process and one core each: this engine from
Python, LIGGGHTS from the commented input decks in ``benches/peers/liggghts/`` (``in.CASE``),
fed the same geometry, materials, time step and fill by ``-var`` and by files the driver writes
(meshes, particle lists). LIGGGHTS's printed series are parsed and the scene's own measurement
is applied to both codes' series alike.

Cases (``CASES``):

- ``impact``: a sphere hits a plane at 0.01 m/s (scene 1); the rebound ratio.
- ``plate1``: a sphere with its rotation locked on a turning plate (scene 4): a free sphere
  rolls off at any angle, a locked one slides at arctan μ_pw; the critical angle.
- ``jenike``: the Jenike cell with spheres (scene 7, ``JenikeConfig.quick()`` by default);
  τ(D), the lid's displacement and the porosity at D = 0.
- ``repose``: the funnel and heap with spheres (scene 6, ``ReposeConfig.quick()`` by default,
  ``peers_repose``); the heap angle and profile.
- ``silo``: the flat-bottom silo with spheres, periodic in y (scene 8, ``SiloConfig.quick()``
  by default, ``peers_silo``); the discharged mass and the steady flow rate.

``compare(case, ...)`` returns a :class:`PeerComparison`: the two codes' curves (numpy
arrays), the compared quantities with their tolerances (:class:`Metric`), and each code's wall
time and µs per particle-step (:class:`CodeTiming`); ``.table()``, ``.plot(path)`` and
``.save(dir)`` (``DIR/peers_CASE.json``, ``DIR/peers_CASE.png``). The command:
``dem-shapes bench peers --case impact|plate1|jenike|repose|silo [--out DIR]``.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import tempfile
import textwrap
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from .. import materials
from ..errors import DemShapesError, InvalidParameterError
from ..output import finish, subplots, write_json
from ..shapes import EDGE, study_shape

Case = Literal["impact", "plate1", "jenike", "repose", "silo", "ms_impact", "ms_packing"]
CASES: tuple[Case, ...] = (
    "impact",
    "plate1",
    "jenike",
    "repose",
    "silo",
    "ms_impact",
    "ms_packing",
)
LIGGGHTS = "LIGGGHTS"
PEER_OF: dict[Case, str] = {
    "impact": LIGGGHTS,
    "plate1": LIGGGHTS,
    "jenike": LIGGGHTS,
    "repose": LIGGGHTS,
    "silo": LIGGGHTS,
    "ms_impact": "Yade",
    "ms_packing": "Yade",
}
"""The peer code each case runs in: LIGGGHTS for the sphere scenes, Yade for the clumps
(``peers_yade``)."""
OURS = "dem_shapes"
DECKS_DIR = Path("benches") / "peers" / "liggghts"
"""Where the decks are, relative to the repository's root."""


class PeerRunError(DemShapesError, RuntimeError):
    """The peer code failed on a deck: its exit status and the end of its output."""


def run_one_core(cmd: list[str], workdir: Path) -> tuple[int, str, float]:
    """Run a peer's command in ``workdir`` as one process with one OpenMP thread: its exit
    status, its output (stdout then stderr) and the wall time (s)."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.perf_counter()
    p = subprocess.run(
        cmd, cwd=workdir, capture_output=True, text=True, errors="replace", env=env, check=False
    )
    return p.returncode, p.stdout + p.stderr, time.perf_counter() - t0


def peer_failed(what: str, code: str, status: int, log: str) -> PeerRunError:
    """The error for a failed peer run of ``what`` (a deck or script name), with the end of its
    output."""
    tail = "\n".join(log.strip().splitlines()[-15:])
    return PeerRunError(f"{what}: {code} exited with {status}:\n{tail}")


def find_liggghts(binary: str | None = None) -> str | None:
    """The LIGGGHTS executable: ``binary`` (a path or a name on PATH), else ``liggghts`` on
    PATH; None where there is none."""
    return shutil.which(binary or "liggghts")


def find_folder(given: str | Path | None, folder: Path, marker: str, what: str) -> Path:
    """A peer's input folder: ``given`` (which must hold ``marker``), else ``folder`` under the
    current directory or under the source tree this package was loaded from. ``what`` names
    the inputs in the errors (e.g. "LIGGGHTS deck")."""
    if given is not None:
        p = Path(given)
        if not (p / marker).is_file():
            raise InvalidParameterError(
                f"decks = {str(p)!r}: no {what} ({marker}) there", parameter="decks"
            )
        return p
    for root in (Path.cwd(), Path(__file__).resolve().parents[3]):
        if (root / folder / marker).is_file():
            return root / folder
    raise InvalidParameterError(
        f"decks = None: {folder} is neither under the current directory nor beside the "
        f"package's source; pass the folder of the {what}s",
        parameter="decks",
    )


def find_decks(decks: str | Path | None = None) -> Path:
    """The folder of the LIGGGHTS decks: ``decks``, else ``benches/peers/liggghts`` under the
    current directory or under the source tree this package was loaded from."""
    return find_folder(decks, DECKS_DIR, "in.impact", "LIGGGHTS deck")


@dataclass(frozen=True)
class CodeTiming:
    """One code's cost on a case: wall seconds of the whole run, seconds spent stepping
    (LIGGGHTS: the sum of its "Loop time"s), steps and particles (per step, summed as
    particle-steps)."""

    code: str
    wall_seconds: float
    loop_seconds: float
    steps: int
    particle_steps: int

    @property
    def us_per_particle_step(self) -> float:
        return 1e6 * self.loop_seconds / self.particle_steps if self.particle_steps else math.nan


@dataclass(frozen=True)
class Metric:
    """A compared quantity: each code's value, their difference (ours − theirs; for
    ``relative`` metrics over |theirs|) and the tolerance the difference must stay within
    (None: reported only). ``columns``: what ``ours`` and ``theirs`` hold where they are not
    the two codes' values (a code against a prediction, two predictions)."""

    name: str
    ours: float
    theirs: float
    tolerance: float | None  # None: reported, not judged
    unit: str = ""
    relative: bool = False
    columns: tuple[str, str] | None = None

    @property
    def difference(self) -> float:
        d = self.ours - self.theirs
        return d / abs(self.theirs) if self.relative else d

    @property
    def agrees(self) -> bool:
        return self.tolerance is None or bool(abs(self.difference) <= self.tolerance)


@dataclass(frozen=True)
class Curve:
    """One series of a code: ``x`` against ``y`` (names with their units)."""

    x: NDArray[np.float64]
    y: NDArray[np.float64]


@dataclass
class PeerComparison:
    """One case in both codes. ``curves[panel][code]``: the series drawn in each panel;
    ``metrics``: the compared quantities; ``timing`` by code; ``notes``: where the two set-ups
    cannot match."""

    case: str
    curves: dict[str, dict[str, Curve]]
    axes: dict[str, tuple[str, str]]
    metrics: list[Metric]
    timing: dict[str, CodeTiming]
    parameters: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    peer: str = LIGGGHTS
    title: str | None = None
    log_y: tuple[str, ...] = ()

    @property
    def agrees(self) -> bool:
        return all(m.agrees for m in self.metrics)

    def table(self) -> str:
        width = max([34] + [len(m.name) + len(m.unit) + 4 for m in self.metrics])
        lines = [
            f"{'quantity':<{width}}{OURS:>14}{self.peer:>14}{'difference':>13}{'tolerance':>11}"
        ]
        for m in self.metrics:
            fmt = ".3%" if m.relative else ".4g"
            lines.append(
                f"{m.name + (f' [{m.unit}]' if m.unit else ''):<{width}}{m.ours:>14.6g}"
                f"{m.theirs:>14.6g}{m.difference:>13{fmt}}"
                + (f"{m.tolerance:>11{fmt}}" if m.tolerance is not None else f"{'-':>11}")
                + ("" if m.agrees else "  DIFFERS")
                + (f"  ({m.columns[0]} | {m.columns[1]})" if m.columns else "")
            )
        cw = max([14] + [len(t.code) + 2 for t in self.timing.values()])
        lines.append(
            f"{'code':<{cw}}{'wall s':>10}{'loop s':>10}{'steps':>10}{'us/(particle step)':>20}"
        )
        for t in self.timing.values():
            lines.append(
                f"{t.code:<{cw}}{t.wall_seconds:>10.2f}{t.loop_seconds:>10.2f}{t.steps:>10d}"
                f"{t.us_per_particle_step:>20.3f}"
            )
        return "\n".join(lines)

    def plot(self, path: str | Path | None = None) -> Any:
        n = len(self.curves)
        fig_w = max(7.0, 5.2 * n)
        lines = sum(len(textwrap.wrap(x, int(16 * fig_w))) for x in self.notes) + len(self.metrics)
        # tall enough that the notes under the panels take at most 38 % of it
        fig_h = max(4.2, (0.1 + 0.14 * lines) / 0.38)
        fig, axes = subplots(1, n, figsize=(fig_w, fig_h), squeeze=False)
        styles: dict[str, dict[str, Any]] = {
            OURS: dict(lw=1.6, color="C0"),
            self.peer: dict(lw=1.0, ls="--", color="C3"),
        }
        for ax, (panel, series) in zip(axes[0], self.curves.items(), strict=True):
            for k, (code, c) in enumerate(series.items()):
                t = self.timing.get(code)
                cost = f", {t.us_per_particle_step:.3g} µs/particle-step" if t else ""
                style = styles.get(code, dict(lw=1.0, ls=":", color=f"C{k + 1}"))
                ax.plot(c.x, c.y, label=f"{code}{cost}", **style)
            xl, yl = self.axes[panel]
            ax.set_xlabel(xl)
            ax.set_ylabel(yl)
            if panel in self.log_y:
                ax.set_yscale("log")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        default = f"{self.case}, sphere variant: {OURS} and {LIGGGHTS}-PUBLIC, one core each"
        fig.suptitle(self.title or default)
        notes = [
            f"{m.name}"
            + (f" ({m.columns[0]} / {m.columns[1]})" if m.columns else "")
            + f": {m.ours:.6g} / {m.theirs:.6g} {m.unit}, difference "
            + (f"{m.difference:.3%}" if m.relative else f"{m.difference:.3g} {m.unit}")
            + (
                f" (tolerance {m.tolerance:.3g}{'' if m.relative else ' ' + m.unit})"
                if m.tolerance is not None
                else ""
            )
            for m in self.metrics
        ] + self.notes
        width = int(16 * fig.get_figwidth())
        wrapped = [ln for note in notes for ln in textwrap.wrap(note, width)]
        return finish(fig, path, dpi=100, notes=wrapped)

    def save(self, out_dir: str | Path, curves: bool = True) -> tuple[Path, Path]:
        """Write ``DIR/peers_CASE.json`` (metrics, timing, parameters and, with ``curves``,
        the series) and ``DIR/peers_CASE.png``."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        results = {
            "metrics": [
                {
                    "name": m.name,
                    "ours": m.ours,
                    "theirs": m.theirs,
                    "difference": m.difference,
                    "tolerance": m.tolerance,
                    "unit": m.unit,
                    "relative": m.relative,
                    "agrees": m.agrees,
                    "columns": list(m.columns) if m.columns else None,
                }
                for m in self.metrics
            ],
            "notes": self.notes,
            "peer": self.peer,
        }
        if curves:
            results["curves"] = {
                p: {c: {"x": v.x, "y": v.y} for c, v in s.items()} for p, s in self.curves.items()
            }
        timing = {
            c: {
                "wall_seconds": t.wall_seconds,
                "loop_seconds": t.loop_seconds,
                "steps": t.steps,
                "particle_steps": t.particle_steps,
                "us_per_particle_step": t.us_per_particle_step,
            }
            for c, t in self.timing.items()
        }
        j = write_json(
            out / f"peers_{self.case}.json", f"peers_{self.case}", results, self.parameters, timing
        )
        p = out / f"peers_{self.case}.png"
        self.plot(p)
        return j, p


# ---------------------------------------------------------------------------------------------
# Running LIGGGHTS

_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


@dataclass(frozen=True)
class LiggghtsRun:
    """What one LIGGGHTS run printed: its log, the wall seconds, and its timing."""

    log: str
    timing: CodeTiming


def run_liggghts(
    deck: Path, variables: dict[str, Any], workdir: Path, binary: str | None = None
) -> LiggghtsRun:
    """Run ``deck`` in ``workdir`` with ``-var NAME VALUE`` for each of ``variables``, one
    process (no MPI) and one thread; raise :class:`PeerRunError` if it fails."""
    exe = find_liggghts(binary)
    if exe is None:
        raise InvalidParameterError(
            f"binary = {binary or 'liggghts'!r}: no LIGGGHTS executable found (apt-get install "
            "liggghts)",
            parameter="binary",
        )
    cmd = [exe, "-in", str(deck.resolve()), "-log", "log.liggghts", "-echo", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, _fmt(v)]
    status, out, wall = run_one_core(cmd, workdir)
    if status != 0 or "ERROR" in out:
        raise peer_failed(deck.name, "LIGGGHTS", status, out)
    loops = [(float(a), int(b), int(c), int(d)) for a, b, c, d in _LOOP.findall(out)]
    timing = CodeTiming(
        code=LIGGGHTS,
        wall_seconds=wall,
        loop_seconds=sum(t for t, _, _, _ in loops),
        steps=sum(n for _, _, n, _ in loops),
        particle_steps=sum(n * m for _, _, n, m in loops),
    )
    return LiggghtsRun(log=out, timing=timing)


def _fmt(v: Any) -> str:
    return repr(float(v)) if isinstance(v, float) else str(v)


def read_columns(path: Path, ncols: int) -> NDArray[np.float64]:
    """The numeric rows of a file ``fix print`` wrote ("#" lines skipped), as (n, ncols)."""
    rows = [
        [float(x) for x in line.split()]
        for line in path.read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    a = np.array(rows, dtype=np.float64).reshape(-1, ncols)
    return a


def write_stl(path: Path, vertices: NDArray[np.float64], triangles: NDArray[np.int64]) -> Path:
    """An ASCII STL of a triangle mesh (the geometry the decks read)."""
    lines = ["solid wall"]
    for tri in triangles:
        a, b, c = vertices[tri]
        n = np.cross(b - a, c - a)
        n = n / (np.linalg.norm(n) or 1.0)
        lines.append(f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}")
        lines.append("    outer loop")
        for v in (a, b, c):
            lines.append(f"      vertex {v[0]:.12e} {v[1]:.12e} {v[2]:.12e}")
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid wall")
    path.write_text("\n".join(lines) + "\n")
    return path


def write_atoms(path: Path, positions: NDArray[np.float64]) -> Path:
    """A LIGGGHTS include file creating one type-1 atom at each of ``positions`` (n, 3), the
    engine's fill to the last bit."""
    path.write_text(
        "".join(
            f"create_atoms 1 single {x:.17g} {y:.17g} {z:.17g} units box\n" for x, y, z in positions
        )
    )
    return path


class TimingSum:
    """Each code's cost summed over several runs (the seeds of a case)."""

    def __init__(self, *codes: str) -> None:
        self._sum = {c: [0.0, 0.0, 0, 0] for c in codes}

    def add(self, code: str, wall: float, loop: float, steps: int, particle_steps: int) -> None:
        for k, v in enumerate((wall, loop, steps, particle_steps)):
            self._sum[code][k] += v

    def add_run(self, t: CodeTiming) -> None:
        self.add(t.code, t.wall_seconds, t.loop_seconds, t.steps, t.particle_steps)

    def timings(self) -> dict[str, CodeTiming]:
        return {
            c: CodeTiming(c, float(t[0]), float(t[1]), int(t[2]), int(t[3]))
            for c, t in self._sum.items()
        }


def _our_timing(wall: float, loop: float, steps: int, particles: int) -> CodeTiming:
    return CodeTiming(OURS, wall, loop, steps, steps * particles)


# ---------------------------------------------------------------------------------------------
# Impact (scene 1)


def impact_peer(
    decks: Path, workdir: Path, binary: str | None = None, speed: float = 0.01, gap: float = 1e-6
) -> PeerComparison:
    """Scene 1's sphere in both codes: v_z / |v_pre| through the contact and the rebound ratio
    (within 0.2 %)."""
    from ..scenes.impact import impact_case

    m = materials.TABLE1
    r = EDGE / 2
    t0 = time.perf_counter()
    ours = impact_case("sphere", speed=speed, dt=m.dt, gap=gap)
    wall = time.perf_counter() - t0
    steps = ours.steps + 200
    lg = run_liggghts(
        decks / "in.impact",
        {"r": r, "gap": gap, "speed": speed, "dt": m.dt, "steps": steps, "out": "impact.txt"},
        workdir,
        binary,
    )
    a = read_columns(workdir / "impact.txt", 3)
    t, z, vz = a[:, 0], a[:, 1], a[:, 2]
    touching = np.flatnonzero(z < r)
    if touching.size == 0:
        raise PeerRunError(f"impact: the LIGGGHTS sphere never reached the wall in {steps} steps")
    first, last = int(touching[0]), int(touching[-1])
    if last + 1 >= t.size:
        raise PeerRunError("impact: the LIGGGHTS contact had not ended at the run's end")
    # the same series as impact_case: from the first step in contact to the first step out
    t_rel = t[first : last + 2] - (t[first] - m.dt)
    v_rel = vz[first : last + 2] / speed
    return PeerComparison(
        case="impact",
        curves={
            "velocity": {
                OURS: Curve(ours.time_s * 1e3, ours.velocity_ratio),
                LIGGGHTS: Curve(t_rel * 1e3, v_rel),
            }
        },
        axes={"velocity": ("time since first contact [ms]", "v_z / |v_pre|")},
        metrics=[
            Metric("rebound ratio", ours.rebound_ratio, float(v_rel[-1]), 2e-3, relative=True),
            Metric(
                "contact duration",
                ours.contact_duration_s * 1e3,
                float(t_rel[-1] - m.dt) * 1e3,
                2 * m.dt * 1e3,
                "ms",
            ),
        ],
        timing={
            OURS: _our_timing(wall, ours.wall_seconds, ours.steps, 1),
            LIGGGHTS: lg.timing,
        },
        parameters={"speed": speed, "gap": gap, "dt": m.dt, "radius": r},
    )


# ---------------------------------------------------------------------------------------------
# Rotating plate I (scene 4)


def _angle(table: NDArray[np.float64], t: NDArray[np.float64]) -> NDArray[np.float64]:
    """The plate angle (rad) at times ``t`` of the piecewise-linear rate table (rows [t, ..., ω_y
    at column 5], the plate turning about −y), its last rate held."""
    ts = table[:, 0]
    om = -table[:, 5]
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (om[1:] + om[:-1]) * np.diff(ts))])
    out = np.empty_like(t)
    for k, tk in enumerate(t):
        i = int(np.clip(np.searchsorted(ts, tk, side="right") - 1, 0, len(ts) - 1))
        if i == len(ts) - 1:
            out[k] = cum[i] + om[i] * (tk - ts[i])
        else:
            w = om[i] + (om[i + 1] - om[i]) * (tk - ts[i]) / (ts[i + 1] - ts[i])
            out[k] = cum[i] + 0.5 * (om[i] + w) * (tk - ts[i])
    return out


def in_plate_frame(
    x: NDArray[np.float64], angle: NDArray[np.float64], axis_point: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Positions (n, 3) seen from a plate turned by ``angle`` (n,) about −y through
    ``axis_point``."""
    d = x - axis_point
    c, s = np.cos(angle), np.sin(angle)
    # the plate's rotation maps (dx, dz) to (c dx − s dz, s dx + c dz); undo it
    return np.stack([c * d[:, 0] + s * d[:, 2], d[:, 1], -s * d[:, 0] + c * d[:, 2]], axis=1)


def onset_angle(
    t: NDArray[np.float64],
    angle: NDArray[np.float64],
    x_plate: NDArray[np.float64],
    monitor_from: float,
    v_onset: float = 5e-4,
) -> float:
    """The scene's onset rule on a sampled series: the plate angle (°) at the first sample from
    ``monitor_from`` on where the speed relative to the plate, from the previous sample, exceeds
    ``v_onset``; NaN if it never does."""
    v = np.linalg.norm(np.diff(x_plate, axis=0), axis=1) / np.diff(t)
    ok = np.flatnonzero((v > v_onset) & (t[1:] >= monitor_from - 1e-12))
    return math.degrees(float(angle[1 + ok[0]])) if ok.size else math.nan


def plate1_peer(
    decks: Path,
    workdir: Path,
    binary: str | None = None,
    mu: float = 0.45,
    margin_deg: float | None = 3.0,
    past_deg: float = 1.0,
    settle_time: float = 0.05,
    every: int = 250,
) -> PeerComparison:
    """Scene 4's plate with a rotation-locked sphere in both codes: the critical angle (within
    0.2°). ``margin_deg``: the slow turn starts that far below arctan μ after the scene's fast
    approach (None: from a flat plate, as the study); both runs go on to ``past_deg`` above
    arctan μ."""
    from ..scenes.plates import L_DEFAULT, OMEGA, _plate_world, motion_table

    if not mu > 0:
        raise InvalidParameterError(f"mu = {mu}: must be > 0", parameter="mu")
    if every < 1:
        raise InvalidParameterError(f"every = {every}: must be >= 1", parameter="every")
    m = materials.TABLE1
    r = EDGE / 2
    length = L_DEFAULT
    start = 0.0 if margin_deg is None else math.atan(mu) - math.radians(margin_deg)
    table = motion_table(start, OMEGA)
    end_angle = math.atan(mu) + math.radians(past_deg)
    t_last = float(table[-1, 0])
    a_last = float(_angle(table, np.array([t_last]))[0])
    t_end = t_last + (end_angle - a_last) / OMEGA
    n_turn = int(math.ceil(t_end / m.dt / every)) * every
    n_settle = round(settle_time / m.dt)
    axis = np.array([-length, 0.0, 0.0])

    # ours: the scene's world (plates._plate_world), its rotation locked
    t0 = time.perf_counter()
    w, mp, mw = _plate_world(mu, m.friction_pp, "sphere")
    w.set_effects(rotation=False)
    sid = w.add_shape(study_shape("sphere"))
    w.add_particles(sid, mp, [[0.0, 0.0, r]])
    plate = w.add_plane((-length, 0.0, 0.0), (0.0, 0.0, 1.0), mw)
    loop = 0.0
    s0 = time.perf_counter()
    w.step(n_settle)
    loop += time.perf_counter() - s0
    w.set_wall_motion(plate, table=table, axis_point=list(axis))
    t_start = w.time
    ts, xs = [0.0], [w.positions[0].copy()]
    for _ in range(n_turn // every):
        s0 = time.perf_counter()
        w.step(every)
        loop += time.perf_counter() - s0
        ts.append(w.time - t_start)
        xs.append(w.positions[0].copy())
    wall = time.perf_counter() - t0
    t_o = np.array(ts)
    x_o = in_plate_frame(np.array(xs), _angle(table, t_o), axis)

    # theirs: the same plate as a two-triangle mesh
    plate_stl = write_stl(
        workdir / "plate.stl",
        np.array(
            [[-length, -0.01, 0.0], [0.01, -0.01, 0.0], [0.01, 0.01, 0.0], [-length, 0.01, 0.0]]
        ),
        np.array([[0, 1, 2], [0, 2, 3]]),
    )
    fast = float(-table[1, 5])
    thold = float(table[2, 0]) if len(table) == 4 else float(table[1, 0])
    lg = run_liggghts(
        decks / "in.plate1",
        {
            "r": r,
            "L": length,
            "mu": mu,
            "dt": m.dt,
            "tsettle": n_settle * m.dt,
            "ramp": float(table[1, 0]),
            "fast": fast,
            "thold": thold,
            "omega": OMEGA,
            "steps": n_turn,
            "every": every,
            "plate": plate_stl.name,
            "out": "plate1.txt",
        },
        workdir,
        binary,
    )
    a = read_columns(workdir / "plate1.txt", 4)
    t_l = a[:, 0]
    x_lp = in_plate_frame(a[:, 1:4], _angle(table, t_l), axis)
    monitor = t_last
    crit_o = onset_angle(t_o, _angle(table, t_o), x_o, monitor)
    crit_l = onset_angle(t_l, _angle(table, t_l), x_lp, monitor)
    sel_o, sel_l = t_o >= monitor, t_l >= monitor

    def slip(xp: NDArray[np.float64], sel: NDArray[np.bool_]) -> NDArray[np.float64]:
        return (xp[sel, 0] - xp[sel][0, 0]) * -1e3  # mm, down the slope (towards the axis)

    return PeerComparison(
        case="plate1",
        curves={
            "slip": {
                OURS: Curve(np.degrees(_angle(table, t_o[sel_o])), slip(x_o, sel_o)),
                LIGGGHTS: Curve(np.degrees(_angle(table, t_l[sel_l])), slip(x_lp, sel_l)),
            }
        },
        axes={"slip": ("plate angle [°]", "slip down the plate [mm]")},
        metrics=[Metric("critical angle", crit_o, crit_l, 0.2, "°")],
        timing={
            OURS: _our_timing(wall, loop, n_settle + n_turn, 1),
            LIGGGHTS: lg.timing,
        },
        parameters={
            "mu_pw": mu,
            "length": length,
            "omega": OMEGA,
            "start_angle_deg": math.degrees(start),
            "end_angle_deg": math.degrees(end_angle),
            "settle_time": n_settle * m.dt,
            "sample_every": every,
            "dt": m.dt,
            "arctan_mu_deg": math.degrees(math.atan(mu)),
        },
        notes=[
            f"sphere with rotation locked (a free one rolls at any angle); arctan μ = "
            f"{math.degrees(math.atan(mu)):.2f}°; onset: speed relative to the plate > 5e-4 m/s"
        ],
    )


# ---------------------------------------------------------------------------------------------
# Jenike direct shear (scene 7)


def cylinder_side(
    radius: float, z0: float, z1: float, k: int = 96
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The side of a vertical cylinder about the z axis from z0 to z1 as k flat facets whose
    mid-lines touch the circle ``radius`` (vertices on the circumscribed polygon)."""
    t = 2 * np.pi * (np.arange(k) + 0.5) / k
    rv = radius / np.cos(np.pi / k)
    ring = np.stack([rv * np.cos(t), rv * np.sin(t)], axis=1)
    v = np.concatenate(
        [np.column_stack([ring, np.full(k, z0)]), np.column_stack([ring, np.full(k, z1)])]
    )
    i = np.arange(k)
    j = (i + 1) % k
    tri = np.concatenate([np.stack([i, j, k + j], 1), np.stack([i, k + j, k + i], 1)])
    return v, tri.astype(np.int64)


def disc(radius: float, z: float, k: int = 96) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """A flat polygon about the z axis at height z (a fan about its centre) covering the
    circle ``radius``."""
    t = 2 * np.pi * (np.arange(k) + 0.5) / k
    rv = radius / np.cos(np.pi / k)
    v = np.concatenate(
        [[[0.0, 0.0, z]], np.stack([rv * np.cos(t), rv * np.sin(t), np.full(k, z)], axis=1)]
    )
    i = np.arange(k)
    tri = np.stack([np.zeros(k, dtype=np.int64), 1 + i, 1 + (i + 1) % k], axis=1)
    return v, tri.astype(np.int64)


@dataclass
class _JenikeSeed:
    """One seed's Jenike run in both codes (SI units)."""

    ours: Any  # scenes.jenike.JenikeCase
    wall: float
    particle_steps: int
    d_l: NDArray[np.float64]
    tau_l: NDArray[np.float64]
    lid_l: NDArray[np.float64]
    phi_l: float
    n_left: int
    timing: CodeTiming
    dt: float
    filled: int


def _jenike_seed(
    decks: Path, workdir: Path, binary: str | None, packing: str, cfg: Any
) -> _JenikeSeed:
    from ..scenes.jenike import annulus, build, jenike_case

    r = cfg.edge / 2
    # the fill both codes start from: the scene's own (build is deterministic in the seed)
    w0, _, shapes = build("sphere", cfg)
    pos = w0.positions.copy()
    dt = w0.dt
    del w0
    t0 = time.perf_counter()
    ours = jenike_case(("sphere", packing, cfg, False, None, False))
    wall = time.perf_counter() - t0

    r_cell = cfg.diameter / 2
    rb = shapes[0].bounding_radius
    top = float(pos[:, 2].max()) + rb
    mould = max(top, cfg.cell_top) - cfg.base_height + 2 * rb
    outer = r_cell + cfg.shear_displacement + 4 * rb
    side_v, side_t = cylinder_side(r_cell, 0.0, cfg.base_height)
    bot_v, bot_t = disc(r_cell, 0.0)
    h = outer + cfg.shear_displacement
    meshes: dict[str, tuple[NDArray[np.float64], NDArray[np.int64]]] = {
        "base": (np.concatenate([side_v, bot_v]), np.concatenate([side_t, bot_t + len(side_v)])),
        "ring": cylinder_side(r_cell, cfg.base_height, cfg.base_height + mould),
        "bflange": annulus(r_cell, outer, cfg.base_height),
        "rflange": annulus(r_cell, outer, cfg.base_height),
        "lid": (
            np.array([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]]),
            np.array([[0, 1, 2], [0, 2, 3]]),
        ),
    }
    workdir.mkdir(parents=True, exist_ok=True)
    for name, (v, tri) in meshes.items():
        write_stl(workdir / f"{name}.stl", v, tri)
    write_atoms(workdir / "atoms.in", pos)
    span = outer + 2 * cfg.shear_displacement
    kp = cfg.servo_kp * cfg.lid_force / cfg.servo_v_max  # the engine's law in LIGGGHTS's form
    lg = run_liggghts(
        decks / "in.jenike",
        {
            "r": r,
            "xlo": -span,
            "xhi": span + cfg.shear_displacement,
            "ylo": -span,
            "yhi": span,
            "zhi": cfg.base_height + mould + 4 * rb,
            "dt": dt,
            "skin": 0.3 * rb,
            "mufill": 0.0 if packing == "dense" else cfg.friction_pp,
            "mupp": cfg.friction_pp,
            "mupw": cfg.friction_pw,
            "tsettle": cfg.settle_time,
            "ztop": cfg.cell_top,
            "flid": cfg.lid_force,
            "vmax": cfg.servo_v_max,
            "kp": kp,
            "tcons": cfg.consolidation_time,
            "vring": cfg.ring_speed,
            "tshear": cfg.shear_displacement / cfg.ring_speed,
            "every": cfg.sample_every,
            "out": "jenike.txt",
        },
        workdir,
        binary,
    )
    cons = read_columns(workdir / "jenike.txt.cons", 3)
    a = read_columns(workdir / "jenike.txt", 4)
    lid0 = float(cons[-1, 1])
    n_left = _atoms_after_strike_off(lg.log)
    n_settle = round(cfg.settle_time / ours.dt_initial)
    return _JenikeSeed(
        ours=ours,
        wall=wall,
        particle_steps=n_settle * pos.shape[0] + (ours.steps - n_settle) * ours.particles,
        # the print's first line is `every` steps into the shear
        d_l=np.concatenate([[0.0], cfg.ring_speed * (a[:, 0] - a[0, 0] + cfg.sample_every * dt)]),
        tau_l=np.concatenate([[np.nan], -a[:, 1] / cfg.area]),
        lid_l=np.concatenate([[0.0], a[:, 2] - lid0]),
        phi_l=1.0 - n_left * 4.0 / 3.0 * math.pi * r**3 / (cfg.area * lid0),
        n_left=n_left,
        timing=lg.timing,
        dt=dt,
        filled=int(pos.shape[0]),
    )


def jenike_peer(
    decks: Path,
    workdir: Path,
    binary: str | None = None,
    packing: str = "dense",
    seeds: Sequence[int] = (1,),
    variant: str = "quick",
    window: tuple[float, float] | None = None,
    overrides: dict[str, Any] | None = None,
) -> PeerComparison:
    """Scene 7's sphere case in both codes, each seed from the same fill: τ(D), the lid's
    displacement and the porosity at D = 0, each code's curves the mean over ``seeds``.
    ``variant``: the JenikeConfig preset (quick, half, study); ``window``: the D range (m) τ is
    compared over (default: the second half of the stroke for the quick cell, 1 ... 6 mm
    otherwise); ``overrides``: JenikeConfig fields to change (``time_step="fixed"`` steps the
    engine at LIGGGHTS's fixed dt)."""
    from ..scenes.jenike import PACKINGS, JenikeConfig

    if packing not in PACKINGS:
        raise InvalidParameterError(f"packing = {packing!r}: must be one of {PACKINGS}")
    if not seeds:
        raise InvalidParameterError("seeds = (): give at least one seed", parameter="seeds")
    base = JenikeConfig.preset(variant).with_overrides(labels=("sphere",), **(overrides or {}))
    d_max = base.shear_displacement
    lo, hi = (
        window
        if window is not None
        else ((0.5 * d_max, d_max) if variant == "quick" else (1e-3, 6e-3))
    )
    if not 0 <= lo < hi <= d_max:
        raise InvalidParameterError(f"window = {(lo, hi)}: must lie within 0 ... {d_max} m")
    runs = []
    for sd in seeds:
        cfg = base.with_overrides(seed=int(sd))
        cfg.validate()
        runs.append(_jenike_seed(decks, workdir / f"seed{sd}", binary, packing, cfg))

    grid = np.linspace(0.0, d_max, 201)

    def mean_curve(xs: list[NDArray[np.float64]], ys: list[NDArray[np.float64]]) -> Any:
        return np.mean([np.interp(grid, x[1:], y[1:]) for x, y in zip(xs, ys, strict=True)], 0)

    tau_o = mean_curve([r.ours.displacement for r in runs], [r.ours.tau for r in runs])
    tau_l = mean_curve([r.d_l for r in runs], [r.tau_l for r in runs])
    lid_o = mean_curve([r.ours.displacement for r in runs], [r.ours.lid_displacement for r in runs])
    lid_l = mean_curve([r.d_l for r in runs], [r.lid_l for r in runs])
    sel = (grid >= lo) & (grid <= hi)
    dev = np.abs(tau_o[sel] / tau_l[sel] - 1.0)
    rng_mm = f"D {lo * 1e3:g}-{hi * 1e3:g} mm"
    ours_t = CodeTiming(
        OURS,
        sum(r.wall for r in runs),
        sum(r.ours.wall_seconds for r in runs),
        sum(r.ours.steps for r in runs),
        sum(r.particle_steps for r in runs),
    )
    theirs_t = CodeTiming(
        LIGGGHTS,
        sum(r.timing.wall_seconds for r in runs),
        sum(r.timing.loop_seconds for r in runs),
        sum(r.timing.steps for r in runs),
        sum(r.timing.particle_steps for r in runs),
    )
    n = len(runs)
    return PeerComparison(
        case="jenike",
        curves={
            "tau": {OURS: Curve(grid * 1e3, tau_o / 1e3), LIGGGHTS: Curve(grid * 1e3, tau_l / 1e3)},
            "lid": {OURS: Curve(grid * 1e3, lid_o * 1e3), LIGGGHTS: Curve(grid * 1e3, lid_l * 1e3)},
        },
        axes={
            "tau": ("shear displacement D [mm]", f"τ [kPa] (mean of {n} seeds)"),
            "lid": ("shear displacement D [mm]", "lid displacement [mm] (up: dilation)"),
        },
        metrics=[
            Metric(
                f"mean tau, {rng_mm}",
                float(np.mean(tau_o[sel])) / 1e3,
                float(np.mean(tau_l[sel])) / 1e3,
                0.03,
                "kPa",
                relative=True,
            ),
            Metric(
                "peak tau",
                float(np.mean([r.ours.tau_max for r in runs])) / 1e3,
                float(np.mean([np.nanmax(r.tau_l) for r in runs])) / 1e3,
                0.03,
                "kPa",
                relative=True,
            ),
            Metric(
                f"largest |tau/tau_L - 1|, {rng_mm}", float(dev.max()), 0.0, None, relative=False
            ),
            Metric(
                "lid displacement at the end",
                float(lid_o[-1]) * 1e3,
                float(lid_l[-1]) * 1e3,
                None,
                "mm",
            ),
            Metric(
                "porosity at D = 0",
                float(np.mean([r.ours.porosity_initial for r in runs])),
                float(np.mean([r.phi_l for r in runs])),
                None,
                relative=True,
            ),
            Metric(
                "particles in the sample",
                float(np.mean([r.ours.particles for r in runs])),
                float(np.mean([r.n_left for r in runs])),
                None,
                relative=True,
            ),
        ],
        timing={OURS: ours_t, LIGGGHTS: theirs_t},
        parameters={
            "variant": variant,
            "packing": packing,
            "seeds": [int(sd) for sd in seeds],
            "particles_filled": [r.filled for r in runs],
            "dt_ours_initial": [r.ours.dt_initial for r in runs],
            "dt_ours_final": [r.ours.dt for r in runs],
            "dt_ours_over_limit_max": [r.ours.limit_ratio_max for r in runs],
            "dt_liggghts": runs[0].dt,
            "liggghts_servo_kp": base.servo_kp * base.lid_force / base.servo_v_max,
            "window_m": [lo, hi],
            "overrides": dict(overrides or {}),
            "mean_tau_per_seed_pa": {
                OURS: [_mean_in(r.ours.displacement, r.ours.tau, lo, hi) for r in runs],
                LIGGGHTS: [_mean_in(r.d_l, r.tau_l, lo, hi) for r in runs],
            },
        },
        notes=[
            f"{variant} cell, {packing} packing, seeds {list(seeds)}, each from the same fill in "
            "both codes; cylinders faceted (96) in LIGGGHTS, analytic here; the lid's servo the "
            "same proportional law; LIGGGHTS's lid stays at x = 0 (a servo mesh cannot also "
            "move), ours rides with the ring; LIGGGHTS at a fixed dt, ours adaptive"
        ],
    )


def _mean_in(d: NDArray[np.float64], tau: NDArray[np.float64], lo: float, hi: float) -> float:
    sel = (d >= lo) & (d <= hi)
    return float(np.mean(tau[sel]))


def _atoms_after_strike_off(log: str) -> int:
    """The particle count of LIGGGHTS's second run (the consolidation, after the strike-off)."""
    counts = [int(x[3]) for x in _LOOP.findall(log)]
    if len(counts) < 3:
        raise PeerRunError("jenike: LIGGGHTS's log lacks the consolidation run")
    return counts[2]


# ---------------------------------------------------------------------------------------------


def compare(
    case: Case,
    *,
    decks: str | Path | None = None,
    binary: str | None = None,
    workdir: str | Path | None = None,
    **options: Any,
) -> PeerComparison:
    """Run ``case`` in both codes and compare them. ``decks``: the peer's input folder (the
    LIGGGHTS decks, :func:`find_decks`; the Yade scripts, ``peers_yade.find_scripts``);
    ``binary``: the peer's executable (``liggghts``, ``yade``); ``workdir``: where the peer runs
    and its files go (default: a temporary folder, removed after); ``options``: the case
    function's keywords (``plate1_peer``'s ``mu``, ``ms_packing_peer``'s ``label``, ...). The
    peer is the case's (``PEER_OF``)."""
    from . import peers_repose, peers_silo, peers_yade

    runners: dict[str, Callable[..., PeerComparison]] = {
        "impact": impact_peer,
        "plate1": plate1_peer,
        "jenike": jenike_peer,
        "repose": peers_repose.repose_peer,
        "silo": peers_silo.silo_peer,
        "ms_impact": peers_yade.ms_impact_peer,
        "ms_packing": peers_yade.ms_packing_peer,
    }
    if case not in runners:
        raise InvalidParameterError(f"case = {case!r}: must be one of {list(CASES)}", "case")
    # one core each: the peer runs as one process (Yade with one thread); the engine's pool
    # takes RAYON_NUM_THREADS when it starts (the command line sets it to 1 before any step)
    if PEER_OF[case] == LIGGGHTS:
        d = find_decks(decks)
        if find_liggghts(binary) is None:
            raise InvalidParameterError(
                f"binary = {binary or 'liggghts'!r}: no LIGGGHTS executable found",
                parameter="binary",
            )
    else:
        d = peers_yade.find_scripts(decks)
        if peers_yade.find_yade(binary) is None:
            raise InvalidParameterError(
                f"binary = {binary or 'yade'!r}: no Yade executable found", parameter="binary"
            )
    if workdir is not None:
        wd = Path(workdir)
        wd.mkdir(parents=True, exist_ok=True)
        return runners[case](d, wd, binary, **options)
    with tempfile.TemporaryDirectory(prefix="dem-shapes-peers-") as tmp:
        return runners[case](d, Path(tmp), binary, **options)


def compare_all(
    cases: Sequence[Case] = ("impact", "plate1"), **kwargs: Any
) -> list[PeerComparison]:
    """``compare`` for each of ``cases``."""
    return [compare(c, **kwargs) for c in cases]
