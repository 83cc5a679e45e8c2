"""What the Jenike cell's τ is made of (issue 35, item 4): each shape's shear test with every
wall's load recorded (``JenikeCase.force_balance``), reduced over the second half of the stroke
to each moving wall's share of τ, the normal stress on the split plane against the lid's σ_v,
Φ_p from either, and how well Newton's balance of the walls closes.

    python benches/jenike_force_balance.py [--variant quick|half|study] [--out DIR]
        [--cases "sphere dense" "SQ(N4) dense" ...]

Writes DIR/jenike_force_balance.json and prints the table. The quick cell takes about a minute
for the four default cases on one core.
"""

import argparse
import json
import os
from pathlib import Path

import numpy as np

os.environ.setdefault("RAYON_NUM_THREADS", "1")

from dem_shapes.scenes.jenike import JenikeConfig, jenike_case  # noqa: E402

CASES = ("sphere dense", "sphere loose", "SQ(N4) dense", "MS(8) dense")


def summary(c, cfg):
    b = c.force_balance
    half = b.displacement >= 0.5 * b.displacement.max()
    k = int(np.argmax(c.tau))
    tau_a = np.abs(c.tau[half]).mean() * cfg.area
    return {
        "particles": c.particles,
        "tau_mean_kpa": float(c.tau[half].mean()) / 1e3,
        "tau_max_kpa": float(c.tau_max) / 1e3,
        "tau_parts_mean_kpa": {w: float(v[half].mean()) / 1e3 for w, v in b.tau_parts.items()},
        "lid_load_n": float(c.lid_load[half].mean()),
        "ring_carries_n": float(b.ring_carries[half].mean()),
        "sigma_v_kpa": cfg.normal_stress / 1e3,
        "sigma_plane_kpa": float(b.sigma_plane[half].mean()) / 1e3,
        "sigma_plane_at_peak_kpa": float(b.sigma_plane[k]) / 1e3,
        "phi_p_sigma_v_deg": float(c.peak_friction_angle_deg),
        "phi_p_sigma_plane_deg": float(np.degrees(np.arctan(c.tau_max / b.sigma_plane[k]))),
        "horizontal_residual_over_tau_area": float(np.abs(b.horizontal_residual[half]).mean())
        / tau_a,
        "vertical_residual_over_lid_load": float(np.abs(b.vertical_residual[half]).mean())
        / float(c.lid_load[half].mean()),
        "weight_n": b.weight,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", default="quick", choices=["quick", "half", "study"])
    ap.add_argument("--out", default=".")
    ap.add_argument("--cases", nargs="+", default=list(CASES))
    args = ap.parse_args()
    base = JenikeConfig.preset(args.variant)
    rows = {}
    for case in args.cases:
        label, packing = case.rsplit(" ", 1)
        cfg = base.with_overrides(labels=(label,))
        rows[case] = summary(jenike_case((label, packing, cfg, False, None, False)), cfg)
        r = rows[case]
        p = r["tau_parts_mean_kpa"]
        print(
            f"{case:16s} N {r['particles']:5d}  tau {r['tau_mean_kpa']:6.2f} kPa = ring "
            f"{p['ring']:6.2f} + flange {p['ring_flange']:5.2f} + lid {p['lid']:5.2f};  "
            f"sigma_plane {r['sigma_plane_kpa']:6.2f} kPa (sigma_v {r['sigma_v_kpa']:.0f});  "
            f"Phi_p {r['phi_p_sigma_v_deg']:4.1f} (sigma_v) / {r['phi_p_sigma_plane_deg']:4.1f} "
            f"(plane);  residuals {r['horizontal_residual_over_tau_area']:.1%} / "
            f"{r['vertical_residual_over_lid_load']:.1%}",
            flush=True,
        )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    doc = {"variant": args.variant, "area_m2": base.area, "cases": rows}
    (out / "jenike_force_balance.json").write_text(json.dumps(doc, indent=1))


if __name__ == "__main__":
    main()
