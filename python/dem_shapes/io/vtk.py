"""ParaView output: VTK XML unstructured grids (.vtu) written by meshio, and the .pvd time-series
index (a few lines of XML, written with xml.etree).

- particles as points (a vertex cell each) carrying velocity, angular velocity, quaternion
  [w, x, y, z], the rotation matrix as a 9-component tensor (ParaView's tensor glyphs),
  shape id and, from the shape objects, half-lengths, blockiness [n1, n2] and kind
  (0 sphere, 1 superquadric, 2 multi-sphere);
- optionally the particles' surfaces as triangle meshes (superquadrics from their parametric
  surface; multi-spheres as their sub-spheres) for small systems;
- the contact network as line cells (centre to centre, or centre to contact point for walls)
  with force vector, force magnitude, normal force and overlap;
- walls as triangle meshes;
- :class:`SeriesWriter` keeps one .pvd per kind of file, rewritten after every frame."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import meshio
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..analysis import _checks
from ..errors import InvalidParameterError
from ..quaternions import matrices as rotation_matrices

KIND_SPHERE, KIND_SUPERQUADRIC, KIND_MULTISPHERE = 0, 1, 2


def _primitives(shape: Any) -> list[tuple[NDArray[np.float64], NDArray[np.float64], float, float]]:
    """(offset, half-lengths, n1, n2) of the superquadrics a shape is made of (body frame)."""
    if hasattr(shape, "centres"):  # multi-sphere
        return [
            (np.asarray(c, dtype=float), np.full(3, float(r)), 2.0, 2.0)
            for c, r in zip(np.asarray(shape.centres), np.asarray(shape.radii), strict=True)
        ]
    if hasattr(shape, "blockiness"):
        n1, n2 = shape.blockiness
        return [(np.zeros(3), np.asarray(shape.half_lengths, dtype=float), n1, n2)]
    if hasattr(shape, "radius"):
        return [(np.zeros(3), np.full(3, float(shape.radius)), 2.0, 2.0)]
    raise InvalidParameterError(f"shapes: {shape!r} is not a Sphere, Superquadric or MultiSphere")


def shape_parameters(shapes: Sequence[Any], shape_ids: ArrayLike) -> dict[str, NDArray[Any]]:
    """Per-particle half_lengths (n, 3), blockiness (n, 2), kind (n,) from the shape objects
    (``shapes[k]`` is shape id k, as ``World.add_shape`` numbers them). Multi-spheres carry
    their bounding-box half extents and blockiness [2, 2]."""
    ids = np.asarray(shape_ids, dtype=np.int64)
    if ids.ndim != 1 or (ids.size and (ids.min() < 0 or ids.max() >= len(shapes))):
        raise InvalidParameterError(
            f"shape_ids must be 1-D indices into shapes (0..{len(shapes) - 1})"
        )
    half = np.zeros((len(shapes), 3))
    blk = np.full((len(shapes), 2), 2.0)
    kind = np.zeros(len(shapes), dtype=np.int64)
    for k, s in enumerate(shapes):
        if hasattr(s, "centres"):
            half[k], kind[k] = s.obb_half_extents, KIND_MULTISPHERE
        elif hasattr(s, "blockiness"):
            half[k], blk[k], kind[k] = s.half_lengths, s.blockiness, KIND_SUPERQUADRIC
        else:
            half[k], kind[k] = _primitives(s)[0][1], KIND_SPHERE
    return {"half_lengths": half[ids], "blockiness": blk[ids], "kind": kind[ids]}


def particles_mesh(
    positions: ArrayLike,
    quaternions: ArrayLike | None = None,
    velocities: ArrayLike | None = None,
    angular_velocities: ArrayLike | None = None,
    shape_ids: ArrayLike | None = None,
    shapes: Sequence[Any] | None = None,
    point_data: Mapping[str, ArrayLike] | None = None,
) -> meshio.Mesh:
    """Particles as points with their data (see the module docstring)."""
    pos = _checks.array("positions", positions, ndim=2, width=3)
    n = pos.shape[0]
    data: dict[str, NDArray[Any]] = {"id": np.arange(n, dtype=np.int64)}
    if quaternions is not None:
        q = _checks.array("quaternions", quaternions, ndim=2, width=4, length=n)
        data["quaternion"] = q
        data["rotation"] = rotation_matrices(q).reshape(n, 9)
    if velocities is not None:
        v = _checks.array("velocities", velocities, ndim=2, width=3, length=n)
        data["velocity"], data["speed"] = v, np.linalg.norm(v, axis=1)
    if angular_velocities is not None:
        data["angular_velocity"] = _checks.array(
            "angular_velocities", angular_velocities, ndim=2, width=3, length=n
        )
    if shape_ids is not None:
        ids = np.asarray(shape_ids, dtype=np.int64)
        if ids.shape != (n,):
            raise InvalidParameterError(f"shape_ids has shape {ids.shape}: must be ({n},)")
        data["shape_id"] = ids
        if shapes is not None:
            data.update(shape_parameters(shapes, ids))
    for name, arr in (point_data or {}).items():
        a = np.asarray(arr)
        if a.shape[:1] != (n,):
            raise InvalidParameterError(f"point_data[{name!r}] must have {n} rows")
        data[name] = a.reshape(n, -1) if a.ndim > 2 else a
    return meshio.Mesh(pos, [("vertex", np.arange(n).reshape(-1, 1))], point_data=data)


def superquadric_surface(
    half_lengths: ArrayLike, blockiness: ArrayLike, resolution: int = 16
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Closed triangle mesh of |x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 = 1 (body frame) from its
    parametric form x = a C(eta)^(2/n1) C(om)^(2/n2), y = b C(eta)^(2/n1) S(om)^(2/n2),
    z = c S(eta)^(2/n1), C(t)^e = sign(cos t)|cos t|^e. ``resolution`` rings pole to pole;
    2 x resolution points per ring. Triangles are oriented outwards."""
    a = _checks.array("half_lengths", half_lengths, ndim=1, length=3)
    n = _checks.array("blockiness", blockiness, ndim=1, length=2)
    if np.any(a <= 0) or np.any(n < 2):
        raise InvalidParameterError("half_lengths must be > 0 and blockiness >= 2")
    nr = _checks.integer("resolution", resolution, 3, 512)
    e1, e2 = 2.0 / n[0], 2.0 / n[1]
    eta = np.linspace(-np.pi / 2, np.pi / 2, nr + 1)[1:-1]
    om = np.linspace(-np.pi, np.pi, 2 * nr, endpoint=False)

    def spow(x: NDArray[np.float64], e: float) -> NDArray[np.float64]:
        return np.sign(x) * np.abs(x) ** e

    ce, se = spow(np.cos(eta), e1)[:, None], spow(np.sin(eta), e1)[:, None]
    co, so = spow(np.cos(om), e2)[None, :], spow(np.sin(om), e2)[None, :]
    ring = np.stack(
        [a[0] * ce * co, a[1] * ce * so, np.broadcast_to(a[2] * se, (eta.size, om.size))], -1
    ).reshape(-1, 3)
    verts = np.vstack([[0.0, 0.0, -a[2]], ring, [0.0, 0.0, a[2]]])
    m = om.size
    k = np.arange(m)
    k1 = (k + 1) % m
    tris = [np.stack([np.zeros(m, dtype=np.int64), 1 + k1, 1 + k], -1)]  # south cap
    for r in range(eta.size - 1):
        lo, hi = 1 + r * m, 1 + (r + 1) * m
        tris.append(np.stack([lo + k, lo + k1, hi + k1], -1))
        tris.append(np.stack([lo + k, hi + k1, hi + k], -1))
    top = 1 + (eta.size - 1) * m
    tris.append(np.stack([top + k, top + k1, np.full(m, verts.shape[0] - 1)], -1))  # north cap
    return verts, np.vstack(tris).astype(np.int64)


