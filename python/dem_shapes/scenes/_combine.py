"""``dem-shapes combine SCENE FILE ...``: saved runs of one scene read back and drawn together.
The study-size runs are made one shape per process (``scripts/full_run.py``, resumed in
pieces), so the study's figures across shapes (heap profiles and angle against shape, τ(D) and
Φ_p against shape, discharge curves) come from their files."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from ..errors import InvalidParameterError
from ..output import read_json
from ._scene import SceneResult, Source
from .impact import ImpactResult
from .interlocking import InterlockingResult
from .jenike import JenikeResult
from .plates import Plate1Result, Plate2Result
from .repose import ReposeResult
from .silo import SiloResult
from .sliding import SlidingResult

RESULTS: dict[str, type[SceneResult]] = {
    "impact": ImpactResult,
    "interlocking": InterlockingResult,
    "sliding": SlidingResult,
    "plate1": Plate1Result,
    "plate2": Plate2Result,
    "repose": ReposeResult,
    "jenike": JenikeResult,
    "silo": SiloResult,
}
"""Each scene's result type, by scene name."""

COMBINABLE = ("repose", "jenike", "silo")
"""The scenes whose runs are made apart and combined (the bulk scenes)."""


def combine(scene: str, paths: list[str | Path], out_dir: str | Path) -> tuple[Any, Path, Path]:
    """Read each saved ``SCENE.json`` in ``paths``, merge their cases (a case, e.g. one shape
    and packing, may come from one file only) and save the result to ``out_dir`` with the
    scene's figure. Returns (result, json path, png path). The merged result's ``config`` is
    the first file's with every file's shapes; ``sources`` lists each file with its own
    configuration and note; ``wall_seconds`` is the files' sum. Each case keeps its own run's
    wall time: a repose cost panel divides by a sphere case's if one of the files has one,
    which is a cost ratio only if those runs had the machine to themselves alike."""
    if scene not in COMBINABLE:
        raise InvalidParameterError(
            f"scene = {scene!r}: must be one of {list(COMBINABLE)}", parameter="scene"
        )
    if not paths:
        raise InvalidParameterError("paths: give at least one saved SCENE.json")
    target = (Path(out_dir) / f"{scene}.json").resolve()
    for p in paths:
        if Path(p).resolve() == target:
            raise InvalidParameterError(
                f"out_dir = {str(out_dir)!r}: would overwrite the input {str(p)!r}; "
                "write the combination elsewhere"
            )
    cls = RESULTS[scene]
    parts = [cls.from_json(p) for p in paths]
    cases: dict[Any, Any] = {}
    origin: dict[Any, str] = {}
    for p, r in zip(paths, parts, strict=True):
        for k, c in r.cases.items():
            if k in cases:
                raise InvalidParameterError(f"paths: case {k} is in both {origin[k]} and {p}")
            cases[k] = c
            origin[k] = str(p)
    # Each file's own configuration and note (a note may say what in the file is not to be
    # trusted: it goes with its cases).
    sources: list[Source] = []
    for p, r in zip(paths, parts, strict=True):
        if r.sources:  # an earlier combination: its own sources, not the combination's file
            sources.extend(r.sources)
        else:
            sources.append(Source(str(p), r.config, read_json(Path(p)).get("note")))
    labels = tuple(dict.fromkeys(lb for r in parts for lb in r.config.labels))
    merged: Any = replace(
        parts[0],  # type: ignore[type-var]
        cases=cases,
        config=replace(parts[0].config, labels=labels),
        wall_seconds=sum(r.wall_seconds for r in parts),
        sources=tuple(sources),
    )
    if isinstance(merged, SiloResult):
        merged.beverloo = {k: v for r in parts for k, v in r.beverloo.items()}  # type: ignore[attr-defined]
    j, png = merged.save(out_dir)
    return merged, j, png
