"""Heap profile and angle of repose (scene 6; docs/scenes.md "Heap angle").

The heap is cut along z into ``n_discs`` discs of equal height overlapping their neighbours by
``overlap`` (50 %); in each disc the convex hull of the particle centres' (x, y) gives an area S_i
and a radius r_i = sqrt(S_i / pi) at the disc's mid height z_i. The angle of repose is the
inclination of the least-squares line through (r_i, z_i), leaving out the first and the last disc
(the flattened foot and the rounded top)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial import ConvexHull, QhullError

from ..errors import InvalidParameterError
from . import _checks


@dataclass(frozen=True)
class HeapProfile:
    """The heap's surface line: one entry per disc (bottom to top)."""

    z: NDArray[np.float64]  # mid heights of the discs
    r: NDArray[np.float64]  # sqrt(S_i / pi); 0 where the disc holds fewer than 3 centres
    area: NDArray[np.float64]  # convex-hull areas S_i
    count: NDArray[np.int64]  # centres in each disc
    z_low: NDArray[np.float64]  # disc bottoms
    z_high: NDArray[np.float64]  # disc tops

    @property
    def valid(self) -> NDArray[np.bool_]:
        """Discs whose hull exists (at least 3 non-collinear centres)."""
        return self.area > 0


def _hull_area(xy: NDArray[np.float64]) -> float:
    if xy.shape[0] < 3:
        return 0.0
    try:
        return float(ConvexHull(xy).volume)  # in 2-D, `volume` is the area
    except QhullError:  # all centres collinear: no area
        return 0.0


def heap_profile(
    positions: ArrayLike,
    n_discs: int = 20,
    overlap: float = 0.5,
    z_base: float | None = None,
    z_top: float | None = None,
) -> HeapProfile:
    """Slice the centres ``positions`` (n, 3) between ``z_base`` (default: lowest centre) and
    ``z_top`` (default: highest centre) into ``n_discs`` equal discs overlapping by ``overlap``."""
    pos = _checks.array("positions", positions, ndim=2, width=3, min_length=3)
    n_discs = _checks.integer("n_discs", n_discs, 3)
    overlap = _checks.fraction("overlap", overlap, 0.0, 0.9)
    zb = float(pos[:, 2].min()) if z_base is None else float(z_base)
    zt = float(pos[:, 2].max()) if z_top is None else float(z_top)
    if not (np.isfinite(zb) and np.isfinite(zt) and zt > zb):
        raise InvalidParameterError(f"z_top = {zt!r} must be finite and above z_base = {zb!r}")
    # n discs of height h, each shifted by (1 - overlap) h: span = h (1 + (n - 1)(1 - overlap))
    h = (zt - zb) / (1.0 + (n_discs - 1) * (1.0 - overlap))
    lo: NDArray[np.float64] = zb + np.arange(n_discs, dtype=np.float64) * (1.0 - overlap) * h
    hi: NDArray[np.float64] = lo + h
    z = pos[:, 2]
    areas = np.zeros(n_discs)
    counts = np.zeros(n_discs, dtype=np.int64)
    for k in range(n_discs):
        # half-open discs, except that the top one includes its top
        sel = (z >= lo[k]) & ((z < hi[k]) if k < n_discs - 1 else (z <= hi[k]))
        counts[k] = int(sel.sum())
        areas[k] = _hull_area(pos[sel, :2])
    return HeapProfile(
        z=0.5 * (lo + hi), r=np.sqrt(areas / np.pi), area=areas, count=counts, z_low=lo, z_high=hi
    )


@dataclass(frozen=True)
class ReposeFit:
    angle_deg: float  # inclination of the fitted line, degrees (positive for a heap)
    slope: float  # dz/dr of the fitted line
    intercept: float  # z at r = 0
    used: NDArray[np.bool_]  # the discs that entered the fit


def angle_of_repose(profile: HeapProfile | ArrayLike, **kwargs: float) -> ReposeFit:
    """Least-squares line z = a + b r through the discs of ``profile`` (or of the centres
    ``positions`` (n, 3), sliced with ``kwargs`` as in :func:`heap_profile`), leaving out the
    first and the last disc and any disc without a hull. angle = atan(-b) in degrees."""
    prof = profile if isinstance(profile, HeapProfile) else heap_profile(profile, **kwargs)  # type: ignore[arg-type]
    used = prof.valid.copy()
    used[0] = used[-1] = False
    if used.sum() < 2:
        raise InvalidParameterError(
            f"profile has {int(used.sum())} usable inner discs: the fit needs at least 2 "
            "(too few centres per disc)",
            parameter="profile",
        )
    b, a = np.polyfit(prof.r[used], prof.z[used], 1)
    return ReposeFit(
        angle_deg=float(np.degrees(np.arctan(-b))), slope=float(b), intercept=float(a), used=used
    )