def surfaces_mesh(
    positions: ArrayLike,
    quaternions: ArrayLike,
    shape_ids: ArrayLike,
    shapes: Sequence[Any],
    resolution: int = 12,
    velocities: ArrayLike | None = None,
) -> meshio.Mesh:
    """All particles' surfaces in one triangle mesh (world frame), cell data particle id,
    shape id (and speed). Meant for small systems: ~4 resolution^2 triangles per primitive."""
    pos = _checks.array("positions", positions, ndim=2, width=3)
    n = pos.shape[0]
    rot = rotation_matrices(_checks.array("quaternions", quaternions, ndim=2, width=4, length=n))
    ids = np.asarray(shape_ids, dtype=np.int64)
    if ids.shape != (n,) or (n and (ids.min() < 0 or ids.max() >= len(shapes))):
        raise InvalidParameterError(f"shape_ids must be ({n},) indices into shapes")
    speed = None
    if velocities is not None:
        v = _checks.array("velocities", velocities, ndim=2, width=3, length=n)
        speed = np.linalg.norm(v, axis=1)
    all_v, all_t, pid = [], [], []
    offset = 0
    for s in np.unique(ids):
        tv, tt = [], []
        base = 0
        for off, half, n1, n2 in _primitives(shapes[s]):
            v, t = superquadric_surface(half, [n1, n2], resolution)
            tv.append(v + off)
            tt.append(t + base)
            base += v.shape[0]
        tmpl_v, tmpl_t = np.vstack(tv), np.vstack(tt)
        who = np.flatnonzero(ids == s)
        world = np.einsum("pij,vj->pvi", rot[who], tmpl_v) + pos[who, None, :]
        all_v.append(world.reshape(-1, 3))
        shift = offset + base * np.arange(who.size)
        all_t.append((tmpl_t[None, :, :] + shift[:, None, None]).reshape(-1, 3))
        pid.append(np.repeat(who, tmpl_t.shape[0]))
        offset += base * who.size
    p = np.concatenate(pid) if pid else np.zeros(0, dtype=np.int64)
    cell_data: dict[str, list[NDArray[Any]]] = {"id": [p], "shape_id": [ids[p]]}
    if speed is not None:
        cell_data["speed"] = [speed[p]]
    verts = np.vstack(all_v) if all_v else np.zeros((0, 3))
    tris = np.vstack(all_t) if all_t else np.zeros((0, 3), dtype=np.int64)
    return meshio.Mesh(verts, [("triangle", tris)], cell_data=cell_data)


