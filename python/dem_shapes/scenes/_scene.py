"""The pattern every scene follows.

- A frozen config dataclass (``ImpactConfig``, …, ``SiloConfig``) derived from
  :class:`SceneConfig`: the shapes (``labels``) and every parameter of the run, with the presets
  ``quick()`` and ``study()`` (classmethods; the Jenike cell also has ``half()``). ``variant``
  names the preset a config came from; :meth:`SceneConfig.changed` lists what differs from it.
- A run function (``impact``, …, ``silo``): ``scene(config=None, *, quick=False, processes=…,
  progress=True, **overrides)``, the bulk scenes also ``checkpoint_dir`` and ``resume``.
  Without ``config`` it runs ``Config.quick()`` or ``Config.study()``; ``overrides`` replace
  config fields by name (``labels=["SQ(N4)"]``, ``dt=2e-6``).
- A result dataclass derived from :class:`SceneResult`: ``cases``, ``config`` (the typed config),
  ``wall_seconds``, ``sources`` (the saved runs a combined result was merged from), and
  ``table()``, ``plot(path=None)``, ``save(out_dir)`` (``DIR/SCENE.json`` and ``DIR/SCENE.png``)
  and ``from_json(path)``, which reads back what ``save`` wrote. Every figure says which variant
  it shows, and where a quantity is undefined, why.

The JSON layout: ``scene``, ``layout`` (:data:`LAYOUT`), ``config`` (the config's fields, nothing
else), ``method`` (what the run did, in words), ``results`` (keyed by shape label), ``timing``
and, for a combined result, ``combined_from``. Only files of this layout are read back.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any, ClassVar, Literal, TypeVar

from ..errors import InvalidParameterError
from ..output import fields_dict, load_npz, read_scene, reading, write_json

Variant = Literal["quick", "half", "study"]
"""The presets of a scene config: ``quick`` (small, minutes: what the tests run), ``half``
(the Jenike cell at half size) and ``study`` (the study's sizes)."""

LAYOUT = 2
"""The version of the saved JSON layout that ``from_json`` reads."""

C = TypeVar("C", bound="SceneConfig")
R = TypeVar("R", bound="SceneResult")


def _from_json_value(v: Any) -> Any:
    if isinstance(v, list):
        return tuple(_from_json_value(x) for x in v)
    return v


@dataclass(frozen=True)
class SceneConfig:
    """Base of the scene configs: ``variant`` (the preset it came from) and ``labels`` (the
    shapes, study labels as ``dem_shapes.study_shape`` reads them)."""

    variant: Variant = "study"
    labels: tuple[str, ...] = ()

    SCENE: ClassVar[str] = ""
    NOT_VARIANT: ClassVar[tuple[str, ...]] = ("variant", "labels", "checkpoint_every", "chunk")
    """Fields that select what is run or how it is bookkept, not the variant: a study config
    for one shape is still the study variant."""

    @classmethod
    def quick(cls: type[C]) -> C:
        """The quick variant (small; what the tests run)."""
        raise NotImplementedError

    @classmethod
    def study(cls: type[C]) -> C:
        """The study's variant."""
        raise NotImplementedError

    @classmethod
    def preset(cls: type[C], variant: str) -> C:
        """The preset named ``variant`` (``quick``, ``study``, and ``half`` where there is one)."""
        make = getattr(cls, variant, None) if variant in ("quick", "half", "study") else None
        if make is None:
            raise InvalidParameterError(
                f"variant = {variant!r}: {cls.__name__} has no such preset", parameter="variant"
            )
        return make()  # type: ignore[no-any-return]

    def validate(self) -> None:
        """Raise ``InvalidParameterError`` (naming the field) for a value out of range."""
        if not self.labels:
            raise InvalidParameterError("labels: give at least one shape label", "labels")
        from ..shapes import parse_label

        for lb in self.labels:
            parse_label(lb)

    def with_overrides(self: C, **overrides: Any) -> C:
        """This config with fields replaced by name (lists become tuples); an unknown name
        raises ``InvalidParameterError`` naming it."""
        names = {f.name for f in fields(self)}
        for k in overrides:
            if k not in names:
                raise InvalidParameterError(
                    f"{k}: not a parameter of {type(self).__name__} (its fields: "
                    f"{', '.join(sorted(names))})",
                    parameter=k,
                )
        return replace(self, **{k: _from_json_value(v) for k, v in overrides.items()})

    def changed(self) -> list[str]:
        """The fields that differ from the preset named by ``variant`` (those of
        ``NOT_VARIANT`` aside)."""
        try:
            ref = self.preset(self.variant)
        except (InvalidParameterError, NotImplementedError):
            return []
        out = []
        for f in fields(self):
            if f.name in self.NOT_VARIANT:
                continue
            a, b = getattr(self, f.name), getattr(ref, f.name)
            same = a == b or (
                isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
            )
            if not same:
                out.append(f.name)
        return out

    def variant_note(self) -> str:
        """What a figure says about the variant: "quick variant", "study variant (changed:
        dt)"."""
        ch = self.changed()
        return f"{self.variant} variant" + (f" (changed: {', '.join(ch)})" if ch else "")

    def to_dict(self) -> dict[str, Any]:
        """The fields by name, tuples as lists (the ``config`` of the saved JSON)."""
        return fields_dict(self)

    @classmethod
    def from_dict(cls: type[C], d: Mapping[str, Any]) -> C:
        """The config ``to_dict`` wrote; every field must be there, and nothing else."""
        names = [f.name for f in fields(cls)]
        missing = [n for n in names if n not in d]
        extra = [k for k in d if k not in names]
        if missing or extra:
            raise InvalidParameterError(
                f"config: not a {cls.__name__} of this layout (missing {missing}, unknown {extra})",
                parameter="config",
            )
        return cls(**{n: _from_json_value(d[n]) for n in names})


def resolve(cls: type[C], config: C | None, quick: bool, overrides: Mapping[str, Any]) -> C:
    """The config a run function runs: ``config``, else the quick or study preset, with
    ``overrides`` applied, validated."""
    if config is not None and not isinstance(config, cls):
        raise InvalidParameterError(
            f"config = {type(config).__name__}(...): must be a {cls.__name__}", parameter="config"
        )
    cfg = config if config is not None else (cls.quick() if quick else cls.study())
    if overrides:
        cfg = cfg.with_overrides(**overrides)
    cfg.validate()
    return cfg


@dataclass(frozen=True)
class Source:
    """One saved run a combined result was merged from: its file, config and note (a file's
    free-text ``note``, e.g. what in it is not to be trusted)."""

    file: str
    config: SceneConfig
    note: str | None = None

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"file": self.file, "config": self.config.to_dict()}
        if self.note is not None:
            d["note"] = self.note
        return d


