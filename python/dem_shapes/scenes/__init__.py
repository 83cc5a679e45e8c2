"""The study's scenes. Each builds its world, runs it with progress, returns its measurements
(numpy arrays and a per-shape table) and can draw the study's figure."""

from .impact import IMPACT_LABELS, ImpactResult, impact
from .interlocking import InterlockingResult, interlocking
from .jenike import JenikeResult, jenike
from .plates import PlateResult, plate1, plate2
from .repose import ReposeResult, repose
from .silo import SiloResult, silo
from .sliding import SlidingResult, sliding

SCENES = {
    "impact": impact,
    "interlocking": interlocking,
    "sliding": sliding,
    "plate1": plate1,
    "plate2": plate2,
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
    "PlateResult",
    "ReposeResult",
    "SiloResult",
    "SlidingResult",
    "impact",
    "interlocking",
    "jenike",
    "plate1",
    "plate2",
    "repose",
    "silo",
    "sliding",
]
