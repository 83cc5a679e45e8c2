"""Multi-spheres side by side with a peer code, Yade 2023.02 (clumps of glued spheres).

Two cases (``peers.compare("ms_impact")``, ``peers.compare("ms_packing")``), each run in both
codes, one process and one core each: this engine from Python, Yade from the commented scripts
in ``benches/peers/yade/`` (``yade -n -j1 -x SCRIPT PARAMS.json``), fed the same clumps, poses,
materials and time step by a JSON file the driver writes; Yade writes its results as JSON.

- ``ms_impact``: one MS(8) / MS(27) cube hits a plane face first at the impact scene's speed
  (scene 1, frictionless, no gravity); the rebound ratio, the contact duration and the spin.
- ``ms_packing``: a few hundred clumps settle under gravity in an open box of five planes; bed
  height, porosity, mean coordination, the kinetic energy's decay, the walls' load.

The two codes damp a clump's contacts differently, and the driver says by how much: this engine
damps each sub-sphere contact with the clumps' (reduced) mass, Yade with the member spheres'
(``member_mass``); the engine keeps the attraction at the end of a damped contact and takes the
damping ratio from the restitution by Tsuji's rule (``tsuji_damping_ratio``), Yade clamps the
normal force at zero and takes a ratio that gives the restitution for that clamped law
(``no_attraction_damping_ratio``). :func:`predict_rebound` solves one Hertz contact with each
convention (:func:`hertz_impact`), an independent reference for both codes' rebounds.
"""

from __future__ import annotations

import json
import math
import shutil
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import materials
from .._core import MultiSphere
from ..errors import InvalidParameterError
from ..quaternions import random as random_quaternions
from ..quaternions import rotate
from ..shapes import EDGE, parse_label, study_shape
from .peers import (
    OURS,
    CodeTiming,
    Curve,
    Metric,
    PeerComparison,
    PeerRunError,
    find_folder,
    peer_failed,
    run_one_core,
)

YADE = "Yade"
OURS_MEMBER = f"{OURS}, member-mass damping"
"""The engine run with its damping ratio scaled so that each sub-contact is damped as Yade damps
it (the damping mass of a member sphere): a side computation."""
SCRIPTS_DIR = Path("benches") / "peers" / "yade"
"""Where the Yade scripts are, relative to the repository's root."""
MS_LABELS: tuple[str, ...] = ("MS(8)", "MS(27)")
REBOUND_TOLERANCE = 3e-3
"""How far a code's clump rebound may be from its convention's 1D prediction: the step's own
error at dt = 2e-6 s (the engine's MS(27) rebound moves by 9e-4 towards the prediction when dt
is halved, and by 5e-4 more when it is halved again)."""


def find_yade(binary: str | None = None) -> str | None:
    """The Yade executable: ``binary`` (a path or a name on PATH), else ``yade`` on PATH; None
    where there is none."""
    return shutil.which(binary or "yade")


def find_scripts(scripts: str | Path | None = None) -> Path:
    """The folder of the Yade scripts: ``scripts``, else ``benches/peers/yade`` under the
    current directory or under the source tree this package was loaded from."""
    return find_folder(scripts, SCRIPTS_DIR, "ms_impact.py", "Yade script")


@dataclass(frozen=True)
class YadeRun:
    """What one Yade run wrote (its JSON), the end of its log, and its timing."""

    output: dict[str, Any]
    log: str
    timing: CodeTiming


def run_yade(
    script: Path,
    params: dict[str, Any],
    workdir: Path,
    output: str,
    particles: int,
    binary: str | None = None,
) -> YadeRun:
    """Run ``script`` in ``workdir`` on ``params`` (written to ``params.json``), one process and
    one thread, and read the JSON file ``output`` it writes; ``particles``: the clumps, for the
    cost per particle-step. Raises :class:`PeerRunError` if Yade fails."""
    exe = find_yade(binary)
    if exe is None:
        raise InvalidParameterError(
            f"binary = {binary or 'yade'!r}: no Yade executable found (apt-get install yade)",
            parameter="binary",
        )
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "params.json").write_text(json.dumps(params))
    out = workdir / output
    out.unlink(missing_ok=True)
    cmd = [exe, "-n", "-j1", "-x", str(script.resolve()), "params.json"]
    status, log, wall = run_one_core(cmd, workdir)
    if status != 0 or not out.is_file():
        raise peer_failed(script.name, "Yade", status, log)
    doc = json.loads(out.read_text())
    steps = int(doc["steps"])
    timing = CodeTiming(YADE, wall, float(doc["loop_seconds"]), steps, steps * particles)
    return YadeRun(output=doc, log=log, timing=timing)


# ---------------------------------------------------------------------------------------------
# One Hertz contact, the reference for both codes' rebounds


