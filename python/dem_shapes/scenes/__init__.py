"""The study's scenes. Each builds its world, runs it with progress, returns its measurements
(numpy arrays and a per-shape table) and can draw the study's figure."""

from .impact import IMPACT_LABELS, ImpactResult, impact
from .interlocking import InterlockingResult, interlocking
from .sliding import SlidingResult, sliding

SCENES = {"impact": impact, "interlocking": interlocking, "sliding": sliding}

__all__ = [
    "IMPACT_LABELS",
    "SCENES",
    "ImpactResult",
    "InterlockingResult",
    "SlidingResult",
    "impact",
    "interlocking",
    "sliding",
]
