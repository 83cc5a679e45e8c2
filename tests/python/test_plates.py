"""Scenes 4 and 5 (rotating plates) in their quick variants: the sliding angle that theory fixes
for a near-ideal cube."""

import math

import pytest

from dem_shapes.scenes import plate1, plate2


def test_plate1_blocky_sq_slides_at_the_friction_angle(tmp_path):
    res = plate1(labels=["SQ(N10)"], frictions=[0.45], quick=True, progress=False)
    c = res.cases[("SQ(N10)", 0.45)]
    assert c.mode == "slide"
    assert c.critical_angle_deg == pytest.approx(math.degrees(math.atan(0.45)), abs=0.5)
    j, p = res.save(tmp_path)
    assert j.exists() and p.stat().st_size > 10_000


def test_plate2_blocky_sq_slides_off_the_gap_at_arctan_mu_pp():
    res = plate2(labels=["SQ(N10)"], frictions=[0.3, 0.56], quick=True, progress=False)
    for mu in (0.3, 0.56):
        c = res.cases[("SQ(N10)", mu)]
        assert c.moved
        assert c.critical_angle_deg == pytest.approx(math.degrees(math.atan(mu)), abs=2.0), mu
