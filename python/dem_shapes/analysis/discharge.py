"""Silo discharge (scene 8; docs/scenes.md "Discharge").

- cumulative discharged mass against time,
- the steady mass flow rate: the least-squares slope of M(t) over the samples where between
  ``lo`` (20 %) and ``hi`` (80 %) of the finally discharged mass has left, with a linearity
  measure: the largest deviation of M(t) from that line inside the window divided by the mass
  discharged inside the window (the issue's "linear within 5 %" is linearity <= 0.05);
- Beverloo fits: circular orifice W = C rho_b sqrt(g) (D0 - k d)^(5/2) or slot of length L,
  W = C rho_b sqrt(g) L (D0 - k d)^(3/2). With several openings both C and k d are fitted; with
  ``C`` given only k d is. The fit minimises the *relative* residuals W_fit / W - 1 (flow rates of
  different openings carry similar relative noise), started from the exact linearisation
  W^(1/p) = (C rho_b sqrt(g) [L])^(1/p) (D0 - k d), a straight line in D0."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import least_squares

from ..errors import InvalidParameterError
from . import _checks

OrificeForm = Literal["circular", "slot"]
"""Beverloo's two forms: a circular orifice of diameter D0, a slot of width D0 and length L."""


def cumulative_discharge(
    times: ArrayLike, exit_times: ArrayLike, masses: ArrayLike
) -> NDArray[np.float64]:
    """M(t_k) = sum of the masses of the particles with exit time <= t_k. Particles that never
    left carry exit time +inf (the only non-finite value accepted)."""
    t = _checks.array("times", times, ndim=1, min_length=1)
    e = np.asarray(exit_times, dtype=np.float64)
    if e.ndim != 1 or np.any(np.isnan(e)) or np.any(e == -np.inf):
        raise InvalidParameterError("exit_times must be a 1-D array of times (+inf: never left)")
    m = _checks.array("masses", masses, ndim=1, length=e.size)
    order = np.argsort(e, kind="stable")
    cm = np.concatenate([[0.0], np.cumsum(m[order])])
    return cm[np.searchsorted(e[order], t, side="right")]


def bulk_density(heights: ArrayLike, masses: ArrayLike, area: float, height: float) -> float:
    """Bulk density of a bed over a floor at z = 0 of horizontal ``area``: the mass of the
    particles whose centres lie in [0, ``height``) divided by ``area`` × ``height``. Take
    ``height`` well inside the bed (below its top surface): there the count by centres is
    unbiased up to about one particle radius over ``height``."""
    z = _checks.array("heights", heights, ndim=1)
    m = _checks.array("masses", masses, ndim=1, length=z.size)
    a = _checks.positive("area", area)
    h = _checks.positive("height", height)
    return float(m[(z >= 0) & (z < h)].sum() / (a * h))


@dataclass(frozen=True)
class FlowRate:
    rate: float  # kg/s, least-squares slope in the window
    intercept: float  # kg, the line's M at t = 0
    linearity: float  # max |M - line| in the window / mass discharged in the window
    t_start: float  # window
    t_end: float
    n_points: int


def steady_flow_rate(
    times: ArrayLike, mass: ArrayLike, lo: float = 0.2, hi: float = 0.8
) -> FlowRate:
    """Slope of the cumulative discharged ``mass`` (kg) against ``times`` (s) over the samples
    from the first with at least ``lo`` to the last with at most ``hi`` of the finally
    discharged mass (mass[-1] - mass[0])."""
    t = _checks.array("times", times, ndim=1, min_length=3)
    m = _checks.array("mass", mass, ndim=1, length=t.size)
    if np.any(np.diff(t) <= 0):
        raise InvalidParameterError("times must be strictly increasing")
    lo = _checks.fraction("lo", lo)
    hi = _checks.fraction("hi", hi)
    if hi <= lo:
        raise InvalidParameterError(f"hi = {hi} must be above lo = {lo}")
    total = float(m[-1] - m[0])
    if total <= 0:
        raise InvalidParameterError(
            "mass never increases: nothing was discharged", parameter="mass"
        )
    frac = (m - m[0]) / total
    i0 = int(np.argmax(frac >= lo))
    i1 = int(np.flatnonzero(frac <= hi)[-1])
    if i1 - i0 + 1 < 3:
        raise InvalidParameterError(
            f"only {i1 - i0 + 1} samples between {lo:.0%} and {hi:.0%} discharged: need >= 3",
            parameter="times",
        )
    tw, mw = t[i0 : i1 + 1], m[i0 : i1 + 1]
    b, a = np.polyfit(tw, mw, 1)
    span = float(mw[-1] - mw[0])
    dev = float(np.max(np.abs(mw - (a + b * tw))))
    return FlowRate(
        rate=float(b),
        intercept=float(a),
        linearity=dev / span if span > 0 else float("inf"),
        t_start=float(tw[0]),
        t_end=float(tw[-1]),
        n_points=int(tw.size),
    )