def tsuji_damping_ratio(restitution: float) -> float:
    """The engine's (and LIGGGHTS's) damping ratio ζ for restitution e: the contact's damping
    γ = 2 ζ sqrt(S_n m*) with ζ = sqrt(5/6) |β|, β = ln e / sqrt(ln² e + π²)."""
    if not 0 < restitution <= 1:
        raise InvalidParameterError(
            f"restitution = {restitution}: must be in (0, 1]", parameter="restitution"
        )
    le = math.log(restitution)
    return math.sqrt(5 / 6) * abs(le) / math.sqrt(le * le + math.pi**2)


def restitution_for_tsuji_ratio(zeta: float) -> float:
    """The restitution whose Tsuji damping ratio is ``zeta`` (the inverse of
    :func:`tsuji_damping_ratio`)."""
    b = zeta / math.sqrt(5 / 6)
    if not 0 <= b < 1:
        raise InvalidParameterError(f"zeta = {zeta}: must be in [0, sqrt(5/6))", parameter="zeta")
    return math.exp(-b * math.pi / math.sqrt(1 - b * b))


@dataclass(frozen=True)
class HertzImpact:
    """One damped Hertz contact from first touch to separation, in units where the mass, the
    contact's k_no (F = k_no δ^1.5) and the approach speed are 1: the rebound ratio and how
    long the overlap lasts (:func:`contact_duration` gives it in seconds)."""

    rebound: float
    duration: float


def hertz_impact(zeta: float, attraction: bool = True) -> HertzImpact:
    """Solve m δ'' = −F, F = k_no δ^1.5 + 2 ζ sqrt(m S_n) δ', S_n = 1.5 k_no δ^0.5, from δ = 0
    at unit approach speed, to rtol 1e-12 (scipy's DOP853). ``attraction``: keep F < 0 at the
    end of the contact (the engine, LIGGGHTS) and separate at δ = 0; else clamp F at 0 (Yade)
    and leave at the speed F first reaches 0 with (the overlap then ends at that speed). The
    rebound ratio depends on ζ alone (the law has no other scale)."""
    from scipy.integrate import solve_ivp

    if not zeta >= 0:
        raise InvalidParameterError(f"zeta = {zeta}: must be >= 0", parameter="zeta")
    c = 2.0 * zeta * math.sqrt(1.5)

    def force(y: Any) -> float:
        d = max(float(y[0]), 0.0)
        return float(d**1.5 + c * d**0.25 * y[1])

    def rhs(t: float, y: Any) -> list[float]:
        f = force(y)
        return [float(y[1]), -(f if attraction else max(f, 0.0))]

    def apart(t: float, y: Any) -> float:
        return float(y[0])

    def released(t: float, y: Any) -> float:
        return force(y) if y[1] < 0 else 1.0  # only once the body moves out

    apart.terminal = True  # type: ignore[attr-defined]
    apart.direction = -1  # type: ignore[attr-defined]
    released.terminal = True  # type: ignore[attr-defined]
    released.direction = -1  # type: ignore[attr-defined]
    events = [apart] if attraction else [apart, released]
    s = solve_ivp(
        rhs,
        (0.0, 200.0),
        [0.0, 1.0],
        method="DOP853",
        events=events,
        rtol=1e-12,
        atol=1e-14,
        first_step=1e-8,
    )
    for k, ev in enumerate(s.y_events):
        if len(ev):
            d, v = float(ev[0][0]), abs(float(ev[0][1]))
            # released with overlap d left: the overlap ends d / v later, at constant speed
            return HertzImpact(rebound=v, duration=float(s.t_events[k][0]) + max(d, 0.0) / v)
    raise RuntimeError(f"hertz_impact: no separation for zeta = {zeta}")  # overdamped


def no_attraction_damping_ratio(restitution: float) -> float:
    """Yade's damping ratio for restitution e: the ζ at which the clamped Hertz contact
    (``hertz_impact(ζ, attraction=False)``) rebounds at e (root-found to 1e-13)."""
    from scipy.optimize import brentq

    tsuji_damping_ratio(restitution)  # validates
    if restitution == 1:
        return 0.0
    return float(
        brentq(
            lambda z: hertz_impact(z, attraction=False).rebound - restitution,
            0.0,
            5.0,
            xtol=1e-13,
        )
    )


def contact_duration(nondimensional: float, mass: float, k_no: float, speed: float) -> float:
    """A :class:`HertzImpact` duration in seconds for mass (kg), k_no (N/m^1.5), speed (m/s):
    the length unit is X = (m v² / k_no)^0.4, the time unit X / v."""
    x = (mass * speed**2 / k_no) ** 0.4
    return nondimensional * x / speed


