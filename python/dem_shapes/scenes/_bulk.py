"""Shared pieces of the bulk scenes (6–8): overlap-free filling, removal, checkpoints.

Filling: regions are filled on the Python side with a *jittered lattice*: a simple cubic lattice
of spacing s = 2 r_b (1 + margin) (r_b the bounding radius) clipped to the region, each centre
displaced uniformly by up to ±(s − 2 r_b)/2 per axis and each particle given a uniformly random
orientation (normalised Gaussian quaternion), all from one seeded ``numpy.random.Generator``. Two
centres are then at least 2 r_b apart: overlap-free by construction, whatever the orientations.
It packs the bounding spheres at ~45 % (margin 0.05), where random sequential insertion
(``World.insert_random``) jams near 38 % (the jamming limit of random sequential addition),
so the lattice needs the shorter fill columns.

Removal: particles leave through the engine's removal (``World.remove_in_region`` for a strike-off,
``World.add_removal_rule`` for an outlet), which logs the time and mass of each event;
``World.ids`` keeps each particle's identity across removals.

Checkpoints: every k steps a scene saves the engine checkpoint (``World.save_checkpoint``: the
whole state, contact history included) and its own records (stages done, measurements so far)
beside it (``save_state``); resuming rebuilds the scene's world and loads the engine state into
it (``restore_world``), so a resumed run continues bit-identically. Structural changes a scene
makes between stages (a wall added, particles removed) are in the engine checkpoint: on a resume
the scene skips them for the stages already done.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, get_args

import numpy as np
from numpy.typing import NDArray

from ..errors import CheckpointError, InvalidParameterError
from ..quaternions import random as random_quaternions
from ..world import TimeStepPolicy, World

F64 = NDArray[np.float64]

DT = 1e-5
"""The bulk scenes' time step (s), with their adaptive policy the largest one: the engine starts
at min(dt, 0.9 x 20 % of the Rayleigh time) (1.25e-5 s for the study's 1 mm particles, so dt
here) and lowers it where the contacts' stability limit falls (``World`` time_step)."""


def check_time_step(dt: float, time_step: str) -> None:
    """A bulk scene config's step: ``dt`` > 0 (with the adaptive policy the largest step) and
    ``time_step`` one of the ``World`` policies (``InvalidParameterError`` naming the field)."""
    if not dt > 0:
        raise InvalidParameterError(
            f"dt = {dt}: must be > 0 (the time step; with time_step = 'adaptive' the largest)",
            parameter="dt",
        )
    if time_step not in get_args(TimeStepPolicy):
        raise InvalidParameterError(
            f"time_step = {time_step!r}: must be one of {get_args(TimeStepPolicy)}",
            parameter="time_step",
        )


def lattice_fill(
    lo: tuple[float, float, float],
    hi: tuple[float, float, float],
    bounding_radius: float,
    rng: np.random.Generator,
    margin: float = 0.05,
    inside: Callable[[F64], NDArray[np.bool_]] | None = None,
    n_max: int | None = None,
) -> F64:
    """Centres of a jittered lattice in the box [lo, hi] whose particles (bounding radius r_b)
    lie entirely in the box, optionally only where ``inside(centres)`` holds; filled bottom (z)
    up, at most ``n_max``. Any two centres are >= 2 r_b apart."""
    if bounding_radius <= 0:
        raise InvalidParameterError(f"bounding_radius = {bounding_radius}: must be > 0")
    if margin <= 0:
        raise InvalidParameterError(f"margin = {margin}: must be > 0")
    rb = float(bounding_radius)
    s = 2 * rb * (1 + margin)
    jit = 0.5 * (s - 2 * rb)
    lo_a = np.asarray(lo, dtype=float) + rb + jit
    hi_a = np.asarray(hi, dtype=float) - rb - jit
    counts = np.floor((hi_a - lo_a) / s + 1e-9).astype(int) + 1
    if np.any(hi_a < lo_a):
        raise InvalidParameterError(
            f"region {tuple(lo)}..{tuple(hi)} is narrower than one particle (2 r_b = {2 * rb:g})",
            parameter="hi",
        )
    axes = [lo_a[k] + s * np.arange(counts[k]) for k in range(3)]
    zz, yy, xx = np.meshgrid(axes[2], axes[1], axes[0], indexing="ij")
    pos = np.stack([xx.ravel(), yy.ravel(), zz.ravel()], axis=1)
    if inside is not None:
        pos = pos[inside(pos)]
    if n_max is not None:
        pos = pos[:n_max]
    pos = pos + rng.uniform(-jit, jit, size=pos.shape)
    return np.ascontiguousarray(pos)


