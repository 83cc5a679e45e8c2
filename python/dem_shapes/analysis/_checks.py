"""Input checks shared by the analysis functions: every bad input raises InvalidParameterError
naming the parameter and what it must be (never a silent NaN)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError


def array(
    name: str,
    a: ArrayLike,
    *,
    ndim: int | None = None,
    width: int | None = None,
    length: int | None = None,
    min_length: int = 0,
) -> NDArray[np.float64]:
    """A finite float64 array with the given number of dimensions / trailing width / length."""
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InvalidParameterError(f"{name} must be a numeric array ({e})") from None
    if ndim is not None and arr.ndim != ndim:
        raise InvalidParameterError(f"{name} has {arr.ndim} dimensions: must have {ndim}")
    if width is not None and (arr.ndim < 2 or arr.shape[-1] != width):
        raise InvalidParameterError(f"{name} has shape {arr.shape}: must be (n, {width})")
    if length is not None and arr.shape[0] != length:
        raise InvalidParameterError(
            f"{name} has length {arr.shape[0]}: must match the other arrays ({length})"
        )
    if arr.ndim > 0 and arr.shape[0] < min_length:
        raise InvalidParameterError(
            f"{name} has {arr.shape[0]} entries: needs at least {min_length}"
        )
    if not np.all(np.isfinite(arr)):
        raise InvalidParameterError(f"{name} contains non-finite values: must be finite")
    return arr


def positive(name: str, x: Any, *, allow_zero: bool = False) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} = {x!r}: must be a number > 0") from None
    ok = v >= 0 if allow_zero else v > 0
    if not (np.isfinite(v) and ok):
        rng = ">= 0" if allow_zero else "> 0"
        raise InvalidParameterError(f"{name} = {x!r}: must be finite and {rng}")
    return v


def fraction(name: str, x: Any, lo: float = 0.0, hi: float = 1.0) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} = {x!r}: must be a number in [{lo}, {hi}]") from None
    if not (lo <= v <= hi):
        raise InvalidParameterError(f"{name} = {x!r}: must be in [{lo}, {hi}]")
    return v


def integer(name: str, x: Any, lo: int, hi: int | None = None) -> int:
    try:
        v = int(x)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} = {x!r}: must be an integer >= {lo}") from None
    if v != x or v < lo or (hi is not None and v > hi):
        rng = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise InvalidParameterError(f"{name} = {x!r}: must be an integer {rng}")
    return v


def choice(name: str, x: Any, allowed: tuple[str, ...]) -> str:
    if x not in allowed:
        raise InvalidParameterError(f"{name} = {x!r}: must be one of {', '.join(allowed)}")
    return str(x)
