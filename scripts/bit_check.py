"""Step a world checkpoint and save its state, to check two builds bit for bit:

    python scripts/bit_check.py CKPT OUT.npz [--steps 3000]     # with each build installed
    python scripts/bit_check.py --compare A.npz B.npz

The state is positions, velocities, angular velocities, quaternions and the stability limit.
"""

import argparse

import numpy as np

import dem_shapes as ds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("paths", nargs=2)
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--compare", action="store_true")
    a = p.parse_args()
    if a.compare:
        x, y = (np.load(f) for f in a.paths)
        same = {k: x[k].tobytes() == y[k].tobytes() for k in x.files}
        print(" ".join(f"{k}={'same' if v else 'DIFFERENT'}" for k, v in same.items()))
        raise SystemExit(0 if all(same.values()) else 1)
    w = ds.World(dt=1e-6)
    w.load_checkpoint(a.paths[0])
    w.step(a.steps)
    np.savez(
        a.paths[1],
        positions=w.positions,
        velocities=w.velocities,
        angular_velocities=w.angular_velocities,
        quaternions=w.quaternions,
        limit=np.array(w.dt_limit()),
    )
    print(f"{w.steps} steps, dt {w.dt}: saved {a.paths[1]}")


if __name__ == "__main__":
    main()
