"""The exception tree of dem_shapes. Everything the engine raises derives from DemShapesError;
errors caused by bad input are also ValueError (or IndexError) so that generic handlers work."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

# How a message names its parameter: "name = value ...", "name: ...", "name has shape ...",
# "name must ...", "name holds ...", "name contains ...", "name is ...", "name (...)" (the
# engine's messages are "name = value is out of range: allowed"). A name may carry an index or
# a key: "radii[0]", "contacts['force']".
_NAMED = re.compile(
    r"^([A-Za-z_-][\w./-]*(?:\[[^\]]*\])*)(?: = |: | has | must | holds | contains | is | \()"
)


def parameter_of(message: str) -> str | None:
    """The parameter a message of the form "name = value ..." (or "name: ...", "name has ...",
    "name must ...", "name holds ...", "name contains ...", "name is ...", "name (...)") names,
    else None."""
    m = _NAMED.match(message)
    return m.group(1) if m else None


class DemShapesError(Exception):
    """Base class of every dem_shapes error."""


class InvalidParameterError(DemShapesError, ValueError):
    """A parameter outside its allowed range; the message names the parameter and the range.

    ``parameter`` is the offending parameter's name (``"positions"``, ``"radii[0]"``,
    ``"--out"``): given by the raiser, or read from the message's start ("name = value ...",
    as the engine's errors begin); None where the message names none."""

    def __init__(self, message: str, parameter: str | None = None) -> None:
        super().__init__(message)
        self.parameter = parameter if parameter is not None else parameter_of(message)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.parameter))


class UnknownIndexError(DemShapesError, IndexError):
    """An index (particle, shape, material, wall) that does not exist. ``parameter`` is the
    argument that held it where known (the engine's message names the kind of index)."""

    def __init__(self, message: str, parameter: str | None = None) -> None:
        super().__init__(message)
        self.parameter = parameter if parameter is not None else parameter_of(message)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.parameter))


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


class OverlapWarning(UserWarning):
    """Particles added deep inside one another or inside a wall (``World.add_particles``): at the
    first step the overlap's elastic energy throws them apart. The message names how many, the
    worst pair and the fix."""


__all__ = [
    "parameter_of",
    "DemShapesError",
    "InvalidParameterError",
    "UnknownIndexError",
    "NumericalError",
    "CheckpointError",
    "CasesFailedError",
    "TimeStepWarning",
    "OverlapWarning",
]
