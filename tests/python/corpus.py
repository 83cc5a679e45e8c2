"""The hard-case corpus for SQ–SQ contact: seeded cases by region (plain module for the tests and
``scripts/soak.py``). Each case is two reference bodies; the engine is queried through
``dem_shapes._core.sq_contact`` and compared with ``reference_contact.contact``.

Placement: B is put along a direction u from A at the touching distance s0 (from the reference's
common scale factor, see ``reference_contact.common_scale``) minus the wanted penetration, so
that the overlap spans grazing (1e-9 r) to deep (0.2 r), r the smaller body's smallest half-length.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import reference_contact as rc

R = 1e-3
REGIONS = [
    "face_parallel",
    "face_1e-9",
    "edge_face",
    "edge_edge",
    "corner_face",
    "corner_corner",
    "blocky_n1ne2",
    "aspect_1to5",
    "size_10",
    "grazing",
    "deep",
    "random",
]
DEPTHS = [1e-9, 1e-6, 1e-3, 0.05, 0.2]


@dataclass
class Case:
    region: str
    seed: int
    a: rc.Body
    b: rc.Body
    depth: float  # wanted penetration / r (approximate)
    analytic_overlap: float | None = None  # exact overlap where the geometry gives it

    @property
    def r(self) -> float:
        return min(self.a.scale, self.b.scale)


def q_axis(axis: object, angle: float) -> np.ndarray:
    ax = np.asarray(axis, dtype=float)
    ax = ax / np.linalg.norm(ax)
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * ax])


def q_mul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return np.array(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ]
    )


def random_quat(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


EDGE_DOWN = q_axis([1, 0, 0], np.pi / 4)  # an edge (along x) points along -z and +z
CORNER_UP = q_mul(q_axis([1, 1, 0], np.arctan(np.sqrt(2.0))), np.array([1.0, 0, 0, 0]))


def _corner_to(u: np.ndarray) -> np.ndarray:
    """A rotation taking the body diagonal (1,1,1)/sqrt(3) to the unit vector u."""
    d = np.ones(3) / np.sqrt(3.0)
    ax = np.cross(d, u)
    s = np.linalg.norm(ax)
    if s < 1e-15:
        return np.array([1.0, 0, 0, 0]) if d @ u > 0 else q_axis([1, -1, 0], np.pi)
    return q_axis(ax, np.arctan2(s, d @ u))


def _place(
    a: rc.Body, hb: tuple, n1b: float, n2b: float, qb: np.ndarray, u: np.ndarray, depth: float
) -> rc.Body:
    """B along u from A at the touching distance minus depth × r."""
    probe_dist = a.scale + min(hb)
    probe = rc.Body(hb, n1b, n2b, tuple(a.p + probe_dist * u), tuple(qb))
    s0 = probe_dist / rc.common_scale(a, probe)
    r = min(a.scale, min(hb))
    return rc.Body(hb, n1b, n2b, tuple(a.p + (s0 - depth * r) * u), tuple(qb))


def make_case(region: str, seed: int) -> Case:
    rng = np.random.default_rng([hash_region(region), seed])
    depth = float(rng.choice(DEPTHS))
    n = float(rng.choice([2, 3, 4, 6, 8, 10, 14, 20]))
    cube = (R, R, R)
    ident = np.array([1.0, 0, 0, 0])
    z = np.array([0.0, 0.0, 1.0])
    if region in ("face_parallel", "face_1e-9"):
        n = float(rng.choice([4, 6, 8, 10, 14, 20]))
        q = random_quat(rng) if seed % 2 else ident
        a = rc.Body(cube, n, n, (0.0, 0.0, 0.0), tuple(q))
        qb = q if region == "face_parallel" else q_mul(q, q_axis([1, 0.3, 0], 1e-9))
        u = rc.quat_matrix(q) @ z
        s = 2 * R - depth * R
        b = rc.Body(cube, n, n, tuple(s * u), tuple(qb))
        exact = depth * R if region == "face_parallel" else None
        return Case(region, seed, a, b, depth, exact)
    if region in ("edge_face", "edge_edge", "corner_face", "corner_corner"):
        n = float(rng.choice([4, 6, 8, 10, 14, 20]))
        jitter = q_axis(rng.normal(size=3), 1e-3 * rng.uniform()) if seed % 2 else ident
        feat_a = EDGE_DOWN if region.startswith("edge") else _corner_to(z)
        if region.endswith("face"):
            feat_b = ident
        elif region == "edge_edge":
            feat_b = q_mul(q_axis([0, 0, 1], np.pi / 2), EDGE_DOWN)
        else:
            feat_b = _corner_to(-z)
        a = rc.Body(cube, n, n, (0.0, 0.0, 0.0), tuple(q_mul(jitter, feat_a)))
        b = _place(a, cube, n, n, feat_b, z, depth)
        return Case(region, seed, a, b, depth)
    if region == "blocky_n1ne2":
        na = rng.uniform(2, 20, 2)
        nb = rng.uniform(2, 20, 2)
        a = rc.Body(cube, na[0], na[1], (0.0, 0.0, 0.0), tuple(random_quat(rng)))
        u = rng.normal(size=3)
        b = _place(a, cube, nb[0], nb[1], random_quat(rng), u / np.linalg.norm(u), depth)
        return Case(region, seed, a, b, depth)
    if region == "aspect_1to5":
        ha = tuple(R * np.array([1.0, *rng.uniform(0.2, 1.0, 2)]))
        hb = tuple(R * np.array([rng.uniform(0.2, 1.0), 1.0, rng.uniform(0.2, 1.0)]))
        na, nb = rng.choice([2, 4, 8, 12], 2)
        a = rc.Body(ha, float(na), float(na), (0.0, 0.0, 0.0), tuple(random_quat(rng)))
        u = rng.normal(size=3)
        b = _place(a, hb, float(nb), float(nb), random_quat(rng), u / np.linalg.norm(u), depth)
        return Case(region, seed, a, b, depth)
    if region == "size_10":
        k = float(rng.choice([0.1, 0.2, 5.0, 10.0]))
        a = rc.Body(cube, n, n, (0.0, 0.0, 0.0), tuple(random_quat(rng)))
        u = rng.normal(size=3)
        hb = (k * R, k * R, k * R)
        nb = float(rng.choice([2, 4, 8, 12]))
        b = _place(a, hb, nb, nb, random_quat(rng), u / np.linalg.norm(u), depth)
        return Case(region, seed, a, b, depth)
    # grazing, deep, random: random orientations and blockiness
    depth = {"grazing": 1e-9, "deep": 0.2}.get(region, depth)
    nb = float(rng.choice([2, 3, 4, 6, 8, 10, 14, 20]))
    a = rc.Body(cube, n, n, (0.0, 0.0, 0.0), tuple(random_quat(rng)))
    u = rng.normal(size=3)
    b = _place(a, cube, nb, nb, random_quat(rng), u / np.linalg.norm(u), depth)
    return Case(region, seed, a, b, depth)


def hash_region(region: str) -> int:
    return sum((i + 1) * ord(c) for i, c in enumerate(region))


def cases(seeds_per_region: int, first_seed: int = 0) -> Iterator[Case]:
    for region in REGIONS:
        for s in range(first_seed, first_seed + seeds_per_region):
            yield make_case(region, s)


OVERLAP_TOL = 1e-6  # × r
ANGLE_TOL = 1e-6  # rad


def engine_contact(c: Case, **kw: object) -> dict | None:
    from dem_shapes import Superquadric, _core

    sa = Superquadric(list(c.a.half), [c.a.n1, c.a.n2])
    sb = Superquadric(list(c.b.half), [c.b.n1, c.b.n2])
    return _core.sq_contact(
        sa, list(c.a.pos), list(c.a.quat), sb, list(c.b.pos), list(c.b.quat), **kw
    )


def evaluate(c: Case, spec_gap: bool = False, **engine_kw: object) -> dict:
    """Engine vs reference for one case: errors (overlap in units of r, normal in rad) and the
    status 'ok' (converged and within tolerance), 'fallback' (flagged, safe) or 'FAIL'.
    ``engine_kw`` go to the engine's query (a warm start and contact method, say)."""
    ref = rc.contact(c.a, c.b)
    eng = engine_contact(c, **engine_kw)
    out: dict = {"region": c.region, "seed": c.seed, "depth": c.depth}
    ref_ov = ref.overlap if ref is not None else 0.0
    if c.analytic_overlap is not None:
        out["analytic_err"] = abs(ref_ov - c.analytic_overlap) / c.r
    if eng is None:
        out.update(
            overlap_err=ref_ov / c.r, angle_err=0.0, iterations=0, fallback=False, short_path=False
        )
        out["status"] = "ok" if ref_ov <= OVERLAP_TOL * c.r else "FAIL"
        out["why"] = "engine: no contact"
        return out
    n = np.asarray(eng["normal"])
    vals = [*eng["point"], *eng["normal"], eng["overlap"], eng["radius_a"], eng["radius_b"]]
    finite = bool(np.all(np.isfinite(vals)))
    directed = float(n @ (c.b.p - c.a.p)) > 0
    out["iterations"] = eng["iterations"]
    out["fallback"] = eng["fallback"]
    out["short_path"] = eng["short_path"]
    if ref is None:
        out.update(overlap_err=eng["overlap"] / c.r, angle_err=0.0)
    else:
        out["overlap_err"] = abs(eng["overlap"] - ref.overlap) / c.r
        out["angle_err"] = rc.angle_between(n, ref.normal)
        out["point_err"] = float(np.linalg.norm(np.asarray(eng["point"]) - ref.point)) / c.r
        out["ref_polished"] = ref.polished
        if spec_gap and c.a.n1 != c.b.n1:
            spec = rc.contact(c.a, c.b, level="f")
            if spec is not None:
                out["spec_overlap_gap"] = abs(spec.overlap - ref.overlap) / c.r
                out["spec_angle_gap"] = rc.angle_between(spec.normal, ref.normal)
    safe = finite and directed and eng["overlap"] > 0
    accurate = out["overlap_err"] <= OVERLAP_TOL and out["angle_err"] <= ANGLE_TOL
    if not safe:
        out["status"] = "FAIL"
        out["why"] = f"finite={finite} directed={directed} overlap={eng['overlap']:.3e}"
    elif eng["converged"] and accurate:
        out["status"] = "ok"
    elif eng["fallback"] and eng["overlap"] <= 2 * max(ref_ov, c.r * 1e-6) + 1e-3 * c.r:
        out["status"] = "fallback"
    else:
        out["status"] = "FAIL"
        out["why"] = "converged but outside tolerance" if eng["converged"] else "bad fallback"
    return out


