"""Coarse-grained continuum fields from particle data (Goldhirsch 2010; Weinhart et al. 2012),
docs/scenes.md "Coarse-graining". Vectorised numpy; no per-particle Python loops.

With a kernel phi of width w, on the nodes r of a regular grid:
- density       rho(r) = sum_i m_i phi(r - r_i)
- momentum      p(r)   = sum_i m_i v_i phi(r - r_i), velocity V = p / rho (0 where rho = 0)
- kinetic stress  sigma_k = -sum_i m_i v'_i v'_i phi(r - r_i), v'_i = v_i - V(r),
  computed exactly as -(sum_i m_i v_i v_i phi - p p / rho)
- contact stress  sigma_c = -sum_contacts f_i (x) b ∫_0^1 phi(r - r_i + s b) ds, f_i the force on
  particle i, b = r_i - r_j the branch vector (each pair once); for a wall contact b = r_i - x_c,
  x_c the contact point (the line runs from the centre to the contact point). The line integral
  is Gauss-Legendre with ``quadrature`` nodes.
The stress is the Cauchy stress (tension positive): a packing under a lid has sigma_zz < 0, and
-sigma_zz is the vertical pressure.

Averaging over a homogeneous direction: a grid spanning only some world axes (``dims``, e.g.
(0, 2) for x-z) uses the kernel of that dimension on the projected positions and divides by the
extent ``depth`` of the averaged direction(s): this is the y-average of the 3-D field over a
depth holding all the particles (for the Gaussian, the 2-D kernel is the 3-D one integrated
over y, up to the cut-off). Time averaging: pass several snapshots; rho, p, sum m v v and
sigma_c are averaged, then V = <p> / <rho> and the kinetic stress holds the fluctuations about
that time-averaged velocity."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from ..errors import InvalidParameterError
from . import _checks
from .kernels import Kernel, KernelName, make_kernel

_PAIR_CHUNK = 300_000  # candidate (source, node) pairs per chunk (measured fastest of 0.3M-2M)


@dataclass(frozen=True)
class Grid:
    """Regular grid of nodes along the world axes ``dims`` (e.g. (0, 1, 2) or (0, 2))."""

    axes: tuple[NDArray[np.float64], ...]
    dims: tuple[int, ...]
    depth: float = 1.0  # extent of the averaged direction(s); 1 for a full 3-D grid

    @classmethod
    def regular(
        cls,
        lower: Sequence[float],
        upper: Sequence[float],
        shape: Sequence[int],
        dims: Sequence[int] = (0, 1, 2),
        depth: float | None = None,
    ) -> Grid:
        """Nodes from ``lower`` to ``upper`` (inclusive), ``shape`` nodes per axis."""
        dims_t = tuple(int(d) for d in dims)
        if len(set(dims_t)) != len(dims_t) or not dims_t or any(d not in (0, 1, 2) for d in dims_t):
            raise InvalidParameterError(f"dims = {dims!r}: must be distinct axes among 0, 1, 2")
        if not (len(lower) == len(upper) == len(shape) == len(dims_t)):
            raise InvalidParameterError(
                "lower, upper, shape must have one entry per grid axis", parameter="shape"
            )
        axes = []
        for k, (lo, hi, n) in enumerate(zip(lower, upper, shape, strict=True)):
            nk = _checks.integer(f"shape[{k}]", n, 2)
            if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
                raise InvalidParameterError(f"upper[{k}] must be finite and above lower[{k}]")
            axes.append(np.linspace(float(lo), float(hi), nk))
        if len(dims_t) == 3:
            dep = 1.0
        elif depth is None:
            raise InvalidParameterError(
                "depth (> 0) must be given for a grid averaged over a direction"
            )
        else:
            dep = _checks.positive("depth", depth)
        return cls(tuple(axes), dims_t, dep)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.size for a in self.axes)

    @property
    def spacing(self) -> NDArray[np.float64]:
        return np.array([a[1] - a[0] for a in self.axes])

    @property
    def cell_volume(self) -> float:
        """Volume a node stands for: prod(spacing) x depth (for integrals of the fields)."""
        return float(np.prod(self.spacing) * self.depth)

    def nodes(self) -> NDArray[np.float64]:
        """Node coordinates (shape..., n_dims)."""
        return np.stack(np.meshgrid(*self.axes, indexing="ij"), axis=-1)


def _stencil(grid: Grid, radius: float) -> NDArray[np.int64]:
    """Node offsets that can lie within ``radius`` of a point whose nearest node is offset 0."""
    h = grid.spacing
    reach = np.ceil(radius / h).astype(np.int64) + 1
    offs = np.stack(
        np.meshgrid(*[np.arange(-r, r + 1) for r in reach], indexing="ij"), axis=-1
    ).reshape(-1, h.size)
    gap = np.maximum(np.abs(offs) * h - 0.5 * h, 0.0)  # |delta_k| <= h_k / 2
    return offs[np.einsum("sk,sk->s", gap, gap) < radius**2]


def _smooth(
    grid: Grid,
    kernel: Kernel,
    pts: NDArray[np.float64],
    values: NDArray[np.float64],
    discrete: bool = False,
) -> NDArray[np.float64]:
    """sum_a values_a phi(r - x_a) on the nodes: (n_nodes, n_columns), divided by the depth.

    ``discrete``: each source's weights are divided by their own node sum x prod(spacing) over
    its whole stencil (nodes off the grid included), so on the node lattice every source
    integrates to exactly 1 instead of to the kernel's analytic integral.

    Per chunk of sources, the (source, stencil offset) distances are computed densely; the
    pairs within the support form a sparse (node x source) matrix in CSC form directly (the
    sources come out sorted), which multiplies all value columns in one pass."""
    h = grid.spacing
    x0 = np.array([a[0] for a in grid.axes])
    shape = np.array(grid.shape)
    n_nodes = int(np.prod(shape))
    offs = _stencil(grid, kernel.radius)
    n_off = offs.shape[0]
    strides = np.array([int(np.prod(shape[k + 1 :])) for k in range(shape.size)])
    off_flat = offs @ strides
    off_h = offs * h
    r2 = kernel.radius**2
    lo_reach = -offs.min(axis=0)
    hi_reach = offs.max(axis=0)
    out = np.zeros((n_nodes, values.shape[1]))
    chunk = max(1, _PAIR_CHUNK // n_off)
    base_all = np.rint((pts - x0) / h).astype(np.int64)
    # sources whose whole stencil lies on the grid need no bounds checks: do them apart
    interior = np.all((base_all - lo_reach >= 0) & (base_all + hi_reach < shape), axis=1)
    for group in (np.flatnonzero(interior), np.flatnonzero(~interior)):
        for s in range(0, group.size, chunk):
            g = group[s : s + chunk]
            p, base = pts[g], base_all[g]
            delta = p - (x0 + base * h)
            d2 = (off_h[None, :, 0] - delta[:, 0, None]) ** 2
            for k in range(1, h.size):
                d2 += (off_h[None, :, k] - delta[:, k, None]) ** 2
            ok = d2 < r2
            if discrete:  # the kernel on the whole stencil, once: its sum and the weights
                phi = np.where(ok, kernel.of_squared(np.where(ok, d2, 0.0)), 0.0)
                tot = phi.sum(axis=1) * float(np.prod(h))
                scale = np.divide(1.0, tot, out=np.zeros_like(tot), where=tot > 0)
            if not interior[g[0]]:
                for k in range(h.size):
                    idx = base[:, k, None] + offs[None, :, k]
                    ok &= (idx >= 0) & (idx < shape[k])
            sel = np.flatnonzero(ok)
            src = sel // n_off
            node = (base @ strides)[src] + off_flat[sel - src * n_off]
            if discrete:
                wgt = phi.ravel()[sel] * scale[src]
            else:
                wgt = kernel.of_squared(d2.ravel()[sel])
            indptr = np.concatenate([[0], np.cumsum(np.bincount(src, minlength=g.size))])
            w = sparse.csc_matrix((wgt, node, indptr), shape=(n_nodes, g.size))
            out += w @ values[g]
    return out / grid.depth


@dataclass(frozen=True)
class Snapshot:
    """One output frame: particle centres, velocities, masses and (optionally) the contacts as
    ``World.contacts()`` gives them (keys i, j (-1 for a wall), point, force (on i))."""

    positions: NDArray[np.float64]
    velocities: NDArray[np.float64]
    masses: NDArray[np.float64]
    contacts: Mapping[str, Any] | None = None

    @classmethod
    def from_world(cls, world: Any, with_contacts: bool = True) -> Snapshot:
        return cls(
            np.asarray(world.positions),
            np.asarray(world.velocities),
            np.asarray(world.masses),
            world.contacts() if with_contacts else None,
        )


@dataclass
class CoarseFields:
    """Fields on ``grid.shape`` nodes; vectors (..., 3), tensors (..., 3, 3)."""

    grid: Grid
    kernel: Kernel
    density: NDArray[np.float64]
    momentum: NDArray[np.float64]
    velocity: NDArray[np.float64]
    kinetic_stress: NDArray[np.float64]
    contact_stress: NDArray[np.float64]
    n_snapshots: int
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def stress(self) -> NDArray[np.float64]:
        return self.kinetic_stress + self.contact_stress

    def solid_fraction(self, particle_density: float) -> NDArray[np.float64]:
        """rho / rho_particle (local porosity is 1 minus this)."""
        return self.density / _checks.positive("particle_density", particle_density)

    def total_mass(self) -> float:
        """Integral of the density over the grid (node sum x cell volume)."""
        return float(self.density.sum() * self.grid.cell_volume)


def _branch_sources(
    pos: NDArray[np.float64],
    contacts: Mapping[str, Any],
    nq: int,
    period: NDArray[np.float64] | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Quadrature points along every branch and their values -w_q f (x) b, (n_c nq, 9)."""
    n = pos.shape[0]
    i = np.asarray(contacts["i"], dtype=np.int64)
    j = np.asarray(contacts["j"], dtype=np.int64)
    f = _checks.array("contacts['force']", contacts["force"], ndim=2, width=3, length=i.size)
    if i.size == 0:
        return np.zeros((0, 3)), np.zeros((0, 9))
    if np.any((i < 0) | (i >= n)) or np.any(j >= n) or np.any(j < -1):
        raise InvalidParameterError(
            "contacts i, j must be particle indices (j = -1: wall)", parameter="contacts"
        )
    end = np.empty((i.size, 3))
    part = j >= 0
    end[part] = pos[j[part]]
    if not np.all(part):
        pt = _checks.array("contacts['point']", contacts["point"], ndim=2, width=3, length=i.size)
        end[~part] = pt[~part]
    ri = pos[i]
    b = ri - end
    if period is not None:  # minimum image along the periodic axes (period 0: not periodic)
        per = period > 0
        b[:, per] -= period[per] * np.rint(b[:, per] / period[per])
    s, wq = np.polynomial.legendre.leggauss(nq)
    s, wq = 0.5 * (s + 1), 0.5 * wq
    qp = ri[:, None, :] - s[None, :, None] * b[:, None, :]  # (n_c, nq, 3)
    fb = -(f[:, :, None] * b[:, None, :]).reshape(-1, 1, 9)  # -f (x) b
    vals = fb * wq[None, :, None]
    return qp.reshape(-1, 3), vals.reshape(-1, 9)