def contacts_mesh(positions: ArrayLike, contacts: Mapping[str, Any]) -> meshio.Mesh:
    """Contact network as line cells: particle centre to centre, or centre to contact point for
    a wall (j = -1). Cell data: force (on i), force_magnitude, normal_force (|f . n|, when
    normals are given), overlap (when given), wall (-1 for particle pairs) and placeholder (0).

    A frame without contacts holds one placeholder cell instead, a zero-length line at the
    first point (placeholder 1, zero force; a point at the origin if there are no particles):
    meshio cannot read a grid without cells (VTK can), and every frame of a series keeps the
    same arrays. Count a frame's contacts as the cells with placeholder 0."""
    pos = _checks.array("positions", positions, ndim=2, width=3)
    n = pos.shape[0]
    i = np.asarray(contacts["i"], dtype=np.int64)
    j = np.asarray(contacts["j"], dtype=np.int64)
    if i.shape != j.shape or np.any((i < 0) | (i >= n)) or np.any((j < -1) | (j >= n)):
        raise InvalidParameterError(
            "contacts i, j must be particle indices (j = -1: wall)", parameter="contacts"
        )
    f = _checks.array("contacts['force']", contacts["force"], ndim=2, width=3, length=i.size)
    wall = j < 0
    extra = np.zeros((0, 3))
    end = j.copy()
    if wall.any():
        pt = _checks.array("contacts['point']", contacts["point"], ndim=2, width=3, length=i.size)
        extra = pt[wall]
        end[wall] = n + np.arange(int(wall.sum()))
    cd: dict[str, NDArray[Any]] = {
        "force": f,
        "force_magnitude": np.linalg.norm(f, axis=1),
        "wall": np.asarray(contacts.get("wall", np.where(wall, 0, -1)), dtype=np.int64),
    }
    if "normal" in contacts:
        nrm = _checks.array(
            "contacts['normal']", contacts["normal"], ndim=2, width=3, length=i.size
        )
        cd["normal_force"] = np.abs(np.einsum("ck,ck->c", f, nrm))
    if "overlap" in contacts:
        cd["overlap"] = _checks.array("contacts['overlap']", contacts["overlap"], length=i.size)
    points = np.vstack([pos, extra])
    lines = np.stack([i, end], -1)
    cd["placeholder"] = np.zeros(i.size, dtype=np.int64)
    if i.size == 0:
        if points.shape[0] == 0:
            points = np.zeros((1, 3))
        lines = np.zeros((1, 2), dtype=np.int64)
        cd = {k: np.zeros((1, *v.shape[1:]), dtype=v.dtype) for k, v in cd.items()}
        cd["wall"][:] = -1
        cd["placeholder"][:] = 1
    return meshio.Mesh(points, [("line", lines)], cell_data={k: [v] for k, v in cd.items()})


