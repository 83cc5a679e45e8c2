"""Discharge curves and Beverloo fits on data generated from the law."""

import numpy as np
import pytest

from dem_shapes.analysis import (
    beverloo_fit,
    beverloo_rate,
    cumulative_discharge,
    steady_flow_rate,
)
from dem_shapes.errors import InvalidParameterError


def test_cumulative_discharge_counts_exits():
    exits = np.array([0.3, np.inf, 0.1, 0.2, 0.2])
    m = np.array([1.0, 10.0, 2.0, 3.0, 4.0])
    c = cumulative_discharge([0.0, 0.1, 0.2, 0.25, 1.0], exits, m)
    np.testing.assert_allclose(c, [0, 2, 9, 9, 10])
    with pytest.raises(InvalidParameterError, match="exit_times"):
        cumulative_discharge([0.0], [np.nan], [1.0])


def discharge_curve(rate, t_total=2.0, n=401, total=None, rng=None, noise=0.0):
    """Start-up (quadratic ramp over 0.2 s), steady flow, then a tail that slows to a stop."""
    t = np.linspace(0, t_total, n)
    t_ramp, t_stop = 0.2, 1.6
    m = np.where(
        t < t_ramp,
        rate * t**2 / (2 * t_ramp),
        rate * (t - t_ramp / 2),
    )
    m_stop = rate * (t_stop - t_ramp / 2)
    tail = m_stop + rate * 0.1 * (1 - np.exp(-(t - t_stop) / 0.1))
    m = np.where(t > t_stop, tail, m)
    if rng is not None:
        m = np.maximum.accumulate(m + rng.normal(scale=noise, size=m.size))
    return t, m


def test_steady_rate_of_a_piecewise_curve():
    t, m = discharge_curve(0.5)
    fr = steady_flow_rate(t, m)
    # 20 % .. 80 % of the final mass lies in the linear part of the curve
    assert fr.rate == pytest.approx(0.5, rel=1e-9)
    assert fr.linearity < 1e-9
    assert 0.2 < fr.t_start < fr.t_end < 1.6


def test_linearity_flags_a_curved_record():
    t = np.linspace(0, 1, 201)
    m = t**2  # never steady: deviation of a line fit to t^2 on [sqrt .2, sqrt .8]
    fr = steady_flow_rate(t, m)
    tw = t[(m >= 0.2) & (m <= 0.8)]
    b, a = np.polyfit(tw, tw**2, 1)
    expect = np.max(np.abs(tw**2 - a - b * tw)) / (tw[-1] ** 2 - tw[0] ** 2)
    assert fr.linearity == pytest.approx(expect, rel=1e-9)
    assert fr.linearity > 0.02


def test_noisy_steady_rate(rng):
    t, m = discharge_curve(0.5, rng=rng, noise=1e-3)
    fr = steady_flow_rate(t, m)
    assert fr.rate == pytest.approx(0.5, rel=0.01)
    assert fr.linearity < 0.05


@pytest.mark.parametrize("form,length", [("circular", None), ("slot", 0.01)])
def test_beverloo_recovers_c_and_kd(form, length):
    d = 2e-3
    rho, c, kd = 1500.0, 0.58, 1.5 * d
    d0 = np.array([8, 10, 12, 15, 20]) * d
    w = beverloo_rate(d0, c, kd, rho, form=form, length=length)
    # hand check of one value
    p = 2.5 if form == "circular" else 1.5
    pref = rho * np.sqrt(9.81) * (length or 1.0)
    assert w[0] == pytest.approx(c * pref * (d0[0] - kd) ** p, rel=1e-14)
    fit = beverloo_fit(d0, w, rho, form=form, length=length, particle_size=d)
    assert fit.C == pytest.approx(c, rel=1e-6)
    assert fit.kd == pytest.approx(kd, rel=1e-6)
    assert fit.k == pytest.approx(1.5, rel=1e-6)
    assert fit.fitted_C
    # k d alone for a prescribed C
    fit1 = beverloo_fit(d0[:1], w[:1], rho, form=form, length=length, C=c)
    assert fit1.kd == pytest.approx(kd, rel=1e-9)
    assert not fit1.fitted_C


def test_beverloo_noisy(rng):
    d = 2e-3
    d0 = np.array([8, 10, 12, 15, 20]) * d
    w = beverloo_rate(d0, 0.6, 2.0 * d, 1400.0, form="slot", length=0.01)
    w = w * (1 + rng.normal(scale=0.01, size=w.size))
    fit = beverloo_fit(d0, w, 1400.0, form="slot", length=0.01, particle_size=d)
    assert fit.k == pytest.approx(2.0, abs=0.5)
    assert fit.rms_relative_residual < 0.02


def test_beverloo_bad_input():
    with pytest.raises(InvalidParameterError, match="length"):
        beverloo_fit([0.02, 0.03], [1.0, 2.0], 1500.0, form="slot")
    with pytest.raises(InvalidParameterError, match="form"):
        beverloo_fit([0.02, 0.03], [1.0, 2.0], 1500.0, form="square")
    with pytest.raises(InvalidParameterError, match="2 different openings"):
        beverloo_fit([0.02], [1.0], 1500.0)
    with pytest.raises(InvalidParameterError, match="k d"):
        beverloo_rate([0.01], 0.58, 0.02, 1500.0)
    with pytest.raises(InvalidParameterError, match="nothing was discharged"):
        steady_flow_rate([0, 1, 2], [1, 1, 1])


def test_bulk_density_of_a_lattice_is_mass_over_cell_volume():
    from dem_shapes.analysis import bulk_density

    s, m = 2e-3, 3e-5  # a simple cubic lattice of spacing s: one particle of mass m per s³
    i, j, k = np.meshgrid(np.arange(10), np.arange(4), np.arange(30), indexing="ij")
    z = ((k + 0.5) * s).ravel()
    masses = np.full(z.size, m)
    area = 10 * s * 4 * s
    for layers in (5, 12, 29):  # any height on the cell boundaries inside the bed
        assert bulk_density(z, masses, area, layers * s) == pytest.approx(m / s**3, rel=1e-12)
    # Above the bed's top the bed's mass is spread over more volume.
    assert bulk_density(z, masses, area, 60 * s) == pytest.approx(0.5 * m / s**3, rel=1e-12)
    with pytest.raises(ValueError, match="height"):
        bulk_density(z, masses, area, 0.0)