def coarse_grain(
    grid: Grid,
    snapshots: Snapshot | Iterable[Snapshot],
    kernel: KernelName | Kernel = "gaussian",
    width: float | None = None,
    cutoff: float = 3.0,
    quadrature: int = 4,
    periodic: Sequence[float | None] | None = None,
    normalise: Literal["discrete", "analytic"] = "discrete",
) -> CoarseFields:
    """Coarse-grain one or several (time-averaged) snapshots on ``grid``. ``kernel``:
    "gaussian" or "lucy" with ``width`` (and ``cutoff`` x width for the Gaussian), or a
    :class:`Kernel` of the grid's dimension. ``periodic``: the box length along each world axis
    that is periodic (None for the others); branch vectors then take the minimum image, and along
    a periodic axis that is a grid axis the kernel wraps (every source also acts through its
    images at ± the period). A periodic axis the grid averages over (y in the silo) needs no
    wrapping: the depth integral already holds all of it. ``normalise``: "discrete" (default)
    scales each source (particle or quadrature point) so that its node sum x cell size is
    exactly 1, so the density integrates to the mass on the grid exactly (to rounding) whatever
    the spacing; "analytic" keeps the kernel's continuum normalisation (the node sum then
    converges to the mass as the spacing shrinks: ~1e-5 relative for the Gaussian cut at 3 w at
    h = w / 3, whose jump at the cut-off makes the node sum converge slowly)."""
    snaps = [snapshots] if isinstance(snapshots, Snapshot) else list(snapshots)
    if not snaps:
        raise InvalidParameterError("snapshots must hold at least one Snapshot")
    dim = len(grid.dims)
    if isinstance(kernel, Kernel):
        kern = kernel
        if kern.dim != dim:
            raise InvalidParameterError(f"kernel has dim {kern.dim}: the grid needs dim {dim}")
    else:
        if width is None:
            raise InvalidParameterError("width (> 0) must be given with a kernel name")
        kern = make_kernel(kernel, width, dim, cutoff)
    nq = _checks.integer("quadrature", quadrature, 1, 64)
    discrete = _checks.choice("normalise", normalise, ("discrete", "analytic")) == "discrete"
    cols = list(grid.dims)
    period = None
    if periodic is not None:
        if len(periodic) != 3:
            raise InvalidParameterError("periodic must give one entry (length or None) per axis")
        period = np.array(
            [
                0.0 if L is None else _checks.positive(f"periodic[{k}]", L)
                for k, L in enumerate(periodic)
            ]
        )
    wrap = [] if period is None else [k for k, c in enumerate(cols) if period[c] > 0]

    def smooth(pts: NDArray[np.float64], vals: NDArray[np.float64]) -> NDArray[np.float64]:
        for k in wrap:
            shift = np.zeros(len(cols))
            shift[k] = period[cols[k]]  # type: ignore[index]
            pts = np.concatenate([pts, pts + shift, pts - shift])
            vals = np.concatenate([vals, vals, vals])
        return _smooth(grid, kern, pts, vals, discrete)

    n_nodes = int(np.prod(grid.shape))
    acc = np.zeros((n_nodes, 1 + 3 + 9))
    sc = np.zeros((n_nodes, 9))
    for snap in snaps:
        pos = _checks.array("positions", snap.positions, ndim=2, width=3)
        n = pos.shape[0]
        vel = _checks.array("velocities", snap.velocities, ndim=2, width=3, length=n)
        m = _checks.array("masses", snap.masses, ndim=1, length=n)
        vv = (vel[:, :, None] * vel[:, None, :]).reshape(n, 9)
        vals = np.concatenate([m[:, None], m[:, None] * vel, m[:, None] * vv], axis=1)
        acc += smooth(pos[:, cols], vals)
        if snap.contacts is not None:
            qp, qv = _branch_sources(pos, snap.contacts, nq, period)
            if qp.shape[0]:
                sc += smooth(qp[:, cols], qv)
    acc /= len(snaps)
    sc /= len(snaps)
    rho = acc[:, 0]
    p = acc[:, 1:4]
    filled = rho > 0
    vel_f = np.zeros_like(p)
    vel_f[filled] = p[filled] / rho[filled, None]
    kin = -acc[:, 4:].reshape(-1, 3, 3)
    kin[filled] += p[filled, :, None] * vel_f[filled, None, :]
    shp = grid.shape
    return CoarseFields(
        grid=grid,
        kernel=kern,
        density=rho.reshape(shp),
        momentum=p.reshape(*shp, 3),
        velocity=vel_f.reshape(*shp, 3),
        kinetic_stress=kin.reshape(*shp, 3, 3),
        contact_stress=sc.reshape(*shp, 3, 3),
        n_snapshots=len(snaps),
    )


