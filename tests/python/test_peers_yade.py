"""Multi-spheres against Yade's clumps, and the one-contact model that explains their rebounds.

A clump of n sub-contacts loaded together acts as one Hertz contact damped at ζ sqrt(n m_d / M),
m_d the mass each code damps a sub-contact with (the engine: the clump's M; Yade: the member's).
The model is checked against closed forms and the engine here; against Yade where a ``yade``
executable is on PATH (skipped otherwise)."""

import math
from pathlib import Path

import numpy as np
import pytest

from dem_shapes.bench import peers, peers_yade
from dem_shapes.errors import InvalidParameterError
from dem_shapes.scenes.impact import impact_case

SCRIPTS = Path(__file__).resolve().parents[2] / "benches" / "peers" / "yade"
needs_yade = pytest.mark.skipif(peers_yade.find_yade() is None, reason="no yade on PATH")


def test_tsuji_ratio_gives_its_restitution_for_one_hertz_contact():
    # Tsuji's rule is exact for the Hertz law with attraction kept: e back for every e
    for e in (0.15, 0.5, 0.9):
        z = peers_yade.tsuji_damping_ratio(e)
        assert abs(peers_yade.hertz_impact(z).rebound - e) < 1e-8
        assert abs(peers_yade.restitution_for_tsuji_ratio(z) - e) < 1e-12
    # undamped: elastic, and the clamp changes nothing
    assert abs(peers_yade.hertz_impact(0.0, attraction=False).rebound - 1) < 1e-8
    # clamping the force at zero raises the rebound at a given ratio; the clamped law needs
    # more damping for the same e
    z = peers_yade.tsuji_damping_ratio(0.5)
    assert peers_yade.hertz_impact(z, attraction=False).rebound > 0.5
    assert peers_yade.no_attraction_damping_ratio(0.5) > z


def test_hertz_duration_matches_the_undamped_closed_form():
    # Hertz: t_c = 2.9432 (15 m / 16 E* sqrt(R))^(2/5) v^(-1/5), with k_no = 4/3 E* sqrt(R)
    d = peers_yade.hertz_impact(0.0).duration
    m, k_no, v = 2.0, 3.0, 0.5
    t_c = 2.9432 * (15 * m / (12 * k_no)) ** 0.4 * v**-0.2
    assert abs(peers_yade.contact_duration(d, m, k_no, v) / t_c - 1) < 1e-4


@pytest.mark.parametrize("label", ["MS(8)", "MS(27)"])
def test_engine_clump_rebound_follows_clump_mass_damping(label):
    # the engine damps each of the k² face contacts with the clump's mass: ζ_eff = k ζ
    p = peers_yade.predict_rebound(label)
    k = round(p.contacts**0.5)
    assert (
        p.contacts == k * k and abs(p.zeta_ours - k * peers_yade.tsuji_damping_ratio(0.5)) < 1e-12
    )
    assert abs(impact_case(label).rebound_ratio - p.ours.rebound) < peers_yade.REBOUND_TOLERANCE


def test_member_mass_restitution_damps_as_a_member():
    # e' scales the Tsuji ratio by sqrt(m_member / M): for MS(8), M = 8 m_member exactly
    e2 = peers_yade.member_mass_restitution("MS(8)", 0.5)
    ratio = peers_yade.tsuji_damping_ratio(e2) / peers_yade.tsuji_damping_ratio(0.5)
    assert abs(ratio - math.sqrt(1 / 8)) < 1e-12


def test_packing_measures_of_a_cubic_lattice():
    # touching spheres on a simple cubic lattice: solid fraction π/6 in the core
    r = 0.5e-3
    n = 24
    g = (np.arange(n) + 0.5) * 2 * r
    x, y, z = np.meshgrid(g, g, g, indexing="ij")
    members = np.stack([x, y, z], -1).reshape(-1, 1, 3)
    m = peers_yade.packing_measures(members, r, n * 2 * r, pairs=0)
    assert abs(m.bed_height - n * 2 * r) < 1e-12
    assert abs((1 - m.porosity) - math.pi / 6) < 5e-3


def test_bad_input_is_refused(tmp_path):
    with pytest.raises(InvalidParameterError) as e:
        peers_yade.predict_rebound("SQ(N4)")
    assert e.value.parameter == "label"
    with pytest.raises(InvalidParameterError) as e:
        peers_yade.tsuji_damping_ratio(0.0)
    assert e.value.parameter == "restitution"
    with pytest.raises(InvalidParameterError) as e:
        peers_yade.find_scripts(tmp_path)
    assert e.value.parameter == "decks"
    with pytest.raises(InvalidParameterError) as e:
        peers_yade.run_yade(SCRIPTS / "ms_impact.py", {}, tmp_path, "x.json", 1, "no-such-yade")
    assert e.value.parameter == "binary"
    with pytest.raises(InvalidParameterError) as e:
        peers_yade.packing_fill("MS(8)", (4, 3, 2))
    assert e.value.parameter == "dims"


@needs_yade
def test_yade_clump_rebound_follows_member_mass_damping(tmp_path):
    c = peers.compare("ms_impact", decks=SCRIPTS, workdir=tmp_path)
    by = {(m.name, m.columns): m for m in c.metrics}
    for lb in peers_yade.MS_LABELS:
        p = peers_yade.predict_rebound(lb)
        yade = by[(f"{lb} rebound", None)].theirs
        ours = by[(f"{lb} rebound", None)].ours
        # Yade damps with the member's mass, without attraction: its prediction, not e
        assert abs(yade - p.yade.rebound) < peers_yade.REBOUND_TOLERANCE, c.table()
        # the engine with member-mass damping lands on its own law's prediction
        om = by[(f"{lb} rebound, member-mass damping", (peers_yade.OURS_MEMBER, "1D model"))]
        assert abs(om.ours - p.ours_member_mass.rebound) < peers_yade.REBOUND_TOLERANCE
        # damping with member masses makes the clump bouncier than e, with the clump's duller
        assert ours < 0.5 < yade
    assert c.agrees, c.table()


@needs_yade
def test_yade_and_engine_beds_settle_alike(tmp_path):
    c = peers.compare(
        "ms_packing",
        decks=SCRIPTS,
        workdir=tmp_path,
        dims=(4, 4, 4),
        settle_time=0.15,
        member_damping=False,
    )
    by = {m.name: m for m in c.metrics}
    # at rest the walls carry the bed's weight, in both codes (the bed's mean vertical
    # acceleration is then within 2 % of g: a kinetic-energy bound at one instant is not a test of
    # rest, a fill's late creep or a small collapse lifts it by orders)
    load = by["walls' vertical load / weight"]
    assert abs(load.ours - 1) < 0.02 and abs(load.theirs - 1) < 0.02, c.table()
    # the same fill settles to beds alike: single fills of this 64-clump bed scatter by about
    # ±3 % in bed height and porosity (seeds 1-5 in the engine alone), so within 8 %
    assert abs(by["bed height"].difference) < 0.08, c.table()
    assert abs(by["porosity of the core"].difference) < 0.08, c.table()
