"""Unit quaternions in the engine's order [w, x, y, z] (scalar first, as ``World.quaternions``):
the one place the package multiplies, conjugates, applies and draws them. Every function takes
one quaternion (4,) or many (n, 4) and broadcasts."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidParameterError

F64 = NDArray[np.float64]


def _q(name: str, q: ArrayLike) -> F64:
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise InvalidParameterError(f"{name} has shape {a.shape}: must be (4,) or (n, 4)")
    return a


def multiply(a: ArrayLike, b: ArrayLike) -> F64:
    """The Hamilton product a b (the rotation b, then a)."""
    p, q = _q("a", a), _q("b", b)
    w1, x1, y1, z1 = np.moveaxis(p, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def conjugate(q: ArrayLike) -> F64:
    """q* (the inverse rotation of a unit quaternion)."""
    a = _q("q", q)
    return a * np.array([1.0, -1.0, -1.0, -1.0])


def matrices(q: ArrayLike) -> F64:
    """Body-to-world rotation matrices (..., 3, 3); ``q`` is normalised first (zero rows are
    refused)."""
    a = _q("quaternions", q)
    norm = np.linalg.norm(a, axis=-1, keepdims=True)
    if np.any(norm == 0):
        raise InvalidParameterError("quaternions holds a zero quaternion: must have norm > 0")
    w, x, y, z = np.moveaxis(a / norm, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def rotate(q: ArrayLike, v: ArrayLike) -> F64:
    """The vector(s) ``v`` (..., 3) rotated by ``q``: q v q*."""
    return np.einsum("...ij,...j->...i", matrices(q), np.asarray(v, dtype=np.float64))


def angle(q: ArrayLike) -> F64 | float:
    """The rotation angle of a unit quaternion, in [0, π] (rad)."""
    a = _q("q", q)
    ang = 2.0 * np.arccos(np.minimum(1.0, np.abs(a[..., 0])))
    return float(ang) if ang.ndim == 0 else ang


def random(rng: np.random.Generator, n: int) -> F64:
    """``n`` uniformly distributed unit quaternions (n, 4): normalised Gaussian 4-vectors."""
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


__all__ = ["angle", "conjugate", "matrices", "multiply", "random", "rotate"]