def particle_average(
    grid: Grid,
    positions: NDArray[np.float64],
    masses: NDArray[np.float64],
    values: NDArray[np.float64],
    kernel: KernelName | Kernel = "gaussian",
    width: float | None = None,
    cutoff: float = 3.0,
) -> NDArray[np.float64]:
    """Mass-weighted coarse-grained field of a per-particle quantity q_i (n,) or (n, k), e.g. the
    cumulative rotation |theta_i|: sum m_i q_i phi / sum m_i phi (0 where no particle reaches)."""
    pos = _checks.array("positions", positions, ndim=2, width=3)
    m = _checks.array("masses", masses, ndim=1, length=pos.shape[0])
    q = _checks.array("values", values, length=pos.shape[0])
    q2 = q.reshape(pos.shape[0], -1)
    if isinstance(kernel, Kernel):
        kern = kernel
    else:
        if width is None:
            raise InvalidParameterError("width (> 0) must be given with a kernel name")
        kern = make_kernel(kernel, width, len(grid.dims), cutoff)
    if kern.dim != len(grid.dims):
        raise InvalidParameterError(f"kernel has dim {kern.dim}: the grid needs {len(grid.dims)}")
    sums = _smooth(grid, kern, pos[:, list(grid.dims)], np.c_[m, m[:, None] * q2])
    rho = sums[:, 0]
    out = np.zeros((rho.size, q2.shape[1]))
    filled = rho > 0
    out[filled] = sums[filled, 1:] / rho[filled, None]
    return out.reshape(*grid.shape, *q.shape[1:])
