"""Coarse-graining kernels (docs/scenes.md "Coarse-graining"): radial, normalised to 1 over
their support in 1, 2 or 3 dimensions.

- Gaussian of width w (the standard deviation of each coordinate), cut off at ``cutoff`` x w
  (default 3) and renormalised over the cut-off ball, so it still integrates to exactly 1.
- Lucy's polynomial phi = A (1 + 3 x)(1 - x)^3, x = r / c, on r < c. Its ``width`` is matched to
  the Gaussian's: the cut-off c is chosen so that the per-coordinate standard deviation is w
  (c = sqrt(12) w in 3-D, sqrt(56/5) w in 2-D, sqrt(21/2) w in 1-D), so both kernels of the
  same w smooth by the same amount. Lucy is C2 at its cut-off, the cut Gaussian is discontinuous
  there (a jump of exp(-cutoff^2 / 2) of the peak).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from . import _checks

KernelName = Literal["gaussian", "lucy"]

# Lucy: A and <x_1^2> / c^2 for phi = A (1 + 3x)(1 - x)^3 on the unit ball in d dimensions.
# 1-D: A = 5/4, <x^2> = 2/21;  2-D: A = 5/pi, <r^2> = 5/28;  3-D: A = 105/(16 pi), <r^2> = 1/4.
_LUCY_A = {1: 5.0 / 4.0, 2: 5.0 / math.pi, 3: 105.0 / (16.0 * math.pi)}
_LUCY_VAR = {1: 2.0 / 21.0, 2: 5.0 / 28.0 / 2.0, 3: 1.0 / 4.0 / 3.0}  # per coordinate


@dataclass(frozen=True)
class Kernel:
    """A radial kernel phi(|r|) in ``dim`` dimensions; call it on distances."""

    name: KernelName
    width: float  # w, the per-coordinate standard deviation
    radius: float  # support (cut-off) radius
    dim: int
    norm: float  # the constant in front

    def __call__(self, r: NDArray[np.float64]) -> NDArray[np.float64]:
        r = np.asarray(r, dtype=np.float64)
        if self.name == "gaussian":
            out = self.norm * np.exp(-0.5 * (r / self.width) ** 2)
        else:
            x = r / self.radius
            out = self.norm * (1 + 3 * x) * (1 - x) ** 3
        return np.where(r < self.radius, out, 0.0)

    def of_squared(self, r2: NDArray[np.float64]) -> NDArray[np.float64]:
        """phi from squared distances (all assumed inside the support)."""
        if self.name == "gaussian":
            return self.norm * np.exp(-0.5 / self.width**2 * r2)
        x = np.sqrt(r2) / self.radius
        return self.norm * (1 + 3 * x) * (1 - x) ** 3


def _gauss_mass(c: float, w: float, dim: int) -> float:
    """int over |r| < c of exp(-r^2 / 2 w^2) in dim dimensions."""
    a = c / (math.sqrt(2) * w)
    if dim == 1:
        return math.sqrt(2 * math.pi) * w * math.erf(a)
    if dim == 2:
        return 2 * math.pi * w**2 * (1 - math.exp(-(a**2)))
    return (2 * math.pi * w**2) ** 1.5 * (
        math.erf(a) - 2 / math.sqrt(math.pi) * a * math.exp(-(a**2))
    )


def gaussian(width: float, dim: int = 3, cutoff: float = 3.0) -> Kernel:
    """Gaussian of standard deviation ``width`` cut off at ``cutoff`` x width."""
    w = _checks.positive("width", width)
    d = _checks.integer("dim", dim, 1, 3)
    k = _checks.positive("cutoff", cutoff)
    c = k * w
    return Kernel("gaussian", w, c, d, 1.0 / _gauss_mass(c, w, d))


def lucy(width: float, dim: int = 3) -> Kernel:
    """Lucy's polynomial with the per-coordinate standard deviation ``width``."""
    w = _checks.positive("width", width)
    d = _checks.integer("dim", dim, 1, 3)
    c = w / math.sqrt(_LUCY_VAR[d])
    return Kernel("lucy", w, c, d, _LUCY_A[d] / c**d)


def make_kernel(kind: KernelName, width: float, dim: int = 3, cutoff: float = 3.0) -> Kernel:
    """``kind`` "gaussian" (cut at ``cutoff`` x width) or "lucy"."""
    _checks.choice("kernel", kind, ("gaussian", "lucy"))
    return gaussian(width, dim, cutoff) if kind == "gaussian" else lucy(width, dim)