@dataclass(frozen=True)
class ReboundPrediction:
    """A clump hitting a plane with ``contacts`` equal sub-contacts at once, as one Hertz
    contact of the clump's mass with k_no summed over them. Each code damps a sub-contact by
    ζ sqrt(m_d) with its damping mass m_d: the clump acts as one contact with ζ_eff = ζ
    sqrt(contacts m_d / M) (``zeta_*``, the effective ratios). Rebounds: ``ours`` (the engine:
    Tsuji ζ, m_d = M, attraction kept), ``yade`` (clamped-law ζ, m_d = the member's mass, no
    attraction), ``ours_member_mass`` (the engine's law with m_d = the member's mass: what
    the engine's side computation must give)."""

    label: str
    contacts: int
    clump_mass: float
    member_mass: float
    restitution: float
    zeta_ours: float
    zeta_yade: float
    zeta_ours_member_mass: float
    ours: HertzImpact
    yade: HertzImpact
    ours_member_mass: HertzImpact

    def as_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {}
        for k, v in self.__dict__.items():
            d[k] = v.__dict__ if isinstance(v, HertzImpact) else v
        return d


def multi_sphere(label: str, edge: float = EDGE) -> MultiSphere:
    """The clump a standard MS label names (``MS(8)``, ``MS(27)``, ...)."""
    s = study_shape(label, edge) if parse_label(label)[0] == "ms" else None
    if not isinstance(s, MultiSphere) or label.endswith(" adv"):
        raise InvalidParameterError(
            f"label = {label!r}: must be a standard multi-sphere label (MS(8), MS(27), ...)",
            parameter="label",
        )
    return s


def face_contacts(label: str, edge: float = EDGE) -> int:
    """The sub-spheres of a clump's lowest layer: those that touch a plane at once, face
    first."""
    s = multi_sphere(label, edge)
    low = s.centres[:, 2] - s.radii
    return int(np.count_nonzero(np.isclose(low, low.min(), rtol=0, atol=1e-12 * edge)))


def predict_rebound(
    label: str,
    restitution: float = materials.TABLE1.restitution_pw,
    edge: float = EDGE,
) -> ReboundPrediction:
    """The rebound ratios a clump ``label`` face first on a plane must give in each code's
    convention (:class:`ReboundPrediction`)."""
    s = multi_sphere(label, edge)
    rho = materials.TABLE1.density
    big = s.volume * rho
    r = float(s.radii[0])
    if not np.allclose(s.radii, r):
        raise InvalidParameterError(f"label = {label!r}: members must be equal", "label")
    small = 4 / 3 * math.pi * r**3 * rho
    n = face_contacts(label, edge)
    z_o = tsuji_damping_ratio(restitution) * math.sqrt(n)
    z_y = no_attraction_damping_ratio(restitution) * math.sqrt(n * small / big)
    z_om = tsuji_damping_ratio(restitution) * math.sqrt(n * small / big)
    return ReboundPrediction(
        label=label,
        contacts=n,
        clump_mass=big,
        member_mass=small,
        restitution=restitution,
        zeta_ours=z_o,
        zeta_yade=z_y,
        zeta_ours_member_mass=z_om,
        ours=hertz_impact(z_o),
        yade=hertz_impact(z_y, attraction=False),
        ours_member_mass=hertz_impact(z_om),
    )


def member_mass_restitution(label: str, restitution: float, edge: float = EDGE) -> float:
    """The restitution that makes the engine damp each of a clump's sub-contacts with a member
    sphere's mass, as Yade does: its Tsuji ratio is ``restitution``'s times sqrt(m_member / M)
    (for a plane, m* = M becomes m_member; for two clumps M/2 becomes m_member / 2)."""
    s = multi_sphere(label, edge)
    r = float(s.radii[0])
    ratio = (4 / 3 * math.pi * r**3) / s.volume
    return restitution_for_tsuji_ratio(tsuji_damping_ratio(restitution) * math.sqrt(ratio))


def _hertz_k_no(radius: float, m: materials.StudyMaterials) -> float:
    """k_no = 4/3 Y* sqrt(R) of a sphere of ``radius`` (R = radius: the engine's sphere on a
    plane; Yade's plane contact takes R = radius / 2) on the wall material."""
    yp = 2 * m.shear_modulus_particle * (1 + m.poisson)
    yw = 2 * m.shear_modulus_wall * (1 + m.poisson)
    ystar = 1 / ((1 - m.poisson**2) / yp + (1 - m.poisson**2) / yw)
    return 4 / 3 * ystar * math.sqrt(radius)


# ---------------------------------------------------------------------------------------------
# The impact


