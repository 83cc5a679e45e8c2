"""The Python face of the engine's World: bulk numpy in and out, progress for long runs."""

from __future__ import annotations

import re
import warnings
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import MultiSphere, Sphere, Superquadric
from .errors import InvalidParameterError, OverlapWarning, TimeStepWarning

TimeStepPolicy = Literal["fixed", "warn", "refuse", "adaptive"]
"""The time-step policies (``World.time_step``; see ``World``)."""

Tangential = Literal["history", "no_history", "none", "history_liggghts"]
RollingModel = Literal["none", "cdt", "epsd", "cdt_liggghts"]


def _rows(name: str, a: ArrayLike, n: int | None, width: int = 3) -> NDArray[np.float64]:
    """``a`` as a contiguous (n, width) float array; a wrong shape or a non-finite entry raises
    ``InvalidParameterError`` saying which row."""
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InvalidParameterError(f"{name}: not an array of numbers ({e})", name) from None
    if arr.ndim == 1 and arr.shape[0] == width:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != width or (n is not None and arr.shape[0] != n):
        want = f"({n if n is not None else 'n'}, {width})"
        raise InvalidParameterError(f"{name} has shape {arr.shape}: must have shape {want}")
    bad = np.flatnonzero(~np.isfinite(arr).all(axis=1))
    if bad.size:
        k = int(bad[0])
        more = f" (and {bad.size - 1} more rows)" if bad.size > 1 else ""
        raise InvalidParameterError(
            f"{name}[{k}] = {arr[k].tolist()}: every entry must be finite, row {k} of "
            f"{arr.shape[0]} is not{more}",
            name,
        )
    return np.ascontiguousarray(arr)


_RANGE = re.compile(r"must be an existing (\w+) id in \[0, (\d+)\)")


def _clearer_id_error(e: InvalidParameterError, value: int) -> InvalidParameterError:
    """The engine's "shape = 3 is out of range: must be an existing shape id in [0, 0)" said
    plainly: how many there are, and how to add one."""
    m = _RANGE.search(str(e))
    if m is None or e.parameter is None:
        return e
    kind, count = m.group(1), int(m.group(2))
    how = {"shape": "add_shape", "material": "add_material"}.get(kind, f"add_{kind}")
    have = (
        f"this world has no {kind} yet"
        if count == 0
        else f"this world has {count} {kind}{'s' if count > 1 else ''} (ids 0 to {count - 1})"
    )
    return InvalidParameterError(
        f"{e.parameter} = {value}: no such {kind} id; {have}: World.{how} adds one and "
        "returns its id",
        e.parameter,
    )


def _opt_rows(name: str, a: ArrayLike | None, n: int, width: int = 3) -> NDArray[np.float64] | None:
    return None if a is None else _rows(name, a, n, width)


def _ids(ids: ArrayLike) -> NDArray[np.int64]:
    return np.ascontiguousarray(np.atleast_1d(np.asarray(ids, dtype=np.int64)))


def _overlap_message(found: dict[str, NDArray[Any]], first: int, fraction: float) -> str | None:
    """What ``candidate_overlaps`` found, for ``add_particles``' warning or refusal: how many
    overlaps, the deepest and the fix (None when there are none). An added particle is named
    by its row of ``positions``, one already there by its index."""
    i, j, wall, ratio = found["i"], found["j"], found["wall"], found["ratio"]
    if i.size == 0:
        return None

    def name(k: int) -> str:
        return f"positions[{k - first}]" if k >= first else f"particle {k}"

    n_walls = int(np.count_nonzero(wall >= 0))
    n_pairs = int(i.size) - n_walls
    counts = " and ".join(
        f"{c} {what}{'s' if c > 1 else ''}"
        for c, what in ((n_pairs, "pair"), (n_walls, "particle-wall contact"))
        if c
    )
    w = int(np.argmax(ratio))
    other = f"wall {int(wall[w])}" if wall[w] >= 0 else name(int(j[w]))
    return (
        f"positions: {counts} overlap by more than {fraction:.0%} of the smaller equivalent "
        f"radius; the deepest, {name(int(i[w]))} and {other}, by {float(ratio[w]):.1%} of it "
        f"({float(found['overlap'][w]):.3e} m). At the first step such an overlap throws the "
        "particles apart: place them apart (centres at least a bounding diameter apart, as a "
        "lattice of that pitch or World.insert_random places them) and clear of the walls"
    )


