"""The exception tree of dem_shapes. Everything the engine raises derives from DemShapesError;
errors caused by bad input are also ValueError (or IndexError) so that generic handlers work."""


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


class TimeStepWarning(UserWarning):
    """The time step exceeds the stable fraction of the Rayleigh time; the message suggests one."""


__all__ = [
    "DemShapesError",
    "InvalidParameterError",
    "UnknownIndexError",
    "NumericalError",
    "CheckpointError",
    "TimeStepWarning",
]
