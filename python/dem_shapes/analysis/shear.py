"""Shear strength of the Jenike cell (scene 7; docs/scenes.md "Shear strength").

tau(D) = horizontal force on the ring / cross-section area, Phi_p = arctan(tau_max / sigma_n),
residual strength = tau at the end of shearing (mean over a final fraction of the record)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError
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


CELL_WALLS = ("base", "base_flange", "ring", "ring_flange", "lid")
"""The Jenike cell's walls, in the order of a force-balance record's wall axis."""


@dataclass(frozen=True)
class CellForceBalance:
    """The Jenike cell's walls against the sample, at each sample of the shear (N, Pa; a wall's
    force is the particles' force on it, x along the shear, z up; ``upper``: the ring, its
    flange and the lid, which move; ``lower``: the base and its flange).

    - ``tau_parts[wall]``: the wall's share of τ = −(F_x ring + ring flange + lid) / A, so the
      parts of the upper walls sum to τ.
    - ``horizontal_residual``: the sum of all walls' F_x (zero for a sample at rest: the shear
      force is carried across the split plane from the ring to the base).
    - ``vertical_residual``: the sum of all walls' F_z plus the weight (zero at rest: the walls
      push the sample up by its weight).
    - ``sigma_plane``: the normal stress on the split plane, (F_z lid + F_z ring + F_z ring
      flange + W_upper) / A: the lid's push and the weight of the particles above the plane,
      less what the ring carries by wall friction (a negative F_z on the ring: the ring holds
      the sample up; positive while a dilating sample rises along the ring, which drags it
      down onto the plane).
    - ``ring_carries``: −(F_z ring + F_z ring flange), the load the moving walls take off the
      split plane (N; negative where they add to it).
    """

    displacement: NDArray[np.float64]
    tau_parts: dict[str, NDArray[np.float64]]
    horizontal_residual: NDArray[np.float64]
    vertical_residual: NDArray[np.float64]
    sigma_plane: NDArray[np.float64]
    ring_carries: NDArray[np.float64]
    weight: float


def cell_force_balance(
    displacement: ArrayLike,
    wall_forces: ArrayLike,
    upper_mass: ArrayLike,
    total_mass: float,
    area: float,
    g: float = 9.81,
) -> CellForceBalance:
    """The force balance of a Jenike cell's record: ``wall_forces`` (n, 5, 3) the force on each
    of ``CELL_WALLS`` at each of the n samples at ``displacement``; ``upper_mass`` (n) the
    mass of the particles centred above the split plane; ``total_mass`` the sample's."""
    d = _checks.array("displacement", displacement, ndim=1, min_length=1)
    f = np.asarray(wall_forces, dtype=np.float64)
    if f.shape != (d.size, len(CELL_WALLS), 3) or not np.all(np.isfinite(f)):
        raise InvalidParameterError(
            f"wall_forces: must be finite, of shape ({d.size}, {len(CELL_WALLS)}, 3), got {f.shape}"
        )
    mu = _checks.array("upper_mass", upper_mass, ndim=1, length=d.size)
    a = _checks.positive("area", area)
    weight = _checks.positive("total_mass", total_mass) * g
    k = {name: i for i, name in enumerate(CELL_WALLS)}
    upper = ("ring", "ring_flange", "lid")
    fz = f[:, :, 2]
    return CellForceBalance(
        displacement=d,
        tau_parts={w: -f[:, k[w], 0] / a for w in upper},
        horizontal_residual=f[:, :, 0].sum(axis=1),
        vertical_residual=fz.sum(axis=1) + weight,
        sigma_plane=(fz[:, k["lid"]] + fz[:, k["ring"]] + fz[:, k["ring_flange"]] + mu * g) / a,
        ring_carries=-(fz[:, k["ring"]] + fz[:, k["ring_flange"]]),
        weight=weight,
    )
