"""Speed of the numpy coarse-graining at the silo's size (issue 9): 21 000 particles in the
100 x 10 x 200 mm box, a 100 x 200 x-z grid averaged over y, w = 1.5 d (d = 2 mm), Gaussian cut
at 3 w and Lucy, with and without the ~3 contacts per particle of a packing.

    python benches/coarse_grain.py
"""

import time

import numpy as np
from scipy.spatial import cKDTree

from dem_shapes.analysis import Grid, Snapshot, coarse_grain


def packing(rng, n=21000, box=(0.1, 0.01, 0.2)):
    h = (np.prod(box) / n) ** (1 / 3)
    axes = [np.arange(h / 2, b, h) for b in box]
    pos = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)[:n]
    pos += rng.normal(scale=0.05 * h, size=pos.shape)
    i, j = cKDTree(pos).query_pairs(1.08 * h, output_type="ndarray").T
    f = rng.normal(size=(i.size, 3))
    return pos, {"i": i, "j": j, "point": 0.5 * (pos[i] + pos[j]), "force": f}, h


def main():
    rng = np.random.default_rng(0)
    pos, c, h = packing(rng)
    snap0 = Snapshot(pos, rng.normal(size=pos.shape), np.full(len(pos), 1e-5))
    snap = Snapshot(pos, snap0.velocities, snap0.masses, c)
    grid = Grid.regular((0, 0), (0.1, 0.2), (100, 200), dims=(0, 2), depth=0.01)
    print(f"{len(pos)} particles, {c['i'].size} contacts, spacing {h * 1e3:.2f} mm, grid 100 x 200")
    for kernel in ("gaussian", "lucy"):
        for label, s, nq in (
            ("particles only", snap0, 4),
            ("with contacts", snap, 4),
            ("with contacts", snap, 2),
        ):
            t = time.perf_counter()
            coarse_grain(grid, s, kernel, width=3e-3, quadrature=nq)
            dt = time.perf_counter() - t
            print(f"{kernel:8s} {label:15s} quadrature {nq}: {dt:6.2f} s per snapshot")


if __name__ == "__main__":
    main()