def fill_world(
    w: World,
    shape_id: int,
    material: int,
    centres: F64,
    rng: np.random.Generator,
) -> NDArray[np.int64]:
    """Add particles at ``centres`` with random orientations, at rest."""
    return w.add_particles(
        shape_id, material, centres, quaternions=random_quaternions(rng, centres.shape[0])
    )


def _records_file(path: Path) -> Path:
    """The scene's records of the checkpoint ``path`` (no suffix): ``path.npz``."""
    return path.parent / f"{path.name}.npz"


def save_state(path: Path, w: World, **extra: Any) -> Path:
    """Write the engine checkpoint of ``w`` and the scene's ``extra`` arrays (its records) for
    the checkpoint ``path`` (no suffix): the engine state to ``path.<steps>.ckpt``, the records
    (naming that file) to ``path.npz``. Crash-safe: the records are renamed into place only after
    the engine file is complete, and older engine files are deleted only after that, so the pair
    on disk is always a matching one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    engine = path.parent / f"{path.name}.{w.steps}.ckpt"
    tmp = path.parent / f"{path.name}.tmp.npz"
    arrays: dict[str, Any] = {
        "engine_file": np.array(engine.name),
        "world_steps": np.array(w.steps),
    }
    arrays.update({k: np.asarray(v) for k, v in extra.items()})
    np.savez(tmp, allow_pickle=False, **arrays)
    w.save_checkpoint(engine)
    final = _records_file(path)
    tmp.replace(final)
    for old in path.parent.glob(f"{path.name}.*.ckpt"):
        if old.name != engine.name:
            old.unlink(missing_ok=True)
    return final


def load_state(path: Path) -> dict[str, Any]:
    """The records saved by :func:`save_state` for the checkpoint ``path`` (no suffix)."""
    with np.load(_records_file(path), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def slug(label: str) -> str:
    """A shape label as a file-name part: "SQ(N4)" → "SQ_N4"."""
    return "".join(c if c.isalnum() else "_" for c in label).strip("_")


def checkpoint(
    ckpt_dir: str | None, stem: str, resume: bool
) -> tuple[Path | None, dict[str, Any] | None]:
    """The case's checkpoint path ``ckpt_dir/stem`` (None without a directory) and, when
    resuming from an existing one, its saved records (restore the world with
    :func:`restore_world`)."""
    path = Path(ckpt_dir) / stem if ckpt_dir else None
    if not (resume and path is not None and _records_file(path).exists()):
        return path, None
    return path, load_state(path)


def restore_world(w: World, path: Path, state: dict[str, Any]) -> None:
    """Load the engine checkpoint the records ``state`` name into ``w`` (the scene's rebuilt
    world): particles, contact history, walls with their motion and servo state, removal log.
    Records of another layout (without the engine file's name) are refused."""
    if "engine_file" not in state:
        raise CheckpointError(
            f"{_records_file(path)}: not a checkpoint of this layout (no engine file named); "
            "start the case again without resume"
        )
    engine = path.parent / str(state["engine_file"])
    if not engine.exists():
        raise CheckpointError(
            f"{engine}: the engine checkpoint named by {_records_file(path)} is missing"
        )
    w.load_checkpoint(engine)
    if w.steps != int(state["world_steps"]):
        raise CheckpointError(
            f"{engine}: holds step {w.steps}, the records {_records_file(path)} "
            f"step {int(state['world_steps'])}"
        )


def residual_speeds(w: World, ids: NDArray[np.int64] | None = None) -> tuple[float, float]:
    """Mean translational (m/s) and angular (rad/s) speed of the particles ``ids``."""
    v = w.velocities
    om = w.angular_velocities
    if ids is not None:
        v, om = v[ids], om[ids]
    return float(np.linalg.norm(v, axis=1).mean()), float(np.linalg.norm(om, axis=1).mean())


def particle_volumes(w: World, shapes: list[Any]) -> F64:
    """Solid volume of each particle from its shape (``shapes`` indexed by shape id)."""
    vol = np.array([s.volume for s in shapes])
    return vol[w.shape_ids.astype(np.int64)]


def solid_density(w: World, shapes: list[Any]) -> float:
    """The particles' solid density, mass / volume (one material per bulk scene; MS(8) in the
    silo has the study's raised density): the density the coarse-grained fields divide by."""
    if not w.n_particles:
        return 1.0
    return float(w.masses[0] / particle_volumes(w, shapes)[0])


class StageRunner:
    """Runs a scene's stages (named step counts, ``run``, or simulated durations, ``run_for``)
    in chunks with a progress bar, calling ``on_chunk`` after each chunk, and saving a
    checkpoint every ``every`` steps (and at the end of each stage) to ``path`` with the arrays
    ``extra()`` returns. Built from a checkpoint (``state``), it skips the steps already done;
    the scene restores its records from ``state``. ``wall_seconds`` counts the wall-clock time
    of this run and of every earlier one it resumes.

    The time step is the world's policy (``World.time_step``; the bulk scenes run "adaptive":
    the engine lowers dt where the stability limit of the packing falls, at every multiple of
    1000 world steps, so a resumed run lowers it at the same steps). A ``run_for`` stage keeps
    its simulated duration (it takes more steps when dt falls), a ``run`` stage its step count.
    The runner reports and checkpoints the record of the world's checks
    (``World.time_step_record``) merged with the one a resumed run saved: ``dt_changes``
    (time, new dt) of every lowering, and ``limit_ratio_max``, the largest dt / limit of every
    check (before any lowering; NaN if none ran). Below 1 at every check, no mode of the packing
    grew when checked; an adaptive run shows how far above the limit it got between two checks.
    It covers the checks from world step ``limit_ratio_since`` on: 0 for a run from the start."""

    def __init__(
        self,
        w: World,
        path: Path | None = None,
        every: int = 0,
        progress: bool | str = False,
        extra: Callable[[], dict[str, Any]] | None = None,
        state: dict[str, Any] | None = None,
    ) -> None:
        import time

        self._clock = time.perf_counter
        self.w = w
        self.path = path
        self.every = every
        self.progress = progress
        self.extra = extra or dict
        self.done: dict[str, int] = {}
        self.time_done: dict[str, float] = {}  # simulated seconds of the run_for stages
        # The record a resumed run saved (the world's own starts afresh at the loaded step).
        self._saved_changes: list[tuple[float, float]] = []
        self._saved_ratio_max = float("nan")
        self.limit_ratio_since = 0
        self._prior_seconds = 0.0
        self.steps_run = 0
        if state is not None:
            keys = ("stage_names", "stage_done", "stage_time", "dt_changes", "limit_ratio_max")
            missing = [k for k in (*keys, "limit_ratio_since", "wall_seconds") if k not in state]
            if missing:
                raise CheckpointError(
                    f"{path}: the checkpoint records lack {missing} (another layout); start the "
                    "case again without resume"
                )
            names = [str(s) for s in state["stage_names"]]
            counts = [int(c) for c in state["stage_done"]]
            self.done = dict(zip(names, counts, strict=True))
            times = [float(t) for t in state["stage_time"]]
            self.time_done = {k: t for k, t in zip(names, times, strict=True) if t >= 0}
            self._saved_changes = [(float(a), float(b)) for a, b in state["dt_changes"]]
            self._saved_ratio_max = float(state["limit_ratio_max"])
            self.limit_ratio_since = int(state["limit_ratio_since"])
            self._prior_seconds = float(state["wall_seconds"])
        self._t0 = self._clock()
        self._since_save = 0

    @property
    def dt_changes(self) -> list[tuple[float, float]]:
        """(time, new dt) of every lowering of dt, in this run and the ones it resumes."""
        rec = self.w.time_step_record()["changes"]
        return self._saved_changes + [(float(a), float(b)) for a, b in rec]

    @property
    def limit_ratio_max(self) -> float:
        """The largest dt / stability limit of the checks from ``limit_ratio_since`` on."""
        return float(np.fmax(self._saved_ratio_max, self.w.time_step_record()["ratio_max"]))

    @property
    def wall_seconds(self) -> float:
        return self._prior_seconds + self._clock() - self._t0

    def seconds(self, stage: str) -> float:
        """Simulated seconds ``stage`` ran (a ``run`` stage: its steps at the current dt)."""
        if stage in self.time_done:
            return self.time_done[stage]
        return self.done.get(f"{stage}:ran", self.done.get(stage, 0)) * self.w.dt

    def finished(self, stage: str, n: int) -> bool:
        return self.done.get(stage, 0) >= n

    def save(self) -> None:
        if self.path is None:
            return
        save_state(
            self.path,
            self.w,
            stage_names=np.array(list(self.done), dtype=str),
            stage_done=np.array(list(self.done.values()), dtype=np.int64),
            stage_time=np.array([self.time_done.get(k, -1.0) for k in self.done]),
            dt_changes=np.array(self.dt_changes, dtype=np.float64).reshape(-1, 2),
            limit_ratio_max=np.array(self.limit_ratio_max),
            limit_ratio_since=np.array(self.limit_ratio_since),
            wall_seconds=self.wall_seconds,
            **self.extra(),
        )
        self._since_save = 0

    def run(
        self,
        stage: str,
        n: int,
        chunk: int = 1000,
        on_chunk: Callable[[], None] | None = None,
        until: Callable[[], bool] | None = None,
    ) -> int:
        """Run ``stage`` to ``n`` steps, or, with ``until``, until it returns True after a
        chunk (the stage then counts as finished: a resume skips it). Returns the steps the
        stage ran, in this run and the ones it resumes."""
        if f"{stage}:ran" in self.done:  # stopped on its condition earlier: finished
            return self.done[f"{stage}:ran"]
        start = self.done.get(stage, 0)
        if start >= n:
            return start
        bar = self._bar(stage, n, start)
        k = start
        try:
            while k < n:
                m = min(chunk, n - k)
                self.w.step(m)
                k += m
                self._ran(stage, m, k, on_chunk)
                self._tick(bar, m)
                if until is not None and until():
                    self.done[f"{stage}:ran"] = k
                    self.done[stage] = n
                    break
        finally:
            if bar is not None:
                bar.close()
        self.save()
        return self.done.get(f"{stage}:ran", k)

    def _bar(self, stage: str, total: int, initial: int) -> Any:
        """The stage's progress bar (None without ``progress``)."""
        if not self.progress:
            return None
        from tqdm.auto import tqdm

        prefix = self.progress if isinstance(self.progress, str) else ""
        return tqdm(total=total, initial=initial, desc=f"{prefix} {stage}".strip(), unit="step")

    def _ran(self, stage: str, m: int, k: int, on_chunk: Callable[[], None] | None) -> None:
        """Book a chunk of ``m`` steps that brought ``stage`` to ``k`` and call ``on_chunk``."""
        self.steps_run += m
        self._since_save += m
        self.done[stage] = k
        if on_chunk is not None:
            on_chunk()

    def _tick(self, bar: Any, m: int, total: int | None = None) -> None:
        """After a chunk of ``m`` steps: the bar forward (its total reset where given) and the
        periodic checkpoint."""
        if bar is not None:
            if total is not None:
                bar.total = total
            bar.update(m)
        if self.every > 0 and self._since_save >= self.every:
            self.save()

    def run_for(
        self,
        stage: str,
        duration: float,
        chunk: int = 1000,
        on_chunk: Callable[[], None] | None = None,
        until: Callable[[], bool] | None = None,
    ) -> int:
        """Run ``stage`` for ``duration`` simulated seconds in chunks of ``chunk`` steps (the
        last one shortened; a chunk's time is the world's, whose policy may lower dt in it); with
        ``until``, stop early where it returns True after a chunk (as in ``run``: the stage
        then counts as finished). Returns the steps the stage ran, in this run and the ones it
        resumes."""
        if f"{stage}:ran" in self.done:  # stopped on its condition earlier: finished
            return self.done[f"{stage}:ran"]
        w = self.w
        k = self.done.get(stage, 0)
        t = self.time_done.get(stage, k * w.dt)
        if duration - t <= 0.5 * w.dt:
            return k
        bar = self._bar(stage, k + round((duration - t) / w.dt), k)
        try:
            while duration - t > 0.5 * w.dt:
                m = max(1, min(chunk, round((duration - t) / w.dt)))
                before = w.time
                w.step(m)
                t += w.time - before
                k += m
                self.time_done[stage] = t
                self._ran(stage, m, k, on_chunk)
                self._tick(bar, m, k + max(0, round((duration - t) / w.dt)))
                if until is not None and until():
                    self.done[f"{stage}:ran"] = k  # time_done keeps the time it ran
                    break
        finally:
            if bar is not None:
                bar.close()
        self.save()
        return k