def _clump_params(label: str, edge: float, m: materials.StudyMaterials) -> dict[str, Any]:
    s = multi_sphere(label, edge)
    return {
        "centres": s.centres.tolist(),
        "radii": s.radii.tolist(),
        "mass": s.volume * m.density,
        "inertia": [i * m.density for i in s.principal_inertia],
        "discretization": 0,
        "poisson": m.poisson,
        "density": m.density,
        "shear_modulus_particle": m.shear_modulus_particle,
        "shear_modulus_wall": m.shear_modulus_wall,
    }


@dataclass
class _ImpactSeries:
    t: NDArray[np.float64]
    v: NDArray[np.float64]
    rebound: float
    duration: float
    spin: float


def ms_impact_peer(
    scripts: Path,
    workdir: Path,
    binary: str | None = None,
    labels: tuple[str, ...] = MS_LABELS,
    speed: float = 0.01,
    gap: float = 1e-6,
    dt: float = materials.TABLE1.dt,
) -> PeerComparison:
    """Scene 1's clumps (MS labels) face first on a plane in both codes, and the engine again
    with member-mass damping; each code's rebound against its convention's 1D prediction, and
    the engine's member-mass run against its own, each within ``REBOUND_TOLERANCE``."""
    from ..scenes.impact import impact_case

    if not labels:
        raise InvalidParameterError("labels = (): give at least one MS label", "labels")
    for lb in labels:
        if parse_label(lb)[0] != "ms" or lb.endswith(" adv"):
            raise InvalidParameterError(
                f"labels: {lb!r} is not a standard multi-sphere label (MS(8), MS(27), ...)",
                parameter="labels",
            )
    if not (speed > 0 and dt > 0 and gap >= 0):
        raise InvalidParameterError(
            f"speed = {speed}, dt = {dt}, gap = {gap}: speed and dt must be > 0, gap >= 0",
            parameter="speed" if not speed > 0 else ("dt" if not dt > 0 else "gap"),
        )
    m = materials.TABLE1
    e = m.restitution_pw
    curves: dict[str, dict[str, Curve]] = {}
    metrics: list[Metric] = []
    predictions: dict[str, Any] = {}
    wall_o = loop_o = 0.0
    steps_o = 0
    timings: list[CodeTiming] = []
    yade_mass: dict[str, Any] = {}
    for lb in labels:
        pred = predict_rebound(lb, e)
        e_member = member_mass_restitution(lb, e)
        t0 = time.perf_counter()
        ours = impact_case(lb, speed=speed, dt=dt, gap=gap)
        wall_o += time.perf_counter() - t0
        loop_o += ours.wall_seconds
        steps_o += ours.steps
        om = impact_case(lb, speed=speed, dt=dt, gap=gap, m=replace(m, restitution_pw=e_member))
        params = _clump_params(lb, EDGE, m) | {
            "restitution": e,
            "speed": speed,
            "gap": gap,
            "dt": dt,
            "max_steps": int((gap / speed + 0.01) / dt),
        }
        yr = run_yade(
            scripts / "ms_impact.py",
            params,
            workdir / lb.strip("()").replace("(", "_"),
            "impact.json",
            1,
            binary,
        )
        timings.append(yr.timing)
        y = yr.output
        if not y["ended"]:
            raise PeerRunError(f"ms_impact {lb}: Yade's contact had not ended in the run")
        t_y = np.asarray(y["time"])
        v_y = np.asarray(y["vz"]) / speed
        yade = _ImpactSeries(
            t_y,
            v_y,
            float(v_y[-1]),
            float(t_y[-1] - dt),
            float(np.linalg.norm(y["angular_velocity"][-1])),
        )
        yade_mass[lb] = {
            "yade_own_mass_discretization_0": y["yade_mass"],
            "yade_own_inertia_discretization_0": y["yade_inertia"],
            "mass_used": y["mass"],
            "inertia_used": y["inertia"],
            "member_mass": y["member_mass"],
            "plane_contact_radii": y["contact_radii"],
        }
        curves[lb] = {
            OURS: Curve(ours.time_s * 1e3, ours.velocity_ratio),
            OURS_MEMBER: Curve(om.time_s * 1e3, om.velocity_ratio),
            YADE: Curve(t_y * 1e3, v_y),
        }
        r = float(multi_sphere(lb).radii[0])
        n = pred.contacts
        k_o = n * _hertz_k_no(r, m)
        k_y = n * _hertz_k_no(r / 2, m)
        dur_o = contact_duration(pred.ours.duration, pred.clump_mass, k_o, speed)
        dur_y = contact_duration(pred.yade.duration, pred.clump_mass, k_y, speed)
        dur_tol = 2 * dt * 1e3  # ms: each code counts the contact in whole steps
        metrics += [
            Metric(f"{lb} rebound", ours.rebound_ratio, yade.rebound, None),
            Metric(
                f"{lb} rebound, 1D prediction",
                pred.ours.rebound,
                pred.yade.rebound,
                None,
                columns=("clump-mass damping", "member-mass damping"),
            ),
            Metric(
                f"{lb} rebound vs its prediction",
                ours.rebound_ratio,
                pred.ours.rebound,
                REBOUND_TOLERANCE,
                columns=(OURS, "1D model"),
            ),
            Metric(
                f"{lb} rebound vs its prediction",
                pred.yade.rebound,
                yade.rebound,
                REBOUND_TOLERANCE,
                columns=("1D model", YADE),
            ),
            Metric(
                f"{lb} rebound, member-mass damping",
                om.rebound_ratio,
                pred.ours_member_mass.rebound,
                REBOUND_TOLERANCE,
                columns=(OURS_MEMBER, "1D model"),
            ),
            Metric(
                f"{lb} contact duration",
                ours.contact_duration_s * 1e3,
                yade.duration * 1e3,
                None,
                "ms",
            ),
            Metric(
                f"{lb} contact duration vs its prediction",
                ours.contact_duration_s * 1e3,
                dur_o * 1e3,
                dur_tol,
                "ms",
                columns=(OURS, "1D model, R* = r"),
            ),
            Metric(
                f"{lb} contact duration vs its prediction",
                dur_y * 1e3,
                yade.duration * 1e3,
                dur_tol,
                "ms",
                columns=("1D model, R* = r / 2", YADE),
            ),
        ]
        predictions[lb] = pred.as_dict() | {
            "engine_member_mass_restitution": e_member,
            "duration_s": {OURS: dur_o, YADE: dur_y},
            "yade_spin_after_rebound": yade.spin,
        }
    n_lb = len(labels)
    return PeerComparison(
        case="ms_impact",
        peer=YADE,
        title=f"Multi-sphere impact face first at {speed:g} m/s: {OURS} and {YADE}, one core each",
        curves=curves,
        axes={lb: ("time since first contact [ms]", f"{lb}: v_z / |v_pre|") for lb in labels},
        metrics=metrics,
        timing={
            OURS: CodeTiming(OURS, wall_o, loop_o, steps_o, steps_o),
            YADE: CodeTiming(
                YADE,
                sum(t.wall_seconds for t in timings),
                sum(t.loop_seconds for t in timings),
                sum(t.steps for t in timings),
                sum(t.particle_steps for t in timings),
            ),
        },
        parameters={
            "labels": list(labels),
            "speed": speed,
            "gap": gap,
            "dt": dt,
            "restitution_pw": e,
            "predictions": predictions,
            "yade_clumps": yade_mass,
            "runs": n_lb,
        },
        notes=[
            "e_pw = 0.5, frictionless, no gravity; Yade's clumps given the engine's exact "
            "union mass and inertia; the engine damps each sub-contact with the clump's mass, "
            "Yade with the member sphere's and without attraction at the end of contact; "
            "1D prediction: one Hertz contact with each convention's effective damping ratio",
        ],
    )


