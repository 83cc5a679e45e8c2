"""The study's eight scenes, all in one pattern (``_scene``): a frozen config with the presets
``quick()`` and ``study()``, a run function, and a result with ``table()``, ``plot()``,
``save()`` and ``from_json()``.

>>> from dem_shapes.scenes import ImpactConfig, impact
>>> res = impact(ImpactConfig.quick())            # or impact(quick=True, labels=["SQ(N4)"])
>>> res.save("results")                            # results/impact.json, results/impact.png
"""

from ._scene import LAYOUT, SceneConfig, SceneResult, Source, Variant
from .impact import IMPACT_LABELS, ImpactCase, ImpactConfig, ImpactResult, impact
from .interlocking import InterlockingConfig, InterlockingResult, interlocking
from .jenike import JenikeCase, JenikeConfig, JenikeResult, jenike
from .plates import (
    Plate1Config,
    Plate1Result,
    Plate2Config,
    Plate2Result,
    PlateConfig,
    PlateResult,
    TiltOutcome,
    plate1,
    plate2,
)
from .repose import ReposeCase, ReposeConfig, ReposeResult, repose
from .silo import SiloBeverloo, SiloCase, SiloConfig, SiloResult, silo
from .sliding import SlidingCase, SlidingConfig, SlidingResult, sliding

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
"""Each scene's run function, by scene name."""

CONFIGS: dict[str, type[SceneConfig]] = {
    "impact": ImpactConfig,
    "interlocking": InterlockingConfig,
    "sliding": SlidingConfig,
    "plate1": Plate1Config,
    "plate2": Plate2Config,
    "repose": ReposeConfig,
    "jenike": JenikeConfig,
    "silo": SiloConfig,
}
"""Each scene's config type, by scene name."""

BULK = ("repose", "jenike", "silo")
"""The scenes that checkpoint and resume."""

__all__ = [
    "BULK",
    "CONFIGS",
    "IMPACT_LABELS",
    "LAYOUT",
    "SCENES",
    "ImpactCase",
    "ImpactConfig",
    "ImpactResult",
    "InterlockingConfig",
    "InterlockingResult",
    "JenikeCase",
    "JenikeConfig",
    "JenikeResult",
    "Plate1Config",
    "Plate1Result",
    "Plate2Config",
    "Plate2Result",
    "PlateConfig",
    "PlateResult",
    "ReposeCase",
    "ReposeConfig",
    "ReposeResult",
    "SceneConfig",
    "SceneResult",
    "SiloBeverloo",
    "SiloCase",
    "SiloConfig",
    "SiloResult",
    "SlidingCase",
    "SlidingConfig",
    "SlidingResult",
    "Source",
    "TiltOutcome",
    "Variant",
    "impact",
    "interlocking",
    "jenike",
    "plate1",
    "plate2",
    "repose",
    "silo",
    "sliding",
]
