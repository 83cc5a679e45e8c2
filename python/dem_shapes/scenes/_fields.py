"""Coarse-grained fields of the bulk scenes (analysis.md "Coarse-graining"): the silo's σ_xx,
σ_zz and solid fraction on an x–z grid averaged over the periodic depth (the study's Fig. 28),
and the Jenike cell's porosity, horizontal stress and contact-force network in its vertical
mid-section y = 0 (Figs. 19 and 25).

Each field set is one snapshot (not the 0.5 s time average of analysis.md: in the discharging
silo the state at a given discharged fraction is transient, and the shear cell's snapshot is taken
at the end of shear), with Lucy's kernel of width ``width`` (default 1.5 d, inside d < w < 2d).
Stresses are Cauchy (tension positive); the plots show the pressures −σ_xx and −σ_zz.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..analysis import Grid, Snapshot, coarse_grain

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class FieldSpec:
    """Where and how to coarse-grain: the x and z extent, the node spacing, the kernel width
    and the particles' material density (for the solid fraction)."""

    x_range: tuple[float, float]
    z_range: tuple[float, float]
    spacing: float
    width: float
    particle_density: float

    def counts(self) -> tuple[int, int]:
        return tuple(  # type: ignore[return-value]
            max(2, int(round((hi - lo) / self.spacing)) + 1)
            for lo, hi in (self.x_range, self.z_range)
        )


def depth_averaged(
    w: Any,
    spec: FieldSpec,
    depth: float,
    periodic: tuple[float | None, float | None, float | None] | None = None,
) -> dict[str, F64]:
    """σ_xx, σ_zz and solid fraction on the x–z grid, averaged over the y extent ``depth``."""
    (x0, x1), (z0, z1) = spec.x_range, spec.z_range
    g = Grid.regular((x0, z0), (x1, z1), spec.counts(), (0, 2), depth)
    f = coarse_grain(g, Snapshot.from_world(w), "lucy", width=spec.width, periodic=periodic)
    s = f.stress
    return {
        "x": g.axes[0],
        "z": g.axes[1],
        "sigma_xx": s[..., 0, 0],
        "sigma_zz": s[..., 2, 2],
        "solid_fraction": f.solid_fraction(spec.particle_density),
    }


def mid_section(w: Any, spec: FieldSpec, band: float) -> dict[str, F64]:
    """Porosity, σ_xx and σ_zz in the vertical plane y = 0 (a 3-D grid's middle y layer), and the
    contact-force network of the contacts whose two centres lie within ``band`` of the plane."""
    (x0, x1), (z0, z1), h = spec.x_range, spec.z_range, spec.spacing
    nx, nz = spec.counts()
    g = Grid.regular((x0, -h, z0), (x1, h, z1), (nx, 3, nz))
    snap = Snapshot.from_world(w)
    f = coarse_grain(g, snap, "lucy", width=spec.width)
    c = snap.contacts or {}
    i = np.asarray(c.get("i", []), dtype=np.int64)
    j = np.asarray(c.get("j", []), dtype=np.int64)
    pos = snap.positions
    part = j >= 0
    i, j = i[part], j[part]
    force = np.linalg.norm(np.asarray(c.get("force", np.zeros((0, 3))))[part], axis=1)
    near = (np.abs(pos[i, 1]) < band) & (np.abs(pos[j, 1]) < band)
    return {
        "x": g.axes[0],
        "z": g.axes[2],
        "porosity": 1.0 - f.solid_fraction(spec.particle_density)[:, 1, :],
        "sigma_xx": f.stress[:, 1, :, 0, 0],
        "sigma_zz": f.stress[:, 1, :, 2, 2],
        "chain_a": pos[i[near]][:, [0, 2]],
        "chain_b": pos[j[near]][:, [0, 2]],
        "chain_force": force[near],
    }


def draw_field(ax: Any, fields: dict[str, F64], key: str, title: str, scale: float = 1.0) -> Any:
    """An x–z colour map of ``fields[key] × scale`` (mm axes)."""
    x, z = fields["x"] * 1e3, fields["z"] * 1e3
    im = ax.pcolormesh(x, z, (fields[key] * scale).T, shading="auto")
    ax.set(xlabel="x (mm)", ylabel="z (mm)", title=title, aspect="equal")
    ax.figure.colorbar(im, ax=ax, shrink=0.8)
    return im


def draw_network(ax: Any, fields: dict[str, F64], title: str) -> None:
    """The contact-force network: one line per contact, width ∝ force (mm axes)."""
    from matplotlib.collections import LineCollection

    f = fields["chain_force"]
    if f.size:
        segs = np.stack([fields["chain_a"], fields["chain_b"]], axis=1) * 1e3
        lw = 0.3 + 3.0 * f / f.max()
        ax.add_collection(LineCollection(list(segs), linewidths=lw, colors="k"))
        ax.autoscale()
    ax.set(xlabel="x (mm)", ylabel="z (mm)", title=title, aspect="equal")
