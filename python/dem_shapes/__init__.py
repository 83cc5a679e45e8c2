"""dem_shapes: DEM for superquadric, multi-sphere and spherical particles.

The engine (Rust, in ``dem_shapes._core``) owns the particle arrays, contact detection and the
parallel step; this package builds the scenes of Soltanbeigi et al. (2018) and analyses output.
"""

from . import analysis, errors, materials, quaternions
from ._core import MultiSphere, Region, Sphere, Superquadric, __version__
from .errors import (
    CasesFailedError,
    DemShapesError,
    InvalidParameterError,
    NumericalError,
    OverlapWarning,
    TimeStepWarning,
    UnknownIndexError,
)
from .shapes import equivalent_sphere, parse_label, study_shape
from .sweeps import SweepResult, sweep
from .world import World

__all__ = [
    "CasesFailedError",
    "DemShapesError",
    "InvalidParameterError",
    "MultiSphere",
    "NumericalError",
    "OverlapWarning",
    "Region",
    "SweepResult",
    "Sphere",
    "Superquadric",
    "TimeStepWarning",
    "UnknownIndexError",
    "World",
    "__version__",
    "analysis",
    "equivalent_sphere",
    "errors",
    "materials",
    "parse_label",
    "quaternions",
    "study_shape",
    "sweep",
]
