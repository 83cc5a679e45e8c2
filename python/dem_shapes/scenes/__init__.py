"""The study's scenes. Each builds its world, runs it with progress, returns its measurements
(numpy arrays and a per-shape table) and can draw the study's figure."""

from .impact import IMPACT_LABELS, ImpactResult, impact
from .interlocking import InterlockingResult, interlocking
from .jenike import JenikeResult, jenike
from .repose import ReposeResult, repose
from .silo import SiloResult, silo
from .sliding import SlidingResult, sliding

SCENES = {
    "impact": impact,
    "interlocking": interlocking,
    "sliding": sliding,
    "repose": repose,
    "jenike": jenike,
    "silo": silo,
}

__all__ = [
    "IMPACT_LABELS",
    "SCENES",
    "ImpactResult",
    "InterlockingResult",
    "JenikeResult",
    "ReposeResult",
    "SiloResult",
    "SlidingResult",
    "impact",
    "interlocking",
    "jenike",
    "repose",
    "silo",
    "sliding",
]