def walls_mesh(
    vertices: ArrayLike, triangles: ArrayLike, cell_data: Mapping[str, ArrayLike] | None = None
) -> meshio.Mesh:
    """A wall (or several) as a triangle mesh."""
    v = _checks.array("vertices", vertices, ndim=2, width=3)
    t = np.asarray(triangles, dtype=np.int64)
    if t.ndim != 2 or t.shape[1] != 3 or (t.size and (t.min() < 0 or t.max() >= v.shape[0])):
        raise InvalidParameterError("triangles must be (m, 3) indices into vertices")
    cd = {k: [np.asarray(a)] for k, a in (cell_data or {}).items()}
    for k, a in cd.items():
        if a[0].shape[:1] != (t.shape[0],):
            raise InvalidParameterError(f"cell_data[{k!r}] must have one row per triangle")
    return meshio.Mesh(v, [("triangle", t)], cell_data=cd)


def write(path: str | Path, mesh: meshio.Mesh, binary: bool = True) -> Path:
    """Write ``mesh`` as a VTK XML unstructured grid (.vtu); binary is zlib-compressed base64."""
    p = Path(path)
    if p.suffix != ".vtu":
        raise InvalidParameterError(f"path = {str(p)!r}: must end in .vtu")
    p.parent.mkdir(parents=True, exist_ok=True)
    meshio.write(p, mesh, file_format="vtu", binary=binary)
    return p


def write_pvd(path: str | Path, entries: Sequence[tuple[float, str | Path]]) -> Path:
    """The ParaView collection ``path`` (.pvd) listing (time, file) pairs; files are stored
    relative to the .pvd's folder when they lie inside it."""
    p = Path(path)
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for t, f in entries:
        fp = Path(f)
        try:
            rel = fp.resolve().relative_to(p.parent.resolve())
        except ValueError:
            rel = fp
        ET.SubElement(coll, "DataSet", timestep=repr(float(t)), group="", part="0", file=str(rel))
    p.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(p, xml_declaration=True, encoding="utf-8")
    return p


class SeriesWriter:
    """Writes frames ``DIR/NAME_KIND_00000.vtu`` and keeps ``DIR/NAME_KIND.pvd`` current (one
    .pvd per kind: particles, contacts, walls, surfaces, ...)."""

    def __init__(self, directory: str | Path, name: str = "dem", binary: bool = True) -> None:
        self.directory = Path(directory)
        self.name = name
        self.binary = binary
        self.entries: dict[str, list[tuple[float, Path]]] = {}

    def add(self, time: float, kind: str, mesh: meshio.Mesh) -> Path:
        t = float(time)
        if not np.isfinite(t):
            raise InvalidParameterError(f"time = {time!r}: must be finite")
        frames = self.entries.setdefault(kind, [])
        if frames and t <= frames[-1][0]:
            raise InvalidParameterError(
                f"time = {t}: must be after the last frame ({frames[-1][0]})"
            )
        f = write(self.directory / f"{self.name}_{kind}_{len(frames):05d}.vtu", mesh, self.binary)
        frames.append((t, f))
        write_pvd(self.pvd(kind), frames)
        return f

    def pvd(self, kind: str) -> Path:
        return self.directory / f"{self.name}_{kind}.pvd"
