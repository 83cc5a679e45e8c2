"""Porosity, cumulative rotation and shear strength against hand-computable cases."""

import numpy as np
import pytest

from dem_shapes.analysis import (
    cumulative_rotation,
    distribution,
    porosity,
    porosity_from_lid,
    relative_change_percent,
    shear_strength,
    shear_stress,
)
from dem_shapes.errors import InvalidParameterError


def test_porosity_of_a_simple_cubic_packing():
    # n^3 spheres of diameter d in a cube of edge n d: phi = 1 - pi / 6
    d, n = 2e-3, 5
    vols = np.full(n**3, np.pi / 6 * d**3)
    phi = porosity_from_lid(vols, area=(n * d) ** 2, lid_height=n * d)
    assert phi == pytest.approx(1 - np.pi / 6, rel=1e-12)


def test_porosity_time_series_and_change():
    vp = 0.6
    lid = np.array([1.0, 0.98, 0.95])
    phi = porosity_from_lid([0.25, 0.35], area=1.0, lid_height=lid)
    np.testing.assert_allclose(phi, 1 - vp / lid)
    # 0.4 -> 0.36842...: -7.894736842 % by hand
    assert relative_change_percent(phi[0], phi[1]) == pytest.approx(
        (1 - 0.6 / 0.98 - 0.4) / 0.4 * 100, rel=1e-12
    )
    assert porosity(0.5, 2.0) == 0.75


def test_porosity_bad_input():
    with pytest.raises(InvalidParameterError, match="particle_volume"):
        porosity(2.0, 1.0)
    with pytest.raises(InvalidParameterError, match="lid_height"):
        porosity_from_lid([1.0], area=1.0, lid_height=0.5, base_height=1.0)
    with pytest.raises(InvalidParameterError, match="area"):
        porosity_from_lid([1.0], area=-1.0, lid_height=1.0)
    with pytest.raises(InvalidParameterError, match="initial"):
        relative_change_percent(0.0, 0.3)


def test_cumulative_rotation_constant_and_linear_spin():
    t = np.linspace(0, 2.0, 41)
    w = np.zeros((t.size, 3, 3))
    w[:, 0, 2] = 2 * np.pi  # one turn per second about z
    w[:, 1, 0] = 4 * np.pi * t  # omega = 4 pi t about x: theta = t^2 turns (trapezoid is exact)
    w[:, 2, :] = [np.pi, -np.pi, 0.0]
    th = cumulative_rotation(t, w)
    np.testing.assert_allclose(th[:, 0, 2], t, atol=1e-12)
    np.testing.assert_allclose(th[:, 1, 0], t**2, rtol=1e-3, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(th[-1, 2]), np.sqrt(2) * 0.5 * 2.0)
    assert np.all(th[0] == 0)


def test_cumulative_rotation_trapezoid_exact_for_piecewise_linear():
    t = np.array([0.0, 1.0, 3.0])
    w = np.zeros((3, 1, 3))
    w[:, 0, 1] = [0.0, 2.0, 0.0]  # area = 1 + 2 = 3 rad
    assert cumulative_rotation(t, w)[-1, 0, 1] == pytest.approx(3 / (2 * np.pi), rel=1e-14)


def test_rotation_bad_input():
    with pytest.raises(InvalidParameterError, match="increasing"):
        cumulative_rotation([0, 1, 1], np.zeros((3, 2, 3)))
    with pytest.raises(InvalidParameterError, match="angular_velocities"):
        cumulative_rotation([0, 1], np.zeros((3, 2, 3)))


def test_distribution_shares():
    v = np.array([0.05, 0.15, 0.15, 0.25, 0.95])
    d = distribution(v, bins=np.linspace(0, 1, 11))
    np.testing.assert_array_equal(d.counts[:3], [1, 2, 1])
    assert d.share.sum() == pytest.approx(1.0)
    assert d.cumulative[2] == pytest.approx(0.8)
    assert d.cumulative[-1] == pytest.approx(1.0)
    d2 = distribution(v, bins=5)
    assert d2.edges[0] == 0 and d2.edges[-1] == pytest.approx(0.95)
    assert d2.counts.sum() == v.size


def test_shear_strength_hand_case():
    area = 0.05**2 * np.pi
    sigma_n = 10e3
    disp = np.linspace(0, 6e-3, 61)
    # tau rises to 7 kPa at 1.5 mm then relaxes to 5 kPa
    tau = np.where(disp < 1.5e-3, 7e3 * disp / 1.5e-3, 5e3 + 2e3 * np.exp(-(disp - 1.5e-3) / 5e-4))
    force = tau * area
    t = shear_stress(force, area)
    np.testing.assert_allclose(t, tau)
    s = shear_strength(disp, t, sigma_n, tail=0.1)
    assert s.tau_max == pytest.approx(7e3)
    assert s.displacement_at_peak == pytest.approx(1.5e-3)
    assert s.peak_friction_angle_deg == pytest.approx(np.degrees(np.arctan(0.7)))
    # the last 10 % (D >= 5.4 mm): 5 kPa + a tail below 2e3 exp(-7.8) = 0.8 Pa
    assert s.residual == pytest.approx(5e3, abs=1.0)
    assert shear_strength(disp, t, sigma_n, tail=0).residual == t[-1]


def test_shear_bad_input():
    with pytest.raises(InvalidParameterError, match="normal_stress"):
        shear_strength([0, 1], [0, 1], 0.0)
    with pytest.raises(InvalidParameterError, match="tau"):
        shear_strength([0, 1], [0, 1, 2], 1.0)
