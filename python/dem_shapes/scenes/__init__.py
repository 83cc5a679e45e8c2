"""The study's scenes. Each builds its world, runs it with progress, returns its measurements
(numpy arrays and a per-shape table) and can draw the study's figure."""

from .impact import IMPACT_LABELS, ImpactResult, impact
from .interlocking import InterlockingResult, interlocking
from .plates import PlateResult, plate1, plate2
from .sliding import SlidingResult, sliding

SCENES = {
    "impact": impact,
    "interlocking": interlocking,
    "sliding": sliding,
    "plate1": plate1,
    "plate2": plate2,
}

__all__ = [
    "IMPACT_LABELS",
    "SCENES",
    "ImpactResult",
    "InterlockingResult",
    "PlateResult",
    "SlidingResult",
    "impact",
    "interlocking",
    "plate1",
    "plate2",
    "sliding",
]