# ---------------------------------------------------------------------------------------------
# The settled packing


@dataclass(frozen=True)
class PackingMeasures:
    """One settled bed, measured on its member spheres alone (the same function for both
    codes): ``bed_height`` (m), the mean over columns one edge wide of the highest member top
    in the column; ``porosity``, 1 − the solid fraction of the central box (one edge in from the
    side walls, from one edge above the floor to one edge below the bed height), by ``samples``
    uniform random points (seeded: the same for every bed) tested against the members
    (standard error sqrt(φ(1 − φ) / samples), 5e-4 for a million); ``coordination``: 2 × clump
    pairs in contact / clumps; ``z``, ``solid_fraction``: the central column's profile in
    slices r/5 thick, samples / 200 points each."""

    bed_height: float
    porosity: float
    coordination: float
    z: NDArray[np.float64]
    solid_fraction: NDArray[np.float64]


def packing_measures(
    members: NDArray[np.float64],
    radius: float,
    side: float,
    pairs: int,
    edge: float = EDGE,
    samples: int = 1_000_000,
) -> PackingMeasures:
    """:class:`PackingMeasures` of clumps whose member centres are ``members`` (n, k, 3), all
    of ``radius``, in a box of ``side`` with ``pairs`` clump pairs in contact."""
    from scipy.spatial import cKDTree

    c = np.asarray(members, dtype=np.float64)
    if c.ndim != 3 or c.shape[2] != 3 or c.shape[0] == 0:
        raise InvalidParameterError(
            f"members has shape {c.shape}: must be (clumps, members, 3)", parameter="members"
        )
    if not (radius > 0 and side > 2 * edge):
        raise InvalidParameterError(
            f"radius = {radius}, side = {side}: radius > 0 and side > 2 edges", "side"
        )
    pts = c.reshape(-1, 3)
    ncol = max(1, int(side // edge))
    w = side / ncol
    ix = np.clip((pts[:, 0] // w).astype(int), 0, ncol - 1)
    iy = np.clip((pts[:, 1] // w).astype(int), 0, ncol - 1)
    tops = np.full((ncol, ncol), np.nan)
    np.fmax.at(tops, (ix, iy), pts[:, 2] + radius)
    height = float(np.nanmean(tops))
    lo, hi = edge, side - edge
    z_lo, z_hi = edge, height - edge
    if not z_hi > z_lo:
        raise InvalidParameterError(
            f"bed height {height:.3e} m: under two edges, no core to measure", "members"
        )
    tree = cKDTree(pts)
    rng = np.random.default_rng(0)  # the same points for every bed: unbiased, not aliased

    def solid(q: NDArray[np.float64]) -> float:
        d, _ = tree.query(q, k=1, distance_upper_bound=radius)
        return float(np.mean(d <= radius))

    core = rng.uniform((lo, lo, z_lo), (hi, hi, z_hi), size=(samples, 3))
    h = radius / 5
    zs = np.arange(h / 2, height, h)
    per = max(1, samples // 200)
    frac = np.array(
        [solid(np.column_stack([rng.uniform(lo, hi, (per, 2)), np.full(per, z)])) for z in zs]
    )
    return PackingMeasures(
        bed_height=height,
        porosity=1.0 - solid(core),
        coordination=2.0 * pairs / c.shape[0],
        z=zs,
        solid_fraction=frac,
    )


def member_centres(
    positions: NDArray[np.float64], quaternions: NDArray[np.float64], body: NDArray[np.float64]
) -> NDArray[np.float64]:
    """World centres (n, k, 3) of the members at ``body`` (k, 3, the clump's frame) of clumps
    at ``positions`` (n, 3) turned by ``quaternions`` (n, 4, [w, x, y, z])."""
    q = np.repeat(np.asarray(quaternions)[:, None, :], body.shape[0], axis=1)
    b = np.broadcast_to(body, (positions.shape[0],) + body.shape)
    return np.asarray(positions)[:, None, :] + rotate(q, b)


def packing_fill(
    label: str, dims: tuple[int, int, int], seed: int = 1, edge: float = EDGE
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """The start both codes share: centres on a simple cubic lattice of spacing 2.08 bounding
    radii, each moved by up to ±0.035 of them, random orientations (seeded), in a box of side
    dims[0] × spacing (the cost bed's fill); returns positions, quaternions and the side."""
    if len(dims) != 3 or min(dims) < 1 or dims[0] != dims[1]:
        raise InvalidParameterError(
            f"dims = {dims}: must be (n, n, m) with n, m >= 1", parameter="dims"
        )
    rb = study_shape(label, edge).bounding_radius
    s = 2.08 * rb
    rng = np.random.default_rng(seed)
    nx, ny, nz = dims
    ii, jj, kk = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = (np.stack([ii, jj, kk], -1).reshape(-1, 3) + 0.5) * s
    pos += rng.uniform(-0.035 * rb, 0.035 * rb, size=pos.shape)
    return pos, random_quaternions(rng, pos.shape[0]), nx * s


@dataclass
class _Bed:
    """One code's settled bed: the series and what the end is measured by."""

    t: NDArray[np.float64]
    ke: NDArray[np.float64]
    measures: PackingMeasures
    wall_load: float  # the walls' vertical load over the bed's weight
    timing: CodeTiming
    dt_over_limit: float = math.nan
    yade_mass: float = math.nan  # Yade's own clump mass (discretization 0)


def _our_bed(
    label: str,
    pos: NDArray[np.float64],
    quat: NDArray[np.float64],
    side: float,
    m: materials.StudyMaterials,
    dt: float,
    steps: int,
    every: int,
    name: str,
) -> _Bed:
    from ..world import World

    t0 = time.perf_counter()
    w = World(dt=dt, gravity=(0.0, 0.0, -9.81), time_step="warn")
    mp, mw = materials.setup(w, m)
    w.ms_rule = "standard"
    shape = multi_sphere(label)
    sid = w.add_shape(shape)
    w.add_particles(sid, mp, pos, quaternions=quat)
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    w.add_plane((0, 0, 0), (1, 0, 0), mw)
    w.add_plane((0, 0, 0), (0, 1, 0), mw)
    w.add_plane((side, side, 0), (-1, 0, 0), mw)
    w.add_plane((side, side, 0), (0, -1, 0), mw)
    ts, ke = [0.0], [w.kinetic_energy()]
    loop = 0.0
    for _ in range(steps // every):
        s0 = time.perf_counter()
        w.step(every)
        loop += time.perf_counter() - s0
        ts.append(w.time)
        ke.append(w.kinetic_energy())
    c = w.contacts()
    pp = c["wall"] < 0
    pairs = len({(int(a), int(b)) for a, b in zip(c["i"][pp], c["j"][pp], strict=True)})
    mem = member_centres(w.positions, w.quaternions, np.asarray(shape.centres))
    meas = packing_measures(mem, float(shape.radii[0]), side, pairs)
    weight = float(w.masses.sum()) * 9.81
    load = abs(float(w.wall_forces[:, 2].sum())) / weight
    rec = w.time_step_record()
    n = w.n_particles
    return _Bed(
        np.array(ts),
        np.array(ke),
        meas,
        load,
        CodeTiming(name, time.perf_counter() - t0, loop, w.steps, w.steps * n),
        float(rec["ratio_max"]),
    )


PACKING_TOLERANCE = 0.03
"""How far the codes' mean bed height and porosity may differ (relative): single fills of the
360-clump MS(8) bed spread by 2-3 % in each code (seeds 1-3; the fills diverge chaotically in
the first impacts), so a difference of means is resolved to about this."""


def _packing_seed(
    scripts: Path,
    workdir: Path,
    binary: str | None,
    label: str,
    dims: tuple[int, int, int],
    seed: int,
    m: materials.StudyMaterials,
    dt: float,
    steps: int,
    every: int,
    member_damping: bool,
) -> dict[str, _Bed]:
    pos, quat, side = packing_fill(label, dims, seed)
    shape = multi_sphere(label)
    body = np.asarray(shape.centres)
    radius = float(shape.radii[0])
    beds = {OURS: _our_bed(label, pos, quat, side, m, dt, steps, every, OURS)}
    if member_damping:
        mm = replace(
            m,
            restitution_pp=member_mass_restitution(label, m.restitution_pp),
            restitution_pw=member_mass_restitution(label, m.restitution_pw),
        )
        beds[OURS_MEMBER] = _our_bed(label, pos, quat, side, mm, dt, steps, every, OURS_MEMBER)
    params = _clump_params(label, EDGE, m) | {
        "clumps": member_centres(pos, quat, body).tolist(),
        "radius": radius,
        "restitution_pp": m.restitution_pp,
        "restitution_pw": m.restitution_pw,
        "friction_pp": m.friction_pp,
        "friction_pw": m.friction_pw,
        "gravity": [0.0, 0.0, -9.81],
        "side": side,
        "dt": dt,
        "steps": steps,
        "every": every,
    }
    del params["centres"], params["radii"]
    yr = run_yade(
        scripts / "ms_packing.py",
        params,
        workdir / f"seed{seed}",
        "packing.json",
        pos.shape[0],
        binary,
    )
    y = yr.output
    weight = float(np.sum(y["mass"])) * 9.81
    beds[YADE] = _Bed(
        np.asarray(y["time"]),
        np.asarray(y["kinetic_energy"]),
        packing_measures(np.asarray(y["members"]), radius, side, len(y["pairs"])),
        abs(float(np.sum(y["wall_load_z"]))) / weight,
        yr.timing,
        yade_mass=float(y["yade_mass"][0]),
    )
    return beds


def ms_packing_peer(
    scripts: Path,
    workdir: Path,
    binary: str | None = None,
    label: str = "MS(8)",
    dims: tuple[int, int, int] = (6, 6, 10),
    settle_time: float = 0.3,
    dt: float = 5e-6,
    every: int = 200,
    seeds: Sequence[int] = (1,),
    member_damping: bool = True,
) -> PeerComparison:
    """Clumps ``label`` settling from the same fill (:func:`packing_fill`, one per seed) in
    both codes for ``settle_time`` s at a fixed ``dt``, the study's materials (Table 1);
    sampled every ``every`` steps. ``member_damping``: also run the engine with member-mass
    damping (its restitutions from :func:`member_mass_restitution`). Compared, as the means
    over ``seeds``: bed height and porosity (within ``PACKING_TOLERANCE``), mean coordination,
    the kinetic energy at the end, the walls' vertical load over the weight; drawn: the first
    seed's kinetic energy and solid-fraction profile."""
    multi_sphere(label)
    if not (settle_time > 0 and dt > 0):
        raise InvalidParameterError(
            f"settle_time = {settle_time}, dt = {dt}: must be > 0",
            parameter="settle_time" if not settle_time > 0 else "dt",
        )
    if every < 1:
        raise InvalidParameterError(f"every = {every}: must be >= 1", parameter="every")
    if not seeds:
        raise InvalidParameterError("seeds = (): give at least one seed", parameter="seeds")
    m = materials.TABLE1
    steps = int(math.ceil(settle_time / dt / every)) * every
    runs = [
        _packing_seed(
            scripts, workdir, binary, label, dims, int(sd), m, dt, steps, every, member_damping
        )
        for sd in seeds
    ]
    codes = list(runs[0])
    n = int(np.prod(dims))
    side = packing_fill(label, dims, int(seeds[0]))[2]

    def mean(code: str, what: str) -> float:
        vals = [getattr(r[code].measures, what) for r in runs]
        return float(np.mean(vals)) * (1e3 if what == "bed_height" else 1.0)

    def mean_bed(code: str, what: str) -> float:
        return float(np.mean([getattr(r[code], what) for r in runs]))

    ns = len(runs)
    tag = f" (mean of {ns} fills)" if ns > 1 else ""
    metrics = []
    for code in codes:
        if code == YADE:
            continue
        cols = None if code == OURS else (code, YADE)
        suffix = "" if code == OURS else ", member-mass damping"
        # (name, measure, tolerance, unit); the judged ones are relative
        for name, what, tol, unit in (
            ("bed height", "bed_height", PACKING_TOLERANCE, "mm"),
            ("porosity of the core", "porosity", PACKING_TOLERANCE, ""),
            ("mean coordination", "coordination", None, ""),
        ):
            metrics.append(
                Metric(
                    f"{name}{suffix}{tag}",
                    mean(code, what),
                    mean(YADE, what),
                    tol,
                    unit,
                    relative=tol is not None,
                    columns=cols,
                )
            )
    metrics += [
        Metric(
            "kinetic energy at the end",
            float(np.mean([r[OURS].ke[-1] for r in runs])),
            float(np.mean([r[YADE].ke[-1] for r in runs])),
            None,
            "J",
        ),
        Metric(
            "walls' vertical load / weight",
            mean_bed(OURS, "wall_load"),
            mean_bed(YADE, "wall_load"),
            None,
        ),
    ]
    first = runs[0]
    timing = {
        c: CodeTiming(
            c,
            sum(r[c].timing.wall_seconds for r in runs),
            sum(r[c].timing.loop_seconds for r in runs),
            sum(r[c].timing.steps for r in runs),
            sum(r[c].timing.particle_steps for r in runs),
        )
        for c in codes
    }
    return PeerComparison(
        case="ms_packing",
        peer=YADE,
        title=f"{n} {label} clumps settling in a box: {OURS} and {YADE}, one core each",
        curves={
            "kinetic_energy": {k: Curve(b.t, b.ke) for k, b in first.items()},
            "solid_fraction": {
                k: Curve(b.measures.solid_fraction, b.measures.z * 1e3) for k, b in first.items()
            },
        },
        axes={
            "kinetic_energy": ("time [s]", f"kinetic energy [J] (seed {seeds[0]})"),
            "solid_fraction": (
                "solid fraction of the central column",
                f"height z [mm] (seed {seeds[0]})",
            ),
        },
        log_y=("kinetic_energy",),
        metrics=metrics,
        timing=timing,
        parameters={
            "label": label,
            "clumps": n,
            "spheres_per_clump": multi_sphere(label).n_spheres,
            "dims": list(dims),
            "side": side,
            "settle_time": steps * dt,
            "dt": dt,
            "every": every,
            "seeds": [int(sd) for sd in seeds],
            "materials": m.as_dict(),
            "dt_over_limit_max": {
                k: [r[k].dt_over_limit for r in runs] for k in codes if k != YADE
            },
            "member_mass_restitution": (
                {
                    "pp": member_mass_restitution(label, m.restitution_pp),
                    "pw": member_mass_restitution(label, m.restitution_pw),
                }
                if member_damping
                else None
            ),
            "per_seed": {
                k: {
                    "bed_height": [r[k].measures.bed_height for r in runs],
                    "porosity": [r[k].measures.porosity for r in runs],
                    "coordination": [r[k].measures.coordination for r in runs],
                    "wall_load_over_weight": [r[k].wall_load for r in runs],
                    "kinetic_energy_end": [float(r[k].ke[-1]) for r in runs],
                }
                for k in codes
            },
            "yade_own_mass_discretization_0": first[YADE].yade_mass,
            "mass_used": multi_sphere(label).volume * m.density,
        },
        notes=[
            f"{label}, {n} clumps, each fill the same in both codes (seeds {list(seeds)}), "
            f"{steps * dt:g} s at dt = {dt:g} s; Table 1 materials; Yade's clumps given the "
            "engine's exact union mass and inertia; porosity: the core one edge in from the "
            "walls, floor and surface; the engine damps with the clumps' masses, Yade with the "
            "members'",
        ],
    )