class SceneResult:
    """Base of the scene results (each a dataclass with ``cases``, ``config``, ``wall_seconds``
    and ``sources``): saving, reading back and the figure's notes. A scene's result
    implements ``table``, ``plot``, ``_results_json``, ``_timing_json`` and ``_cases_from``."""

    SCENE: ClassVar[str]
    CONFIG: ClassVar[type[SceneConfig]]
    cases: Any
    config: Any
    wall_seconds: float
    sources: tuple[Source, ...]

    def table(self) -> str:
        raise NotImplementedError

    def plot(self, path: str | Path | None = None) -> Any:
        raise NotImplementedError

    def variant_note(self) -> str:
        """Which variant the figure shows (each merged run's, for a combined result)."""
        if self.sources:
            notes = list(dict.fromkeys(s.config.variant_note() for s in self.sources))
            return "; ".join(notes)
        return str(self.config.variant_note())

    def figure_notes(self, undefined: list[str] | None = None) -> list[str]:
        """The lines under a figure: which variant it shows, then why each quantity it cannot
        show is undefined (``undefined``, one sentence each)."""
        return [self.variant_note(), *dict.fromkeys(undefined or [])]

    def _results_json(self) -> dict[str, Any]:
        raise NotImplementedError

    def _timing_json(self) -> dict[str, Any]:
        raise NotImplementedError

    def _method(self) -> dict[str, str]:
        """What the run did, in words (the JSON's ``method``)."""
        return {}

    def _extra_json(self) -> dict[str, Any]:
        """More top-level entries of the JSON (none by default)."""
        return {}

    def _save_fields(self, out: Path) -> None:
        """Write the scene's fields files beside the JSON (none by default)."""

    def save(self, out_dir: str | Path) -> tuple[Path, Path]:
        """Write ``OUT/SCENE.json`` and ``OUT/SCENE.png`` (and a scene's fields files);
        returns (json path, png path)."""
        out = Path(out_dir)
        extra: dict[str, Any] = {"layout": LAYOUT, "method": self._method()}
        extra |= self._extra_json()
        if self.sources:
            extra["combined_from"] = [s.to_dict() for s in self.sources]
        j = write_json(
            out / f"{self.SCENE}.json",
            self.SCENE,
            self._results_json(),
            self.config.to_dict(),
            self._timing_json(),
            extra,
        )
        self._save_fields(out)
        p = out / f"{self.SCENE}.png"
        self.plot(p)
        return j, p

    @classmethod
    def _cases_from(cls, doc: dict[str, Any], fields_: dict[str, Any]) -> Any:
        raise NotImplementedError

    @classmethod
    def _extra_from(cls, doc: dict[str, Any]) -> dict[str, Any]:
        """More constructor arguments read from the JSON (none by default)."""
        return {}

    @classmethod
    def from_json(cls: type[R], path: str | Path) -> R:
        """A saved ``SCENE.json`` (``save``) read back, with the fields file beside it
        (``SCENE_fields.npz``) where the scene has one and it is there. A file of another
        scene or layout, or one that lacks an entry, raises ``InvalidParameterError`` naming
        the path."""
        p = Path(path)
        with reading(p):
            doc = read_scene(p, cls.SCENE)
            if doc.get("layout") != LAYOUT:
                raise InvalidParameterError(
                    f"path = {str(p)!r}: layout {doc.get('layout')!r}, this version reads "
                    f"layout {LAYOUT} only (save the run again with this version)",
                    parameter="path",
                )
            fields_ = load_npz(p.with_name(f"{p.stem}_fields.npz"))
            config = cls.CONFIG.from_dict(doc["config"])
            sources = tuple(
                Source(s["file"], cls.CONFIG.from_dict(s["config"]), s.get("note"))
                for s in doc.get("combined_from", [])
            )
            return cls(  # type: ignore[call-arg]
                cases=cls._cases_from(doc, fields_),
                config=config,
                wall_seconds=float(doc["timing"]["wall_seconds"]),
                sources=sources,
                **cls._extra_from(doc),
            )


def mark_undefined(ax: Any, x: float, text: str) -> None:
    """Mark at ``x`` on the axis that the value there is undefined: an × at the bottom edge and
    ``text`` beside it."""
    tr = ax.get_xaxis_transform()
    ax.plot([x], [0.04], "x", color="C3", transform=tr, clip_on=False)
    ax.text(x, 0.08, text, transform=tr, fontsize=7, color="C3", rotation=90, va="bottom")
