"""An independent reference for superquadric contact geometry (not the engine's method).

The engine solves the midway-point equations by a float64 Newton iteration on its overflow-free
gauge g = (f + 1)^(1/n1) - 1 (Rust, ``src/contact/midway.rs``). This module recomputes the same
contact quantities from the *textbook* shape function

    f = (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 - 1

by a different route:

1. global stage: the midway point is the minimiser of max(G_A, G_B) (G a level-set function of
   the body, convex), written as the smooth constrained problem min t s.t. G_A(X) <= t,
   G_B(X) <= t and solved by scipy's SLSQP from several starts (the best feasible one wins);
2. polish: the stationarity conditions grad F_A + lam grad F_B = 0, F_A = F_B solved in 40-digit
   arithmetic (mpmath) from the SLSQP point, with analytic derivatives of f;
3. overlap: along the line through X0 in the direction n = grad F_A / |grad F_A| to each surface
   (f = 0) by safeguarded bisection/Newton in 40 digits; the contact point is the midpoint.

``level="gauge"`` (default) uses G = (f + 1)^(1/n1) - 1 as the level function, which is the
engine's definition of the midway point; ``level="f"`` uses f itself, the spec's literal
definition. The two coincide whenever the two bodies have the same n1 (f is then the same
monotone function of G for both); for n1_A != n1_B they differ by a definition gap that the
tests report separately.

SQ-plane: the deepest point is the support point, found as max d.x s.t. G(x) <= 0 (SLSQP) and
polished in 40 digits on grad f = k d, f = 0 — the engine uses a closed-form dual-norm formula.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mpmath as mp
import numpy as np
from scipy.optimize import minimize

DPS = 40


def quat_matrix(q: Any) -> np.ndarray:
    """Rotation matrix (body -> world) of a quaternion [w, x, y, z] (normalised here)."""
    w, x, y, z = (float(v) for v in q)
    n = np.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _mp_quat_matrix(q: Any) -> mp.matrix:
    w, x, y, z = (mp.mpf(float(v)) for v in q)
    n = mp.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return mp.matrix(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass
class Body:
    """A superquadric at a pose: half-lengths, blockiness (n1, n2), centre, quaternion."""

    half: tuple[float, float, float]
    n1: float
    n2: float
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        self.R = quat_matrix(self.quat)
        self.p = np.asarray(self.pos, dtype=float)
        self._mpR = _mp_quat_matrix(self.quat)
        self._mpp = mp.matrix([mp.mpf(float(v)) for v in self.pos])

    @property
    def scale(self) -> float:
        return float(min(self.half))

    # ---- float64: the textbook f and the level function G = (f+1)^(1/n1) - 1 (for SLSQP)
    def f_body(self, y: np.ndarray) -> float:
        a, b, c = self.half
        u, v, w = abs(y[0]) / a, abs(y[1]) / b, abs(y[2]) / c
        return float((u**self.n2 + v**self.n2) ** (self.n1 / self.n2) + w**self.n1 - 1.0)

    def g64(self, x: np.ndarray) -> float:
        y = self.R.T @ (np.asarray(x) - self.p)
        return float((self.f_body(y) + 1.0) ** (1.0 / self.n1) - 1.0)

    # ---- 40 digits: f with analytic gradient and Hessian (body frame), then world frame
    def _f_derivs(self, y: list[Any]) -> tuple[Any, list[Any], list[list[Any]]]:
        a, b, c = (mp.mpf(h) for h in self.half)
        n1, n2 = mp.mpf(self.n1), mp.mpf(self.n2)
        sx, sy, sz = (mp.sign(t) for t in y)
        u, v, w = abs(y[0]) / a, abs(y[1]) / b, abs(y[2]) / c
        if u == 0 and v == 0:  # the z axis: a 0/0 limit in the xy level; step off it
            u = v = mp.mpf(10) ** (-DPS + 5)
            sx = sy = mp.mpf(1)
        s = u**n2 + v**n2
        e = n1 / n2
        val = s**e + w**n1 - 1
        gx = n1 * s ** (e - 1) * u ** (n2 - 1) * sx / a
        gy = n1 * s ** (e - 1) * v ** (n2 - 1) * sy / b
        gz = n1 * w ** (n1 - 1) * sz / c if w != 0 else mp.mpf(0)
        k1 = n1 * (e - 1) * n2 * s ** (e - 2)
        k2 = n1 * s ** (e - 1) * (n2 - 1)
        hxx = (k1 * u ** (2 * n2 - 2) + k2 * u ** (n2 - 2)) / (a * a)
        hyy = (k1 * v ** (2 * n2 - 2) + k2 * v ** (n2 - 2)) / (b * b)
        hxy = k1 * u ** (n2 - 1) * v ** (n2 - 1) * sx * sy / (a * b)
        hzz = n1 * (n1 - 1) * w ** (n1 - 2) / (c * c) if w != 0 or n1 == 2 else mp.mpf(0)
        z0 = mp.mpf(0)
        return val, [gx, gy, gz], [[hxx, hxy, z0], [hxy, hyy, z0], [z0, z0, hzz]]

    def level_derivs(self, x: mp.matrix, level: str) -> tuple[Any, mp.matrix, mp.matrix]:
        """Value, gradient, Hessian of the level function at world point x (40 digits)."""
        R = self._mpR
        d = x - self._mpp
        y = [sum(R[k, i] * d[k] for k in range(3)) for i in range(3)]
        f, g, h = self._f_derivs(y)
        gw = R * mp.matrix(g)
        hw = R * mp.matrix(h) * R.T
        if level == "f":
            return f, gw, hw
        m = 1 / mp.mpf(self.n1)
        f1 = f + 1
        c1 = m * f1 ** (m - 1)
        c2 = m * (m - 1) * f1 ** (m - 2)
        return f1**m - 1, gw * c1, hw * c1 + (gw * gw.T) * c2

    def f_world(self, x: mp.matrix) -> Any:
        R = self._mpR
        d = x - self._mpp
        y = [sum(R[k, i] * d[k] for k in range(3)) for i in range(3)]
        a, b, c = (mp.mpf(h) for h in self.half)
        n1, n2 = mp.mpf(self.n1), mp.mpf(self.n2)
        u, v, w = abs(y[0]) / a, abs(y[1]) / b, abs(y[2]) / c
        return (u**n2 + v**n2) ** (n1 / n2) + w**n1 - 1


@dataclass
class RefContact:
    overlap: float
    normal: np.ndarray
    point: np.ndarray
    midway: np.ndarray
    polished: bool
    residual: float


def _global_midway(a: Body, b: Body) -> np.ndarray:
    """min t s.t. G_A <= t, G_B <= t by SLSQP from several starts (scaled unknowns)."""
    L = min(a.scale, b.scale)
    c0 = 0.5 * (a.p + b.p)
    d = b.p - a.p
    starts = [c0 + s * d for s in (-0.3, -0.15, 0.0, 0.15, 0.3)]
    rng = np.random.default_rng(0)
    starts += [c0 + L * rng.uniform(-0.5, 0.5, 3) for _ in range(3)]
    best: tuple[float, np.ndarray] | None = None
    for x0 in starts:
        y0 = np.append((x0 - c0) / L, max(a.g64(x0), b.g64(x0)))
        cons = [
            {"type": "ineq", "fun": lambda y: y[3] - a.g64(c0 + L * y[:3])},
            {"type": "ineq", "fun": lambda y: y[3] - b.g64(c0 + L * y[:3])},
        ]
        r = minimize(
            lambda y: y[3],
            y0,
            method="SLSQP",
            constraints=cons,
            options={"ftol": 1e-15, "maxiter": 500},
        )
        x = c0 + L * r.x[:3]
        t = max(a.g64(x), b.g64(x))
        if np.all(np.isfinite(x)) and (best is None or t < best[0]):
            best = (t, x)
    assert best is not None
    return best[1]


def _polish(a: Body, b: Body, x_start: np.ndarray, level: str) -> tuple[mp.matrix, bool, Any]:
    """Damped Newton on grad F_A + lam grad F_B = 0, F_A = F_B in 40 digits."""
    L = mp.mpf(min(a.scale, b.scale))
    x = mp.matrix([mp.mpf(float(v)) for v in x_start])
    _, ga, _ = a.level_derivs(x, level)
    _, gb, _ = b.level_derivs(x, level)
    lam = -(ga.T * gb)[0] / (gb.T * gb)[0]
    if lam <= 0:
        lam = mp.norm(ga) / mp.norm(gb)

    def residual(x: mp.matrix, lam: Any) -> tuple[mp.matrix, Any]:
        fa, ga, _ = a.level_derivs(x, level)
        fb, gb, _ = b.level_derivs(x, level)
        r = mp.matrix(4, 1)
        for i in range(3):
            r[i] = (ga[i] + lam * gb[i]) * L
        r[3] = fa - fb
        return r, mp.norm(r)

    r, rn = residual(x, lam)
    ok = False
    for _ in range(80):
        if rn < mp.mpf(10) ** (-DPS + 8):
            ok = True
            break
        _, ga, ha = a.level_derivs(x, level)
        _, gb, hb = b.level_derivs(x, level)
        # Jacobian in the scaled unknowns (x / L, lam).
        J = mp.matrix(4, 4)
        H = (ha + hb * lam) * (L * L)
        for i in range(3):
            for j in range(3):
                J[i, j] = H[i, j]
            J[i, 3] = gb[i] * L
            J[3, i] = (ga[i] - gb[i]) * L
        try:
            step = mp.lu_solve(J, -r)
        except ZeroDivisionError:
            break
        alpha = mp.mpf(1)
        dxn = mp.norm(mp.matrix([step[0], step[1], step[2]]))
        if dxn > 0.25:
            alpha = 0.25 / dxn
        if lam + alpha * step[3] <= 0:
            alpha = min(alpha, lam / (-2 * step[3]))
        accepted = False
        for _ in range(40):
            xn = x + mp.matrix([step[0], step[1], step[2]]) * (alpha * L)
            ln = lam + alpha * step[3]
            rn_vec, rnn = residual(xn, ln)
            if rnn < rn:
                x, lam, r, rn = xn, ln, rn_vec, rnn
                accepted = True
                break
            alpha /= 2
        if not accepted:
            break
    return x, ok, rn


def _ray_to_surface(body: Body, x0: mp.matrix, d: mp.matrix) -> Any:
    """s > 0 with f(x0 + s d) = 0 (f convex along the line, f(x0) < 0): bisection + secant."""
    lo = mp.mpf(0)
    hi = mp.mpf(body.scale) * 0.5
    while body.f_world(x0 + d * hi) < 0:
        hi *= 2
    # Work on the gauge along the line (nearly linear in s): regula falsi with bisection.
    g = lambda s: (body.f_world(x0 + d * s) + 1) ** (1 / mp.mpf(body.n1)) - 1  # noqa: E731
    glo, ghi = g(lo), g(hi)
    for _ in range(400):
        s = lo - glo * (hi - lo) / (ghi - glo)
        if not (lo < s < hi) or _ % 3 == 2:
            s = (lo + hi) / 2
        gs = g(s)
        if gs < 0:
            lo, glo = s, gs
        else:
            hi, ghi = s, gs
        if gs == 0:
            return s
        if hi - lo < mp.mpf(10) ** (-DPS + 6) * body.scale:
            break
    return (lo + hi) / 2


def contact(a: Body, b: Body, level: str = "gauge") -> RefContact | None:
    """The reference midway-point contact of A and B (normal from A to B); None if apart."""
    with mp.workdps(DPS):
        x64 = _global_midway(a, b)
        x, ok, res = _polish(a, b, x64, level)
        fa, ga, _ = a.level_derivs(x, "f")
        fb, _, _ = b.level_derivs(x, "f")
        if fa >= 0 or fb >= 0:
            return None
        n = ga / mp.norm(ga)
        ta = _ray_to_surface(a, x, n)
        tb = _ray_to_surface(b, x, -n)
        xa = x + n * ta
        xb = x - n * tb
        to_np = lambda m: np.array([float(m[i]) for i in range(3)])  # noqa: E731
        return RefContact(
            overlap=float(ta + tb),
            normal=to_np(n),
            point=to_np((xa + xb) / 2),
            midway=to_np(x),
            polished=ok,
            residual=float(res),
        )


def plane_contact(body: Body, point: Any, normal: Any) -> RefContact | None:
    """Deepest point of the SQ below the plane (normal into the domain); normal SQ -> wall."""
    nw = np.asarray(normal, dtype=float)
    nw = nw / np.linalg.norm(nw)
    pt = np.asarray(point, dtype=float)
    dirb = body.R.T @ (-nw)  # body-frame direction of the support point
    L = body.scale

    def g_body(y: np.ndarray) -> float:
        return float((body.f_body(L * y) + 1.0) ** (1.0 / body.n1) - 1.0)

    best = None
    for y0 in (0.5 * dirb, 0.5 * np.sign(dirb + 1e-3), 0.3 * np.ones(3) * np.sign(dirb + 1e-3)):
        r = minimize(
            lambda y: -dirb @ y,
            y0,
            method="SLSQP",
            constraints=[{"type": "ineq", "fun": lambda y: -g_body(y)}],
            options={"ftol": 1e-15, "maxiter": 500},
        )
        if best is None or -dirb @ r.x < -dirb @ best:
            best = r.x
    assert best is not None
    with mp.workdps(DPS):
        # Polish: grad f(y) = k d, f(y) = 0 in body frame (unknowns y, k), Newton with damping.
        probe = Body(body.half, body.n1, body.n2, (0.0, 0.0, 0.0))
        y = mp.matrix([mp.mpf(float(v)) * L for v in best])
        d = mp.matrix([mp.mpf(float(v)) for v in dirb])
        _, g, _ = probe.level_derivs(y, "gauge")
        k = mp.norm(g)
        ok = False

        def res(y: mp.matrix, k: Any) -> tuple[mp.matrix, Any]:
            f, g, _ = probe.level_derivs(y, "gauge")
            r = mp.matrix(4, 1)
            for i in range(3):
                r[i] = (g[i] - k * d[i]) * L
            r[3] = f
            return r, mp.norm(r)

        r, rn = res(y, k)
        for _ in range(80):
            if rn < mp.mpf(10) ** (-DPS + 8):
                ok = True
                break
            _, g, h = probe.level_derivs(y, "gauge")
            J = mp.matrix(4, 4)
            for i in range(3):
                for j in range(3):
                    J[i, j] = h[i, j] * L * L
                J[i, 3] = -d[i] * L
                J[3, i] = g[i] * L
            try:
                st = mp.lu_solve(J, -r)
            except ZeroDivisionError:
                break
            alpha = mp.mpf(1)
            acc = False
            for _ in range(40):
                yn = y + mp.matrix([st[0], st[1], st[2]]) * (alpha * L)
                kn = k + alpha * st[3]
                rv, rnn = res(yn, kn)
                if rnn < rn:
                    y, k, r, rn, acc = yn, kn, rv, rnn, True
                    break
                alpha /= 2
            if not acc:
                break
        s_body = np.array([float(y[i]) for i in range(3)])
    s = body.p + body.R @ s_body
    depth = float((pt - s) @ nw)
    if depth <= 0:
        return None
    return RefContact(
        overlap=depth,
        normal=-nw,
        point=s + nw * 0.5 * depth,
        midway=s,
        polished=ok,
        residual=float(rn),
    )


def angle_between(u: Any, v: Any) -> float:
    """Angle (rad) between two vectors, accurate for tiny angles."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    u = u / np.linalg.norm(u)
    v = v / np.linalg.norm(v)
    return float(2 * np.arctan2(np.linalg.norm(u - v), np.linalg.norm(u + v)))


def common_scale(a: Body, b: Body) -> float:
    """1 + t* with t* = min over X of max(G_A, G_B): the factor by which both bodies, scaled about
    their own centres, just touch. For a translation of B along u from A, the touching centre
    distance is |c_B - c_A| / (1 + t*) (the gauges are positively homogeneous)."""
    with mp.workdps(DPS):
        x, _, _ = _polish(a, b, _global_midway(a, b), "gauge")
        ga, _, _ = a.level_derivs(x, "gauge")
        return float(1 + ga)
