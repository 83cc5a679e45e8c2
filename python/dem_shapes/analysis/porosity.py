"""Porosity of a sample from the lid height (scene 7; docs/scenes.md "Porosity").

phi = 1 - V_particles / V_sample, with V_sample = area x (lid height - base height) for a prismatic
cell; the relative change is reported as (phi_end - phi_init) / phi_init in percent."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError
from . import _checks


def porosity(particle_volume: ArrayLike, sample_volume: ArrayLike) -> NDArray[np.float64] | float:
    """1 - particle_volume / sample_volume (scalars or arrays of equal shape, e.g. a time series).

    ``particle_volume`` is the total volume of the particles inside the sample."""
    vp = _checks.array("particle_volume", particle_volume)
    vs = _checks.array("sample_volume", sample_volume)
    if np.any(vs <= 0):
        raise InvalidParameterError("sample_volume must be > 0")
    if np.any(vp < 0) or np.any(vp > vs):
        raise InvalidParameterError(
            "particle_volume must be in [0, sample_volume] "
            "(particles cannot fill more than the sample)"
        )
    phi = 1.0 - vp / vs
    return float(phi) if phi.ndim == 0 else phi


def sample_volume(
    area: float, lid_height: ArrayLike, base_height: float = 0.0
) -> NDArray[np.float64] | float:
    """area x (lid_height - base_height): the volume of a prismatic cell closed by the lid."""
    a = _checks.positive("area", area)
    h = _checks.array("lid_height", lid_height) - float(base_height)
    if np.any(h <= 0):
        raise InvalidParameterError("lid_height must be above base_height")
    v = a * h
    return float(v) if v.ndim == 0 else v


def porosity_from_lid(
    particle_volumes: ArrayLike,
    area: float,
    lid_height: ArrayLike,
    base_height: float = 0.0,
) -> NDArray[np.float64] | float:
    """Porosity of a cell of cross-section ``area`` between ``base_height`` and ``lid_height``
    (scalar or time series) holding particles of volumes ``particle_volumes`` (n,)."""
    vp = float(np.sum(_checks.array("particle_volumes", particle_volumes, ndim=1)))
    vs = sample_volume(area, lid_height, base_height)
    return porosity(np.full(np.shape(vs), vp), vs)


def relative_change_percent(initial: float, final: float) -> float:
    """(final - initial) / initial x 100 (the study's delta phi)."""
    i = float(initial)
    if not np.isfinite(i) or i == 0:
        raise InvalidParameterError(f"initial = {initial!r}: must be finite and non-zero")
    f = float(final)
    if not np.isfinite(f):
        raise InvalidParameterError(f"final = {final!r}: must be finite")
    return (f - i) / i * 100.0
