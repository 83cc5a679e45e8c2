"""Porosity, cumulative rotation and shear strength against hand-computable cases."""

import warnings

import numpy as np
import pytest

import dem_shapes as ds
from dem_shapes.analysis import (
    cumulative_rotation,
    cumulative_rotation_from_orientations,
    distribution,
    porosity,
    porosity_from_lid,
    relative_change_percent,
    rotation_increments,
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


def _quat_about_z(phi):
    """(w, x, y, z) of a turn by phi (rad) about z."""
    phi = np.asarray(phi, dtype=float)
    return np.stack([np.cos(phi / 2), 0 * phi, 0 * phi, np.sin(phi / 2)], axis=-1)


def test_rotation_from_orientations_does_not_alias_a_rattling_spin():
    # phi(t) = Omega t + A sin(2 pi f t): a steady turn with a fast rattle that the outputs
    # (every 0.01 s, 7.3 rattles between two of them) do not resolve. The exact integral of
    # omega = phi' is phi(t) itself.
    big_omega, amp, f = 3.0, 0.05, 730.0
    t = np.arange(0, 101) * 0.01
    phi = big_omega * t + amp * np.sin(2 * np.pi * f * t)
    q = _quat_about_z(phi)[:, None, :]
    th = cumulative_rotation_from_orientations(q)
    np.testing.assert_allclose(th[:, 0, 2] * 2 * np.pi, phi, atol=1e-12)
    np.testing.assert_allclose(th[:, 0, :2], 0.0, atol=1e-15)
    # the trapezoid of the sampled omega is off by far more than the rattle's amplitude
    w = np.zeros((t.size, 1, 3))
    w[:, 0, 2] = big_omega + amp * 2 * np.pi * f * np.cos(2 * np.pi * f * t)
    err = np.abs(cumulative_rotation(t, w)[:, 0, 2] * 2 * np.pi - phi).max()
    assert err > 10 * amp


def test_rotation_increments_are_world_frame_and_signed():
    c = np.cos(np.pi / 8)
    q0 = np.array([[c, np.sin(np.pi / 8), 0, 0]])  # 45 deg about x
    dz = np.array([[np.cos(0.1), 0, 0, np.sin(0.1)]])  # 0.2 rad about world z
    # q1 = dz * q0 (Hamilton product, w x y z)
    w1, v1 = dz[0, 0], dz[0, 1:]
    w0, v0 = q0[0, 0], q0[0, 1:]
    q1 = np.r_[w1 * w0 - v1 @ v0, w1 * v0 + w0 * v1 + np.cross(v1, v0)][None, :]
    np.testing.assert_allclose(rotation_increments(q0, q1)[0] * 2 * np.pi, [0, 0, 0.2], atol=1e-14)
    np.testing.assert_allclose(rotation_increments(q1, q0)[0] * 2 * np.pi, [0, 0, -0.2], atol=1e-14)
    # a quaternion and its negative are the same orientation
    assert np.abs(rotation_increments(q0, -q0)).max() < 1e-14
    with pytest.raises(InvalidParameterError, match="q_to"):
        rotation_increments(q0, np.zeros((1, 4)))
    with pytest.raises(InvalidParameterError, match="quaternions"):
        cumulative_rotation_from_orientations(np.zeros((2, 1, 3)))


def test_rotation_increments_warn_when_the_outputs_are_too_far_apart():
    # 0.3 turn about z: read correctly (below half a turn), but past the quarter-turn margin;
    # 0.2 turn is within it. The warning also reaches every caller of the cumulative sum.
    def about_z(turns: float) -> np.ndarray:
        h = np.pi * turns
        return np.array([[np.cos(h), 0.0, 0.0, np.sin(h)]])

    q0 = about_z(0.0)
    with pytest.warns(RuntimeWarning, match="0.30 turns"):
        inc = rotation_increments(q0, about_z(0.3))
    np.testing.assert_allclose(inc[0], [0, 0, 0.3], atol=1e-14)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rotation_increments(q0, about_z(0.2))
    with pytest.warns(RuntimeWarning, match="between two outputs"):
        cumulative_rotation_from_orientations(np.stack([q0, about_z(0.1), about_z(0.45)]))


def test_rotation_from_orientations_matches_the_fine_integral_of_a_tumbling_body():
    # A torque-free brick (three different moments) tumbles: omega changes direction all the
    # time. The reference is the trapezoid of omega at every step; the orientations are read
    # only every 50th step.
    w = ds.World(dt=5e-6, gravity=(0, 0, 0))
    m = w.add_material(density=4100.0, poisson=0.25, shear_modulus=1e7)
    s = w.add_shape(ds.Superquadric((2e-3, 1e-3, 0.5e-3), (4, 4)))
    w.add_particles(s, m, np.zeros((1, 3)), angular_velocities=np.array([[30.0, 200.0, 5.0]]))
    t, om, qs = [0.0], [w.angular_velocities.copy()], [w.quaternions.copy()]
    for k in range(1, 4001):
        w.step(1)
        t.append(w.time)
        om.append(w.angular_velocities.copy())
        if k % 50 == 0:
            qs.append(w.quaternions.copy())
    ref = cumulative_rotation(np.array(t), np.array(om))[::50]
    got = cumulative_rotation_from_orientations(np.array(qs))
    turned = np.linalg.norm(ref[-1, 0])
    assert turned > 0.5  # it went round more than half a turn, about a wandering axis
    assert np.abs(got - ref).max() < 3e-4 * turned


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
