"""Shrink a scene's result JSON to a summary small enough to keep in git.

    python3 scripts/summarise_json.py FULL.json OUT.json [--points 61]

A scene's `SCENE.json` (`dem-shapes run`, `scripts/full_run.py`, `scripts/jenike_mid.py`) holds
every curve at its sampling rate and, for the Jenike scene, one entry per particle. The summary
keeps every scalar and short list as it is, keeps each long curve at POINTS evenly spaced samples
(curves of one case sampled alike, first and last sample included, so they still form a table),
keeps the per-particle rotation arrays at 4 significant digits (so that the summary still reads
back with `JenikeResult.from_json` and `dem-shapes combine`), and adds the rotation statistics
`docs/results/README.md` quotes:

- `rotation_median_turns`: the median |θ_i| (turns);
- `rotation_profile`: mean |θ_i| per 2 mm height bin (`bin_bottom_m`, `mean_turns`, `count`);
- `rotation_top10_height_iqr_m`: the interquartile range of the heights of the particles whose
  |θ_i| is in the top 10 %, the thickness of the rotation band.

For the Jenike cases it also adds `tau_at_d_pa` and `lid_at_d_m`: τ and the lid's displacement
at D = 1, 1.5, 2, 3, 4, 5, 6 mm (linear interpolation), and the lid's lowest point and where it is.
Only the standard library is used, so it runs without the package installed.
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
from pathlib import Path
from typing import Any

PER_PARTICLE = ("rotation_turns", "rotation_heights_m")
D_MM = (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0)


def _is_curve(v: Any, n: int) -> bool:
    return isinstance(v, list) and len(v) > n and all(isinstance(x, (int, float)) for x in v)


def _quantile(xs: list[float], q: float) -> float:
    s = sorted(xs)
    k = q * (len(s) - 1)
    lo = int(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def _interp(x: list[float], y: list[float], x0: float) -> float | None:
    for i in range(1, len(x)):
        if x[i] >= x0:
            f = (x0 - x[i - 1]) / (x[i] - x[i - 1]) if x[i] != x[i - 1] else 0.0
            return y[i - 1] + f * (y[i] - y[i - 1])
    if len(x) > 1 and x0 - x[-1] <= x[-1] - x[-2]:  # the end of the stroke, within one sample
        return y[-1]
    return None


def _rotation(turns: list[float], heights: list[float]) -> dict[str, Any]:
    th = _quantile(turns, 0.9)
    top = [h for t, h in zip(turns, heights, strict=True) if t >= th]
    bins: dict[int, list[float]] = {}
    for t, h in zip(turns, heights, strict=True):
        bins.setdefault(int(h // 2e-3), []).append(t)
    return {
        "rotation_median_turns": statistics.median(turns),
        "rotation_top10_height_iqr_m": [_quantile(top, 0.25), _quantile(top, 0.75)],
        "rotation_profile": {
            "bin_bottom_m": [round(k * 2e-3, 6) for k in sorted(bins)],
            "mean_turns": [statistics.fmean(bins[k]) for k in sorted(bins)],
            "count": [len(bins[k]) for k in sorted(bins)],
        },
    }


def summarise(o: Any, points: int) -> Any:
    if isinstance(o, list):
        return [summarise(v, points) for v in o]
    if not isinstance(o, dict):
        return o
    out: dict[str, Any] = {}
    if all(k in o for k in PER_PARTICLE):
        out.update(_rotation(o["rotation_turns"], o["rotation_heights_m"]))
    if "shear_displacement_m" in o and "tau_pa" in o:
        d = [v * 1e3 for v in o["shear_displacement_m"]]
        lid = o.get("lid_displacement_m", [])
        out["tau_at_d_pa"] = {f"{x:g}": _interp(d, o["tau_pa"], x) for x in D_MM}
        if lid:
            out["lid_at_d_m"] = {f"{x:g}": _interp(d, lid, x) for x in D_MM}
            k = min(range(len(lid)), key=lid.__getitem__)
            out["lid_lowest_m"] = lid[k]
            out["lid_lowest_at_d_m"] = o["shear_displacement_m"][k]
    lengths = {len(v) for k, v in o.items() if _is_curve(v, points) and k not in PER_PARTICLE}
    index = {
        n: sorted({round(i * (n - 1) / (points - 1)) for i in range(points)}) for n in lengths
    }
    for k, v in o.items():
        if k in PER_PARTICLE and isinstance(v, list):
            out[k] = [float(f"{x:.4g}") for x in v]
        elif _is_curve(v, points) and len(v) in index:
            out[k] = [v[i] for i in index[len(v)]]
        else:
            out[k] = summarise(v, points)
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("full", type=Path)
    p.add_argument("out", type=Path)
    p.add_argument("--points", type=int, default=61)
    a = p.parse_args()
    res = summarise(json.loads(a.full.read_text()), a.points)
    res["summary"] = (
        f"written by scripts/summarise_json.py from the run's full {a.full.name}: curves kept at "
        f"{a.points} evenly spaced samples, per-particle rotations at 4 significant digits"
    )
    text = json.dumps(res, indent=1)
    # lists of numbers on one line each
    text = re.sub(r"\[[-+0-9.eE,\snul]*\]", lambda m: re.sub(r"\s+", " ", m.group(0)), text)
    a.out.write_text(text + "\n")
    print(f"{a.full} ({a.full.stat().st_size} B) -> {a.out} ({a.out.stat().st_size} B)")


if __name__ == "__main__":
    main()
