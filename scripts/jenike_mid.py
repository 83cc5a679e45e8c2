"""A half-size Jenike cell, dense and loose, for the shapes given on the command line.

    RAYON_NUM_THREADS=1 python scripts/jenike_mid.py OUT "SQ(N4)" "MS(8)" [--packings dense loose]

The full cell (60 mm, 15 + 15 mm, 2 mm/s to D = 6 mm) takes 6–10 h per shape and packing on two
cores, so the study's dense-against-loose trends were measured in a cell of half the size
(30 mm, 7.5 + 7.5 mm: an eighth of the particles) with the ring at 20 mm/s, still quasi-static
(inertial number about 5e-3 with the shear band ~5 mm thick), to the full run's D = 6 mm. Every
shape and packing is one case on its own process. Writes what the scene's save writes
(OUT/jenike.json, .png, the fields) and prints its table and the dilation the study compares.
"""

import argparse
from pathlib import Path

import numpy as np

from dem_shapes.scenes.jenike import PACKINGS, JenikeConfig, jenike


def main() -> None:
    """The cases, one per shape and packing (spawned processes need the guard below)."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("out", type=Path)
    p.add_argument("labels", nargs="+", help='shape labels, e.g. "SQ(N4)" "MS(8)"')
    p.add_argument("--packings", nargs="+", choices=PACKINGS, default=PACKINGS)
    p.add_argument("--seed", type=int, default=1, help="the fill's seed (a replicate)")
    a = p.parse_args()
    res = jenike(
        JenikeConfig.half(),
        labels=tuple(a.labels),
        packings=tuple(a.packings),
        seed=a.seed,
        processes=2,
    )
    a.out.mkdir(parents=True, exist_ok=True)
    res.save(a.out)
    print(res.table())
    print("shape      packing  lid min mm (at D)   lid at D=6 mm  volume change %")
    for (lb, pk), c in res.cases.items():
        D = c.displacement * 1e3
        lid = c.lid_displacement * 1e3
        k = int(np.argmin(lid))
        vol = 100 * ((1 - c.porosity_initial) / (1 - c.porosity_final) - 1)
        print(f"{lb:10s} {pk:7s} {lid[k]:+.3f} ({D[k]:.2f})     {lid[-1]:+.3f}        {vol:+.2f}")


if __name__ == "__main__":
    main()
