"""Shear strength of the Jenike cell (scene 7; docs/scenes.md "Shear strength").

tau(D) = horizontal force on the ring / cross-section area, Phi_p = arctan(tau_max / sigma_n),
residual strength = tau at the end of shearing (mean over a final fraction of the record)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _checks


def shear_stress(ring_force: ArrayLike, area: float) -> NDArray[np.float64]:
    """tau = ring_force / area; ``ring_force`` the horizontal force on the ring (time series)."""
    f = _checks.array("ring_force", ring_force)
    return f / _checks.positive("area", area)


@dataclass(frozen=True)
class ShearStrength:
    tau_max: float  # peak shear stress
    displacement_at_peak: float  # D at the peak
    peak_friction_angle_deg: float  # arctan(tau_max / sigma_n)
    residual: float  # mean tau over the last `tail` fraction of the record
    residual_friction_angle_deg: float  # arctan(residual / sigma_n)


def shear_strength(
    displacement: ArrayLike, tau: ArrayLike, normal_stress: float, tail: float = 0.1
) -> ShearStrength:
    """Peak and residual strength of a shear record tau(D). ``tail``: the final fraction of the
    record (by displacement) averaged as the residual strength (0 takes the last sample only)."""
    d = _checks.array("displacement", displacement, ndim=1, min_length=1)
    t = _checks.array("tau", tau, ndim=1, length=d.size)
    sn = _checks.positive("normal_stress", normal_stress)
    tail = _checks.fraction("tail", tail, 0.0, 1.0)
    k = int(np.argmax(t))
    cut = d.max() - tail * (d.max() - d.min())
    sel = d >= cut
    resid = float(t[sel].mean()) if tail > 0 and sel.any() else float(t[-1])
    return ShearStrength(
        tau_max=float(t[k]),
        displacement_at_peak=float(d[k]),
        peak_friction_angle_deg=float(np.degrees(np.arctan(t[k] / sn))),
        residual=resid,
        residual_friction_angle_deg=float(np.degrees(np.arctan(resid / sn))),
    )
