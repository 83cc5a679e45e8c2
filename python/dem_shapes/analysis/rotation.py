"""Cumulative particle rotation (scene 7; docs/scenes.md "Cumulative rotation").

theta_i(t) = (1 / 2 pi) int_0^t omega_i dtau, a vector per particle (in turns), integrated by the
trapezoid rule over the output times (``cumulative_rotation``) or summed from the orientation
changes between them (``cumulative_rotation_from_orientations``); its magnitude |theta_i| and
its distribution.

The trapezoid of sampled omega is only as good as the sampling: a particle rattling in its cage
has an omega that changes sign thousands of times between two outputs of a long run, and samples
of it add up to a random walk that is not in the integral (in a 200-particle Jenike cell, outputs
every 200 steps gave a median |theta| 1.5 x that of outputs every 2 steps). The orientations
do not alias: the rotation vector of q_{k+1} q_k^-1 is int omega dt over the interval whatever
omega did inside it, up to the commutator terms of a rotation axis that turns during the
interval (second order in the angle turned; outputs far apart enough to turn ~1 rad would not
do)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import cumulative_trapezoid
from scipy.spatial.transform import Rotation

from ..errors import InvalidParameterError
from . import _checks


def cumulative_rotation(times: ArrayLike, angular_velocities: ArrayLike) -> NDArray[np.float64]:
    """theta(t_k) for every output time: array (n_times, n_particles, 3), in turns (rad / 2 pi).

    ``angular_velocities`` is (n_times, n_particles, 3) in rad/s (world frame), ``times``
    (n_times,) strictly increasing; theta(t_0) = 0."""
    t = _checks.array("times", times, ndim=1, min_length=2)
    if np.any(np.diff(t) <= 0):
        raise InvalidParameterError("times must be strictly increasing")
    w = _checks.array("angular_velocities", angular_velocities, ndim=3, length=t.size)
    if w.shape[2] != 3:
        raise InvalidParameterError(
            f"angular_velocities has shape {w.shape}: must be (n_times, n_particles, 3)"
        )
    return cumulative_trapezoid(w, t, axis=0, initial=0.0) / (2.0 * np.pi)


QUARTER_TURN = 0.25
"""An increment above this many turns warns: a true turn of more than half a turn would be
read as a smaller one the other way, and a quarter is the margin."""


def rotation_increments(q_from: ArrayLike, q_to: ArrayLike) -> NDArray[np.float64]:
    """The world-frame rotation vector of q_to q_from^-1 per particle, in turns: (n, 3).

    Quaternions are (n, 4) in the engine's order (w, x, y, z), as ``World.quaternions``; each
    increment is the rotation of smallest angle (at most half a turn). Warns (RuntimeWarning)
    when a particle turned more than a quarter turn: the outputs are too far apart."""
    a = _checks.array("q_from", q_from, ndim=2, width=4)
    b = _checks.array("q_to", q_to, ndim=2, width=4, length=a.shape[0])
    if a.shape[0] == 0:
        return np.zeros((0, 3))
    for name, q in (("q_from", a), ("q_to", b)):
        if np.any(np.linalg.norm(q, axis=1) < 1e-12):
            raise InvalidParameterError(f"{name} holds a zero quaternion: must have norm > 0")
    ra = Rotation.from_quat(a[:, [1, 2, 3, 0]])
    rb = Rotation.from_quat(b[:, [1, 2, 3, 0]])
    inc = np.asarray((rb * ra.inv()).as_rotvec(), dtype=np.float64) / (2.0 * np.pi)
    fastest = float(np.linalg.norm(inc, axis=1).max(initial=0.0))
    if fastest > QUARTER_TURN:
        warnings.warn(
            f"a particle turned {fastest:.2f} turns between two outputs: the rotation from "
            "orientation changes is ambiguous beyond half a turn; output more often",
            RuntimeWarning,
            stacklevel=2,
        )
    return inc


def cumulative_rotation_from_orientations(quaternions: ArrayLike) -> NDArray[np.float64]:
    """theta(t_k) for every output: (n_times, n_particles, 3), in turns, theta(t_0) = 0: the sum
    of the rotation vectors between successive orientations ((n_times, n_particles, 4), w x y z).
    Each interval must turn a particle by less than half a turn (the increment is ambiguous
    beyond it)."""
    q = _checks.array("quaternions", quaternions, ndim=3, min_length=1)
    if q.shape[2] != 4:
        raise InvalidParameterError(
            f"quaternions has shape {q.shape}: must be (n_times, n_particles, 4)"
        )
    out = np.zeros((q.shape[0], q.shape[1], 3))
    for k in range(1, q.shape[0]):
        out[k] = out[k - 1] + rotation_increments(q[k - 1], q[k])
    return out


@dataclass(frozen=True)
class Distribution:
    edges: NDArray[np.float64]  # bin edges (n_bins + 1)
    counts: NDArray[np.int64]  # particles per bin
    share: NDArray[np.float64]  # fraction of particles per bin (sums to 1)
    cumulative: NDArray[np.float64]  # fraction of particles with a value <= the bin's upper edge


def distribution(values: ArrayLike, bins: int | ArrayLike = 20) -> Distribution:
    """Histogram and cumulative share of ``values`` (e.g. |theta_i|); ``bins`` a count (from 0 to
    the largest value) or explicit edges."""
    v = _checks.array("values", values, ndim=1, min_length=1)
    if isinstance(bins, int | np.integer):
        nb = _checks.integer("bins", int(bins), 1)
        top = float(v.max()) if v.max() > 0 else 1.0
        edges = np.linspace(min(0.0, float(v.min())), top, nb + 1)
    else:
        edges = _checks.array("bins", bins, ndim=1, min_length=2)
        if np.any(np.diff(edges) <= 0):
            raise InvalidParameterError("bins (edges) must be strictly increasing")
    counts, _ = np.histogram(v, bins=edges)
    share = counts / v.size
    return Distribution(
        edges=edges, counts=counts.astype(np.int64), share=share, cumulative=np.cumsum(share)
    )