class World(_core.World):
    """A DEM world. Units are SI. Quaternions are [w, x, y, z].

    >>> w = World(dt=2e-6, gravity=(0, 0, -9.81))

    Time step: one policy, the engine's (``time_step``): "warn" (the default) compares dt,
    before a run where dt or the particle count changed, with 20 % of the smallest Rayleigh time
    of the particles (LIGGGHTS' rule), and every 1000 world steps with the stability limit of
    the contacts as they are (``dt_limit``: it sees damping and how many contacts act in
    parallel), and gives a ``TimeStepWarning`` for each finding; "refuse" refuses the step
    instead (``InvalidParameterError``, parameter ``dt``); "adaptive" takes ``dt`` as the largest
    step, starts at 0.9 × 20 % of the Rayleigh time at most and lowers dt to 0.7 × the limit
    whenever a check finds it above 0.9 × it (never raising it); "fixed" checks nothing.
    ``time_step_record()`` holds the checks' record: the largest dt / limit, the lowerings.
    """

    def __init__(
        self,
        dt: float,
        gravity: Sequence[float] = (0.0, 0.0, 0.0),
        time_step: TimeStepPolicy = "warn",
    ) -> None:
        """A world stepping by ``dt`` (s) under ``gravity`` (m/s², default none), its dt held
        to the stability bounds by the ``time_step`` policy (see the class docs); the engine's
        constructor checks all three (``InvalidParameterError`` naming them)."""
        # The engine's __new__ has built the world from the same arguments.

    def check_time_step(self) -> float | None:
        """20 % of the smallest Rayleigh time if dt is above it (the suggested dt), else None."""
        limit = self.suggested_dt()
        return limit if self.dt > limit else None

    def step(self, n: int) -> None:  # type: ignore[override]
        """Advance ``n`` steps (GIL released), then give a ``TimeStepWarning`` for each finding
        of the time-step checks (``time_step``)."""
        try:
            super().step(n)
        finally:
            for msg in self.take_time_step_notices():
                warnings.warn(msg, TimeStepWarning, stacklevel=2)

    @property
    def last_limit_check(self) -> tuple[int, float, float] | None:
        """(world step, dt, limit) of the last stability-limit check, or None."""
        c = self.time_step_record()["last_check"]
        return None if c is None else (int(c[0]), float(c[1]), float(c[2]))

    OVERLAP_FRACTION = 0.05
    """``add_particles`` warns of (or refuses) an added particle whose overlap with another or
    with a wall exceeds this fraction of the smaller equivalent radius."""

    def add_particles(  # type: ignore[override]
        self,
        shape: int,
        material: int,
        positions: ArrayLike,
        quaternions: ArrayLike | None = None,
        velocities: ArrayLike | None = None,
        angular_velocities: ArrayLike | None = None,
    ) -> NDArray[np.int64]:
        """Add particles of shape id ``shape`` (``add_shape``) and material id ``material``
        (``add_material``) at ``positions`` (n, 3), optionally with ``quaternions`` (n, 4)
        [w, x, y, z], ``velocities`` and ``angular_velocities`` (n, 3). Returns their
        indices.

        Initial overlaps: the new particles are checked, as the contact detector sees them,
        against each other, the particles already there and the active walls
        (``candidate_overlaps``). An overlap above ``OVERLAP_FRACTION`` (5 %) of the smaller
        equivalent radius gives an ``OverlapWarning`` naming how many there are, the deepest
        and the fix; a world that refuses unstable time steps (``time_step == "refuse"``)
        refuses them instead (``InvalidParameterError``, parameter ``positions``) and adds
        nothing. Why 5 %: the contacts of the study's packings at rest
        under gravity overlap by about 1e-3 of the radius, so touching placements and settled
        states pass; a particle placed deeper stores an elastic energy that throws the pair
        apart at the first step (90 % overlapped spheres at 10 m/s, coincident cubes at 9 m/s,
        an MS(27) pair at 3 km/s). The check runs before anything is added, on the candidate
        poses, so a refused call leaves the world exactly as it was (its particle ids too)
        and no removal has to undo it."""
        pos = _rows("positions", positions, None)
        n = pos.shape[0]
        quats = _opt_rows("quaternions", quaternions, n, 4)
        vel = _opt_rows("velocities", velocities, n)
        omega = _opt_rows("angular_velocities", angular_velocities, n)
        first = self.n_particles
        try:
            found = self.candidate_overlaps(shape, material, pos, quats, self.OVERLAP_FRACTION)
            msg = _overlap_message(found, first, self.OVERLAP_FRACTION)
            if msg is not None and self.time_step == "refuse":
                raise InvalidParameterError(
                    f"{msg}; refused (this world refuses unstable starts): nothing was added",
                    "positions",
                )
            ids = super().add_particles(shape, material, pos, quats, vel, omega)
        except InvalidParameterError as e:
            value = {"shape": shape, "material": material}.get(e.parameter or "")
            if value is None:
                raise
            raise _clearer_id_error(e, value) from None
        if msg is not None:
            warnings.warn(msg, OverlapWarning, stacklevel=2)
        return ids

    def add_shape(self, shape: Sphere | Superquadric | MultiSphere) -> int:  # type: ignore[override]
        """Register ``shape`` for particles to use; returns its shape id (0, 1, … in the order
        added), the ``shape`` argument of ``add_particles``."""
        return super().add_shape(shape)

    def kinetic_energy(self) -> float:
        """Total kinetic energy of the particles, translational + rotational (J)."""
        return super().kinetic_energy()

    def clear_periodic(self, axis: int) -> None:
        """Make ``axis`` (0, 1, 2) non-periodic again (undo ``set_periodic``)."""
        super().clear_periodic(axis)

    def remove_wall_servo(self, id: int) -> None:
        """Stop the servo of wall ``id`` (``set_wall_servo``): the wall no longer moves to hold
        a load."""
        super().remove_wall_servo(id)

    def set_locks(  # type: ignore[override]
        self,
        ids: ArrayLike,
        translation: Sequence[bool] = (False, False, False),
        rotation: bool = False,
    ) -> None:
        super().set_locks(_ids(ids), list(translation), rotation)

    def set_positions(self, ids: ArrayLike, values: ArrayLike) -> None:  # type: ignore[override]
        """Set the centres ``values`` (k, 3), m, of the particles ``ids`` (k,); the contact
        history is kept."""
        i = _ids(ids)
        super().set_positions(i, _rows("positions", values, i.size))

    def set_velocities(self, ids: ArrayLike, values: ArrayLike) -> None:  # type: ignore[override]
        """Set the translational velocities ``values`` (k, 3), m/s, of the particles ``ids``."""
        i = _ids(ids)
        super().set_velocities(i, _rows("velocities", values, i.size))

    def set_angular_velocities(self, ids: ArrayLike, values: ArrayLike) -> None:  # type: ignore[override]
        """Set the angular velocities ``values`` (k, 3), rad/s (world frame), of ``ids``."""
        i = _ids(ids)
        super().set_angular_velocities(i, _rows("angular_velocities", values, i.size))

    def set_quaternions(self, ids: ArrayLike, values: ArrayLike) -> None:  # type: ignore[override]
        """Set the orientations ``values`` (k, 4) [w, x, y, z] of ``ids`` (normalised)."""
        i = _ids(ids)
        super().set_quaternions(i, _rows("quaternions", values, i.size, 4))

    def set_pair(  # type: ignore[override]
        self,
        material_a: int,
        material_b: int,
        restitution: float,
        friction: float,
        rolling_friction: float = 0.0,
    ) -> None:
        super().set_pair(material_a, material_b, restitution, friction, rolling_friction)
        eff = self.effects()
        if rolling_friction > 0 and eff["rolling"] == "none":
            warnings.warn(
                f"rolling_friction = {rolling_friction} has no effect: the scene's rolling model "
                "is 'none' (set_effects(rolling='cdt' or 'epsd'))",
                stacklevel=2,
            )
        if friction > 0 and eff["tangential"] == "none":
            warnings.warn(
                f"friction = {friction} has no effect: the scene's tangential model is 'none'",
                stacklevel=2,
            )

    def set_effects(  # type: ignore[override]
        self,
        tangential: Tangential = "history",
        rolling: RollingModel = "none",
        rolling_damping: float = 0.3,
        rotation: bool = True,
    ) -> None:
        """Choose the physics the scene needs; the engine runs a kernel specialised to it.
        ``tangential``: "history" (spring and slider), "no_history", "none", or
        "history_liggghts", the spring capped as LIGGGHTS caps it (the spring force alone
        against μ |F_n|, no damping while capped; for side-by-side runs); ``rolling``:
        "none", "cdt" or "epsd" (with ``rolling_damping`` η_r), or "cdt_liggghts", the CDT as
        LIGGGHTS computes it (on k_n δ and the whole relative ω, for side-by-side runs);
        ``rotation`` False locks every particle's rotation."""
        super().set_effects(tangential, rolling, rolling_damping, rotation)
        mu, mu_r = self.max_pair_friction()
        if rolling == "none" and mu_r > 0:
            warnings.warn(
                f"rolling friction {mu_r} is set on a material pair but rolling = 'none'",
                stacklevel=2,
            )

    def add_mesh(self, vertices: ArrayLike, triangles: ArrayLike, material: int) -> int:  # type: ignore[override]
        """A triangle-mesh wall from vertices (n, 3) and vertex-index triangles (m, 3)."""
        tri = np.ascontiguousarray(np.asarray(triangles, dtype=np.int64))
        if tri.ndim != 2 or tri.shape[1] != 3:
            raise InvalidParameterError(f"triangles has shape {tri.shape}: must have shape (m, 3)")
        return super().add_mesh(_rows("vertices", vertices, None), tri, material)

    def set_wall_motion(  # type: ignore[override]
        self,
        id: int,
        velocity: Sequence[float] = (0.0, 0.0, 0.0),
        angular_velocity: Sequence[float] = (0.0, 0.0, 0.0),
        axis_point: Sequence[float] | None = None,
        table: ArrayLike | None = None,
    ) -> None:
        """Constant rates, or a table of rows [t, vx, vy, vz, wx, wy, wz] (linear in between)."""
        tab = None if table is None else _rows("table", table, None, 7)
        ap = None if axis_point is None else list(axis_point)
        super().set_wall_motion(id, list(velocity), list(angular_velocity), ap, tab)

    def remove_particles(self, ids: ArrayLike) -> int:  # type: ignore[override]
        """Remove particles by current index; survivors keep their ``ids`` (insertion numbers)
        but their indices shift down (order kept)."""
        return super().remove_particles(_ids(ids))

    def run(self, n_steps: int, progress: bool | str = False, chunk: int = 1000) -> None:
        """Advance ``n_steps`` steps (GIL released in each chunk), with a tqdm bar if asked."""
        if n_steps < 0:
            raise InvalidParameterError(f"n_steps = {n_steps} is out of range: must be >= 0")
        if chunk < 1:
            raise InvalidParameterError(f"chunk = {chunk} is out of range: must be >= 1")
        bar = None
        if progress:
            from tqdm.auto import tqdm

            desc = progress if isinstance(progress, str) else "steps"
            bar = tqdm(total=n_steps, desc=desc, unit="step", leave=False)
        done = 0
        try:
            while done < n_steps:
                k = min(chunk, n_steps - done)
                self.step(k)
                done += k
                if bar is not None:
                    bar.update(k)
        finally:
            if bar is not None:
                bar.close()

    def dt_limit(self) -> float:
        """The time step above which a mode of the linearised packing grows, at the contacts
        of the last force evaluation (s; inf without contacts): the positive root of
        λ_K dt² + 2 λ_C dt = 4 (``stability_limit``, ``stability.rs``). Unlike the Rayleigh
        time it sees damping and the state: a loaded cluster packing has many damped
        sub-sphere contacts in parallel."""
        return float(self.stability_limit()["dt_limit"])

    def suggested_dt(self, fraction: float = 0.2) -> float:
        """``fraction`` × the smallest Rayleigh time (LIGGGHTS warns above 20 %)."""
        return fraction * self.rayleigh_time()