def summarise(rows: list[dict]) -> str:
    """Per region: cases, fallback rate, worst overlap / normal errors, max iterations."""
    lines = [
        f"{'region':<15}{'cases':>6}{'fallback':>9}{'FAIL':>5}{'max |dδ|/r':>12}"
        f"{'max angle':>11}{'max it':>7}"
    ]
    for region in REGIONS:
        rr = [r for r in rows if r["region"] == region]
        if not rr:
            continue
        fb = sum(r["status"] == "fallback" for r in rr)
        bad = sum(r["status"] == "FAIL" for r in rr)
        conv = [r for r in rr if r["status"] == "ok"]
        wo = max((r["overlap_err"] for r in conv), default=0.0)
        wa = max((r["angle_err"] for r in conv), default=0.0)
        it = max(r["iterations"] for r in rr)
        lines.append(
            f"{region:<15}{len(rr):>6}{fb / len(rr):>9.1%}{bad:>5}{wo:>12.2e}{wa:>11.2e}{it:>7}"
        )
    gaps = [r for r in rows if "spec_overlap_gap" in r]
    if gaps:
        lines.append(
            f"n1_A != n1_B: engine (gauge) vs spec (f) midway definition, max gap "
            f"{max(r['spec_overlap_gap'] for r in gaps):.2e} r, "
            f"{max(r['spec_angle_gap'] for r in gaps):.2e} rad over {len(gaps)} cases"
        )
    return "\n".join(lines)


