"""SQ–SQ and SQ–plane contact against the independent reference (reference_contact.py).

Quick seed set here (CI); the soak is ``python scripts/soak.py --seeds 200``. Run with
``pytest -s`` to see the per-region table (fallback rate, worst errors, max iterations).
"""

from __future__ import annotations

import corpus
import numpy as np
import pytest
import reference_contact as rc
from hypothesis import given, seed, settings
from hypothesis import strategies as st

from dem_shapes import Superquadric, _core

QUICK_SEEDS = 3


@pytest.fixture(scope="module")
def quick_rows():
    return [corpus.evaluate(c) for c in corpus.cases(QUICK_SEEDS)]


def test_every_corpus_case_converges_accurately_or_falls_back_safely(quick_rows):
    print("\n" + corpus.summarise(quick_rows))
    bad = [r for r in quick_rows if r["status"] == "FAIL"]
    assert not bad, bad
    for r in quick_rows:
        assert r["iterations"] <= 120  # documented bound: 60 per solve, warm/cold + rescue polish
        if "analytic_err" in r:  # the reference itself against the exact face–face overlap
            assert r["analytic_err"] < 1e-12


def test_tracked_method_a_step_later_matches_the_reference():
    """The tracked contact method (a Newton correction of last step's point, then chord steps)
    keeps the corpus's tolerances against the independent reference, a step's motion after
    every quick case, and settles most contacts without the full solve: a test that the full
    solve alone could not pass. The exceptions may only be flat contacts (face on face, edge on
    face), where turning one body moves the midway point far along the face and the full solve
    takes over; every other contact takes the short path."""
    rng = np.random.default_rng(7)
    rows = [r for c in corpus.cases(QUICK_SEEDS) if (r := corpus.evaluate_tracked(c, rng))]
    bad = [r for r in rows if r["status"] == "FAIL"]
    assert not bad, bad
    touching = [r for r in rows if r["iterations"] > 0]
    short = [r for r in touching if r["short_path"]]
    assert len(touching) >= 24 and len(short) >= 2 / 3 * len(touching), (len(touching), len(short))
    flat = {"face_parallel", "face_1e-9", "edge_face"}
    assert all(r["short_path"] for r in touching if r["region"] not in flat), touching


@seed(20240601)
@settings(max_examples=15, deadline=None)
@given(
    region=st.sampled_from(corpus.REGIONS),
    case_seed=st.integers(min_value=1000, max_value=10**6),
)
def test_hypothesis_corpus_cases(region, case_seed):
    r = corpus.evaluate(corpus.make_case(region, case_seed))
    assert r["status"] != "FAIL", r


def _plane_case(rng):
    n1, n2 = rng.uniform(2, 20, 2)
    half = tuple(1e-3 * np.array([1.0, *rng.uniform(0.2, 1.0, 2)]))
    q = corpus.random_quat(rng)
    body = rc.Body(half, n1, n2, (0.0, 0.0, 0.0), tuple(q))
    return body


@pytest.mark.parametrize("case_seed", range(6))
def test_sq_plane_contact_matches_the_reference(case_seed):
    rng = np.random.default_rng(case_seed)
    body = _plane_case(rng)
    nw = rng.normal(size=3)
    nw /= np.linalg.norm(nw)
    depth = 1e-3 * rng.choice([1e-9, 1e-6, 1e-3, 0.05, 0.2])
    sq = Superquadric(list(body.half), [body.n1, body.n2])
    # the plane through the support point in direction -n_wall, shifted by the depth
    s = body.R @ np.asarray(sq.support_point(list(body.R.T @ (-nw))))
    point = s + nw * depth
    ref = rc.plane_contact(body, point, nw)
    eng = _core.sq_plane_contact(sq, list(body.pos), list(body.quat), list(point), list(nw))
    assert ref is not None and eng is not None and ref.polished
    r = min(body.half)
    assert abs(eng["overlap"] - ref.overlap) <= 1e-9 * r
    assert rc.angle_between(eng["normal"], ref.normal) <= 1e-12
    assert np.linalg.norm(np.asarray(eng["point"]) - ref.point) <= 1e-6 * r


def _hertz(c):
    """Hertz normal force magnitude k sqrt(R*) δ^1.5 (E* cancels in the continuity ratio)."""
    rs = 1 / (1 / c["radius_a"] + 1 / c["radius_b"])
    return np.sqrt(rs) * c["overlap"] ** 1.5


def test_turning_through_face_edge_corner_changes_the_force_without_jumps():
    """A small SQ(N8) cube turned above a large flat SQ face: face down → edge down (45° about x)
    → corner down (then 35.26° about y). Its height follows the lowest point so that the overlap
    stays ~1e-3 r; in windows of 200 steps of 1e-6 rad around each regime and transition, the
    force increments show no jump: every step changes F by at most 10× the median step plus
    round-off."""
    r, n = 1e-3, 8.0
    cube = Superquadric.cube(r, n)
    plate = Superquadric([10 * r, 10 * r, r], [8.0, 8.0])
    theta_c = np.arctan(1 / np.sqrt(2.0))

    def pose(s):
        q = corpus.q_axis([1, 0, 0], np.pi / 4 * min(s, 1.0))
        if s > 1.0:
            q = corpus.q_mul(corpus.q_axis([0, 1, 0], theta_c * (s - 1.0)), q)
        R = rc.quat_matrix(q)
        low = R @ np.asarray(cube.support_point(list(R.T @ np.array([0, 0, -1.0]))))
        return q, [0.0, 0.0, r - low[2] - 1e-3 * r]

    for s0 in (0.0, 0.5, 1.0, 1.5, 1.999):
        forces = []
        for k in range(200):
            q, pos = pose(s0 + k * 1e-6 / (np.pi / 4))
            c = _core.sq_contact(cube, pos, list(q), plate, [0, 0, 0], [1, 0, 0, 0])
            assert c is not None and not c["fallback"]
            forces.append(_hertz(c))
        f = np.array(forces)
        df = np.abs(np.diff(f))
        assert np.all(np.isfinite(f)) and f.min() > 0
        assert df.max() <= 10 * np.median(df) + 1e-8 * f.max(), (s0, df.max(), np.median(df))
