"""The study's shapes by label: ``sphere``, ``SQ(N4)``, ``MS(27)``, ``MS(64) hollow``.

``sphere`` is the sphere of diameter = edge (SQ(N2)), the sphere of every scene. The cost
bench's baseline is another particle, the sphere of the cube's volume, and has its own label
(``bench.cost.BASELINE``, ``sphere_volume_equivalent``)."""

from __future__ import annotations

import math
import re

from ._core import MultiSphere, Sphere, Superquadric
from .errors import InvalidParameterError

EDGE = 2e-3
"""Cube edge d of every particle in the study (m)."""

_SQ = re.compile(r"^SQ\(N(\d+(?:\.\d+)?)\)$")
_MS = re.compile(r"^MS\((\d+)\)( hollow)?$")


def parse_label(label: str) -> tuple[str, float, bool]:
    """('sphere'|'sq'|'ms', parameter, hollow) for a study label; 'MS(27) adv' is MS(27)."""
    base = label.removesuffix(" adv")
    if base == "sphere":
        return "sphere", 0.0, False
    m = _SQ.match(base)
    if m:
        return "sq", float(m.group(1)), False
    m = _MS.match(base)
    if m:
        n = int(m.group(1))
        k = round(n ** (1 / 3))
        if k**3 != n:
            raise InvalidParameterError(f"label = {label!r}: MS(n) needs n = k³ (8, 27, 64, ...)")
        return "ms", float(k), bool(m.group(2))
    raise InvalidParameterError(
        f"label = {label!r} is out of range: must be 'sphere', 'SQ(N<n>)' or 'MS(<k³>)' [' adv']"
    )


def equivalent_sphere(shape: Sphere | Superquadric | MultiSphere) -> Sphere:
    """The sphere of the same volume as ``shape``."""
    return Sphere((3 * shape.volume / (4 * math.pi)) ** (1 / 3))


def study_shape(label: str, edge: float = EDGE) -> Sphere | Superquadric | MultiSphere:
    """The shape a study label names, for cube edge ``edge``. ``sphere`` is the sphere of
    diameter ``edge`` (SQ(N2)), not the volume-equivalent one (``equivalent_sphere``)."""
    kind, p, hollow = parse_label(label)
    if kind == "sphere":
        return Sphere(edge / 2)
    if kind == "sq":
        return Superquadric.cube(edge / 2, p)
    return MultiSphere.cube(int(p), edge, hollow)


def lowest_extent(shape: Sphere | Superquadric | MultiSphere) -> float:
    """Distance from the centre to the lowest point in the reference orientation."""
    if isinstance(shape, Sphere):
        return shape.radius
    return shape.obb_half_extents[2]