# One step of a bed: B moves by up to 1e-3 r and turns by up to 1e-3 rad relative to A (a
# particle at 0.1 m/s with dt = 1e-5 s moves 1e-6 m, a thousandth of a 1 mm particle).
STEP_MOVE = 1e-3
STEP_TURN = 1e-3


def stepped(c: Case, rng: np.random.Generator) -> Case:
    """The case a step later: B moved and turned by one step's worth (random direction)."""
    d = rng.normal(size=3)
    d *= rng.uniform(0, STEP_MOVE) * c.r / np.linalg.norm(d)
    q = q_mul(q_axis(rng.normal(size=3), rng.uniform(0, STEP_TURN)), np.asarray(c.b.quat))
    b = rc.Body(c.b.half, c.b.n1, c.b.n2, tuple(c.b.p + d), tuple(q))
    return Case(c.region, c.seed, c.a, b, c.depth)


def evaluate_tracked(c: Case, rng: np.random.Generator) -> dict | None:
    """The tracked contact method on the case a step after `c`: the engine's solution at `c`
    (cold, full solve) is the warm start, as a world would carry it (the midway point in A's body
    frame, and λ), and the result at the stepped pose is compared with the reference there.
    None when the start pose has no converged contact to carry."""
    e0 = engine_contact(c)
    if e0 is None or not e0["converged"]:
        return None
    warm = c.a.R.T @ (np.asarray(e0["midway"]) - c.a.p)
    out = evaluate(
        stepped(c, rng),
        warm_point=list(warm),
        warm_lambda=e0["lambda"],
        method="tracked",
    )
    return out
