"""Scenes 2 and 3 (interlocking, sliding) in their quick variants, against what theory fixes."""

import json

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.scenes import interlocking, sliding
from dem_shapes.scenes.interlocking import interlock_case

R = 1e-3


def hertz_static_overlap(force, y1, nu1, y2, nu2, r_eff):
    ystar = 1 / ((1 - nu1**2) / y1 + (1 - nu2**2) / y2)
    return (force / (4 / 3 * ystar * np.sqrt(r_eff))) ** (2 / 3)


@pytest.fixture(scope="module")
def quick_interlocking():
    return interlocking(labels=["SQ(N6)", "MS(8)"], n_x0=5, quick=True, progress=False)


def test_interlocking_is_mirror_symmetric(quick_interlocking):
    for label, dz in quick_interlocking.dz_over_r.items():
        np.testing.assert_allclose(dz, dz[::-1], rtol=0.01, atol=1e-6, err_msg=label)


def test_interlocking_on_a_single_neighbour_is_only_elastic(quick_interlocking):
    # Particle 3 squarely on particle 1: δz is the Hertz static overlap of 3 on 1 plus 1 on the
    # floor (each with the volume-equivalent radius: flat faces hit the curvature cap).
    m = ds.materials.TABLE1
    g_p, g_w, nu = m.shear_modulus_particle, m.shear_modulus_wall, m.poisson
    yp, yw = 2 * g_p * (1 + nu), 2 * g_w * (1 + nu)
    for label in quick_interlocking.dz_over_r:
        shape = ds.study_shape(label)
        mass = m.density * shape.volume
        if label.startswith("SQ"):
            req = (3 * shape.volume / (4 * np.pi)) ** (1 / 3)
            pp, pw = req / 2, req
            elastic = hertz_static_overlap(mass * 9.81, yp, nu, yp, nu, pp) + hertz_static_overlap(
                2 * mass * 9.81, yp, nu, yw, nu, pw
            )
            dz = quick_interlocking.dz_over_r[label]
            assert dz[0] * R == pytest.approx(elastic, rel=0.1), label
        dz = quick_interlocking.dz_over_r[label]
        assert dz[0] < 2e-3 and dz[-1] < 2e-3, label


def test_interlocking_at_the_gap_exceeds_the_elastic_part():
    dz_gap, _, _ = interlock_case(("SQ(N4)", 0.0, 0.1))
    dz_side, _, _ = interlock_case(("SQ(N4)", 1.0, 0.1))
    assert dz_gap > 10 * dz_side  # rounded edges let particle 3 sink into the gap


@pytest.fixture(scope="module")
def quick_sliding():
    return sliding(
        labels=["SQ(N4)", "SQ(N8)", "SQ(N10)"], frictions=[0.3], quick=True, progress=False
    )


def test_sliding_force_on_flat_faces_is_coulomb(quick_sliding):
    for label in ("SQ(N8)", "SQ(N10)"):
        c = quick_sliding.cases[(label, 0.3)]
        flat = (np.abs(c.x_over_r) > 0.3) & (np.abs(c.x_over_r) < 0.8)
        assert flat.sum() > 50
        np.testing.assert_allclose(c.ft_over_mumg[flat], 1.0, atol=0.02, err_msg=label)


def test_sliding_work_tends_to_the_ideal_cube(quick_sliding, tmp_path):
    w4 = quick_sliding.work_ratios[("SQ(N4)", 0.3)]
    w10 = quick_sliding.work_ratios[("SQ(N10)", 0.3)]
    assert abs(w10 - 1) < abs(w4 - 1)
    assert abs(w10 - 1) < 0.01
    j, p = quick_sliding.save(tmp_path)
    doc = json.loads(j.read_text())
    assert doc["results"]["SQ(N10)"]["mu_0.3"]["work_ratio"] == pytest.approx(w10)
    assert p.stat().st_size > 10_000
