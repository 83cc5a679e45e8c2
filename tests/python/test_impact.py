"""Scene 1: particle–wall impact, against the closed forms it must reproduce."""

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy import integrate

import dem_shapes as ds
from dem_shapes.scenes import impact
from dem_shapes.scenes.impact import impact_case


def test_sphere_and_sq_rebound_equals_e_for_every_n():
    res = impact(labels=["sphere"] + [f"SQ(N{n})" for n in range(2, 11)], progress=False)
    for label, e in res.rebound_ratios.items():
        assert e == pytest.approx(0.5, rel=0.01), label


def test_standard_ms_falls_and_advanced_ms_restores_e():
    labels = ["MS(8)", "MS(27)", "MS(64)", "MS(8) adv", "MS(27) adv", "MS(64) adv", "MS(125) adv"]
    r = impact(labels=labels, progress=False).rebound_ratios
    assert r["MS(8)"] > r["MS(27)"] > r["MS(64)"]
    assert r["MS(8)"] < 0.45
    for k in (8, 27, 64, 125):
        assert r[f"MS({k}) adv"] == pytest.approx(0.5, rel=0.03)


def test_sq_velocity_peaks_above_the_rebound_then_dips():
    # The study's Fig. 4: the velocity rises to a maximum and dips slightly at the end of contact,
    # where damping outweighs the spring.
    c = impact_case("SQ(N6)")
    assert c.peak_velocity_ratio > c.rebound_ratio
    assert c.velocity_ratio[0] == pytest.approx(-1.0, abs=0.01)


def test_undamped_impact_matches_hertz_closed_form():
    v0, r, dt = 0.01, 1e-3, 2e-7
    w = ds.World(dt=dt)
    mp, mw = ds.materials.setup(w)
    w.set_pair(mp, mw, 1.0, 0.0)
    sid = w.add_shape(ds.Sphere(r))
    w.add_particles(sid, mp, [[0, 0, r + 1e-8]], velocities=[[0, 0, -v0]])
    w.add_plane((0, 0, 0), (0, 0, 1), mw)
    m = w.masses[0]
    G, nu = ds.materials.TABLE1.shear_modulus_particle, ds.materials.TABLE1.poisson
    Yp, Yw = 2 * G * (1 + nu), 2 * ds.materials.TABLE1.shear_modulus_wall * (1 + nu)
    ystar = 1 / ((1 - nu**2) / Yp + (1 - nu**2) / Yw)
    dmax = (15 * m * v0**2 / (16 * ystar * np.sqrt(r))) ** 0.4
    t_c = 2 * dmax / v0 * integrate.quad(lambda x: 1 / np.sqrt(1 - x**2.5), 0, 1)[0]
    steps, peak, started = 0, 0.0, False
    for _ in range(20000):
        w.step(1)
        c = w.contacts()
        if c["i"].size:
            started = True
            steps += 1
            peak = max(peak, c["overlap"].max())
        elif started:
            break
    assert peak == pytest.approx(dmax, rel=0.02)
    assert steps * dt == pytest.approx(t_c, rel=0.02)


def test_cli_writes_the_output_convention(tmp_path):
    out = tmp_path / "res"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "dem_shapes",
            "run",
            "impact",
            "--quick",
            "--out",
            str(out),
            "--no-progress",
        ],
        check=True,
        capture_output=True,
    )
    doc = json.loads((out / "impact.json").read_text())
    assert (out / "impact.png").stat().st_size > 10_000
    assert {"results", "config", "timing"} <= doc.keys()
    assert doc["results"]["SQ(N6)"]["rebound_ratio"] == pytest.approx(0.5, rel=0.01)
    assert "MS(27) adv" in doc["results"]
    assert doc["timing"]["wall_seconds"] > 0 and doc["timing"]["particles"] == 1
    assert doc["config"]["speed"] == 0.01 and doc["config"]["variant"] == "quick"
