"""The exception tree of dem_shapes. Everything the engine raises derives from DemShapesError;
errors caused by bad input are also ValueError (or IndexError) so that generic handlers work."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


class DemShapesError(Exception):
    """Base class of every dem_shapes error."""


class InvalidParameterError(DemShapesError, ValueError):
    """A parameter outside its allowed range; the message names the parameter and the range."""


class UnknownIndexError(DemShapesError, IndexError):
    """An index (particle, shape, material, wall) that does not exist."""


class NumericalError(DemShapesError, ArithmeticError):
    """The simulation became non-finite (the step is refused instead of propagating NaN)."""


class CheckpointError(DemShapesError, OSError):
    """A checkpoint that cannot be written or read: I/O failure, truncated or corrupt file, or a
    file of another format version. Loading a bad checkpoint leaves the world unchanged."""


class CasesFailedError(DemShapesError):
    """Some cases of a multi-case run (a scene over several shapes or packings) failed. The others
    ran to the end: ``results`` holds every case's result in order (``None`` where it failed),
    ``errors`` maps a failed case's index to its exception, ``cases`` lists the inputs."""

    def __init__(
        self, results: list[Any], errors: Mapping[int, BaseException], cases: list[Any]
    ) -> None:
        self.results = results
        self.errors = dict(errors)
        self.cases = cases
        lines = [
            f"case {i} ({_short(cases[i])}): {type(e).__name__}: {e}"
            for i, e in sorted(errors.items())
        ]
        super().__init__(
            f"{len(errors)} of {len(cases)} cases failed; the others finished "
            "(their results are in .results):\n  " + "\n  ".join(lines)
        )

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.results, self.errors, self.cases))


def _short(case: Any, limit: int = 80) -> str:
    """A case's input for a message: the label when it is a (label, ...) tuple, else its repr."""
    if isinstance(case, tuple) and case and isinstance(case[0], str):
        case = case[0] if len(case) == 1 or not isinstance(case[1], str) else case[:2]
    text = repr(case)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class TimeStepWarning(UserWarning):
    """The time step exceeds the stable fraction of the Rayleigh time; the message suggests one."""


__all__ = [
    "DemShapesError",
    "InvalidParameterError",
    "UnknownIndexError",
    "NumericalError",
    "CheckpointError",
    "CasesFailedError",
    "TimeStepWarning",
]
