"""Cumulative particle rotation (scene 7; spec/analysis.md "Cumulative rotation").

theta_i(t) = (1 / 2 pi) int_0^t omega_i dtau, a vector per particle (in turns), integrated by the
trapezoid rule over the output times; its magnitude |theta_i| and its distribution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import cumulative_trapezoid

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