@dataclass(frozen=True)
class BeverlooFit:
    form: str  # "circular" (exponent 5/2) or "slot" (exponent 3/2, times L)
    C: float
    kd: float  # k d, m
    k: float | None  # kd / d when d was given
    fitted_C: bool  # False when C was prescribed
    rms_relative_residual: float


def beverloo_rate(
    opening: ArrayLike,
    C: float,
    kd: float,
    bulk_density: float,
    form: OrificeForm = "circular",
    length: float | None = None,
    g: float = 9.81,
) -> NDArray[np.float64]:
    """Beverloo's mass flow rate for the openings D0 (either form; ``length`` for the slot)."""
    d0 = _checks.array("opening", opening)
    p, pref = _prefactor(form, bulk_density, length, g)
    gap = d0 - float(kd)
    if np.any(gap <= 0):
        raise InvalidParameterError("opening must exceed k d for every opening")
    return float(C) * pref * gap**p


def _prefactor(
    form: OrificeForm, rho: float, length: float | None, g: float
) -> tuple[float, float]:
    _checks.choice("form", form, ("circular", "slot"))
    pref = _checks.positive("bulk_density", rho) * np.sqrt(_checks.positive("g", g))
    if form == "slot":
        if length is None:
            raise InvalidParameterError("length must be given (> 0) for the slot form")
        return 1.5, pref * _checks.positive("length", length)
    return 2.5, pref


def beverloo_fit(
    opening: ArrayLike,
    rate: ArrayLike,
    bulk_density: float,
    form: OrificeForm = "circular",
    length: float | None = None,
    C: float | None = None,
    particle_size: float | None = None,
    g: float = 9.81,
) -> BeverlooFit:
    """Fit Beverloo's law to flow ``rate`` (kg/s) measured at openings D0 (m). Fits C and k d
    (needs >= 2 openings) or, with ``C`` given, k d only (>= 1 opening)."""
    d0 = _checks.array("opening", opening, ndim=1, min_length=1)
    w = _checks.array("rate", rate, ndim=1, length=d0.size)
    if np.any(w <= 0):
        raise InvalidParameterError("rate must be > 0 for every opening")
    p, pref = _prefactor(form, bulk_density, length, g)
    kd_max = float(d0.min()) * (1 - 1e-12)
    if C is None:
        if d0.size < 2 or np.ptp(d0) == 0:
            raise InvalidParameterError(
                "fitting C and k d needs at least 2 different openings", parameter="openings"
            )
        s, q = np.polyfit(d0, w ** (1 / p), 1)
        if s <= 0:
            raise InvalidParameterError(
                "rate does not grow with the opening: no Beverloo fit", parameter="rate"
            )
        x0 = np.array([np.log(s**p / pref), min(-q / s, kd_max - 1e-9 * abs(kd_max))])

        def res2(x: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.exp(x[0]) * pref * np.maximum(d0 - x[1], 0) ** p / w - 1

        sol = least_squares(res2, x0, bounds=([-np.inf, -np.inf], [np.inf, kd_max]))
        c_fit, kd = float(np.exp(sol.x[0])), float(sol.x[1])
        fitted = True
    else:
        c_fit = _checks.positive("C", C)
        a = c_fit * pref
        kd0 = float(np.mean(d0 - (w / a) ** (1 / p)))

        def res1(x: NDArray[np.float64]) -> NDArray[np.float64]:
            return a * np.maximum(d0 - x[0], 0) ** p / w - 1

        sol = least_squares(res1, [min(kd0, kd_max)], bounds=([-np.inf], [kd_max]))
        kd = float(sol.x[0])
        fitted = False
    rms = float(np.sqrt(np.mean(sol.fun**2)))
    k = None if particle_size is None else kd / _checks.positive("particle_size", particle_size)
    return BeverlooFit(form=form, C=c_fit, kd=kd, k=k, fitted_C=fitted, rms_relative_residual=rms)
