"""The sphere variants of scenes 1, 4, 6, 7 and 8 against LIGGGHTS-PUBLIC, an independent code:
the two must agree (impact rebound within 0.2 %, plate I critical angle within 0.2°, the quick
funnel's heap, the quick Jenike cell and the quick silo within their fills' scatter). Skipped
where no ``liggghts`` executable is on PATH."""

from pathlib import Path

import pytest

from dem_shapes.bench import peers
from dem_shapes.errors import InvalidParameterError

DECKS = Path(__file__).resolve().parents[2] / "benches" / "peers" / "liggghts"
needs_liggghts = pytest.mark.skipif(
    peers.find_liggghts() is None, reason="no liggghts executable on PATH"
)


@needs_liggghts
def test_impact_rebound_agrees_with_liggghts(tmp_path):
    c = peers.compare("impact", decks=DECKS, workdir=tmp_path)
    rebound = c.metrics[0]
    assert rebound.name == "rebound ratio"
    assert abs(rebound.ours / rebound.theirs - 1) < 2e-3, c.table()
    assert c.agrees, c.table()
    # both series run from first contact to separation, over the same steps
    ours, theirs = c.curves["velocity"][peers.OURS], c.curves["velocity"][peers.LIGGGHTS]
    assert ours.y.size == theirs.y.size
    assert c.timing[peers.LIGGGHTS].steps > 0 and c.timing[peers.OURS].steps > 0


@needs_liggghts
def test_plate1_critical_angle_agrees_with_liggghts(tmp_path):
    c = peers.compare("plate1", decks=DECKS, workdir=tmp_path, margin_deg=1.0, past_deg=0.5)
    angle = c.metrics[0]
    assert abs(angle.ours - angle.theirs) < 0.2, c.table()
    # a locked sphere slides at arctan mu_pw, past it by the detection's lag only
    assert 24.23 < angle.theirs < 24.23 + 0.4, c.table()


@needs_liggghts
def test_small_jenike_agrees_with_liggghts_within_its_scatter(tmp_path):
    """The quick Jenike cell with spheres in both codes, from the same three fills, the engine at
    LIGGGHTS's fixed dt. The fills are the same: their porosity at D = 0 and the sample's
    particle count agree within 2 %. One fill's mean τ scatters by 15-20 % from seed to seed in
    either code (this cell holds about 280 spheres), so each code's mean over three scatters by
    about 10 % and their difference by about 14 %: they must agree within 30 %, two standard
    deviations, which a wrong law (a friction or stiffness off by a factor) would not. The
    comparison to 3 %, at the study's size, is the benchmark in the gallery."""
    c = peers.compare(
        "jenike", decks=DECKS, workdir=tmp_path, seeds=(1, 2, 3), overrides={"time_step": "fixed"}
    )
    by = {m.name: m for m in c.metrics}
    for name in ("porosity at D = 0", "particles in the sample"):
        m = by[name]
        assert abs(m.ours / m.theirs - 1) < 0.02, c.table()
    tau = next(m for m in c.metrics if m.name.startswith("mean tau"))
    assert tau.theirs > 0 and abs(tau.ours / tau.theirs - 1) < 0.30, c.table()


@needs_liggghts
def test_small_heap_agrees_with_liggghts_within_its_scatter(tmp_path):
    """The quick funnel (300 spheres) in both codes from the same two fills, both with LIGGGHTS's
    form of the rolling resistance (without one, spheres roll flat and no heap stands). Both
    empty the funnel and build a heap that comes to rest; one fill's angle scatters by 3-5° from
    seed to seed, so two seeds' means must agree within 8° (two standard deviations of their
    difference). The comparison to 1°, at the study's size, is the benchmark in the gallery."""
    c = peers.compare("repose", decks=DECKS, workdir=tmp_path, seeds=(1, 2), rolling="cdt_liggghts")
    by = {m.name.split(" (")[0]: m for m in c.metrics}
    n = c.parameters["particles_filled"][0]
    for code in ("ours", "theirs"):
        assert getattr(by["particles left in the funnel"], code) == 0, c.table()
        assert getattr(by["particles on the heap"], code) >= 0.95 * n, c.table()
    angle = by["angle of repose"]
    assert 15 < angle.theirs < 40 and 15 < angle.ours < 40, c.table()
    assert abs(angle.ours - angle.theirs) < 8.0, c.table()


@needs_liggghts
def test_small_silo_flow_agrees_with_liggghts_within_its_scatter(tmp_path):
    """The quick silo (about 470 spheres over an 8 mm slot, periodic in y) in both codes from
    the same two fills at the same fixed dt. The fills are the same: the bed at the opening
    agrees within 2 %. One fill's steady flow rate scatters by up to 10 % from seed to seed, so
    two seeds' means must agree within 20 %, which a wrong friction or a leaking floor would
    not. The comparison to 3 %, at the study's size, is the benchmark in the gallery."""
    c = peers.compare("silo", decks=DECKS, workdir=tmp_path, seeds=(1, 2))
    by = {m.name.split(",")[0].split(" (")[0]: m for m in c.metrics}
    opened = by["mass at the opening"]
    assert abs(opened.ours / opened.theirs - 1) < 0.02, c.table()
    rate = by["steady flow rate"]
    assert rate.theirs > 0 and abs(rate.ours / rate.theirs - 1) < 0.20, c.table()
    # both discharged the bed down to the stop fraction
    for curve in c.curves["discharge"].values():
        assert curve.y[-1] >= 0.8 * opened.theirs, c.table()


@needs_liggghts
def test_saved_comparison_has_both_codes(tmp_path):
    c = peers.compare("impact", decks=DECKS, workdir=tmp_path)
    j, p = c.save(tmp_path / "out")
    assert j.is_file() and p.is_file()
    assert "LIGGGHTS" in c.table() and "dem_shapes" in c.table()


def test_unknown_case_and_bad_decks_are_refused(tmp_path):
    with pytest.raises(InvalidParameterError) as e:
        peers.find_decks(tmp_path)
    assert e.value.parameter == "decks"
    with pytest.raises(InvalidParameterError) as e:
        peers.compare("no_such_case", decks=DECKS)  # type: ignore[arg-type]
    assert e.value.parameter == "case"
    with pytest.raises(InvalidParameterError) as e:
        peers.run_liggghts(DECKS / "in.impact", {}, tmp_path, binary="no-such-liggghts-binary")
    assert e.value.parameter == "binary"
