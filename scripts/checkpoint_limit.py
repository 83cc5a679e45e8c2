"""How close to its time step's stability limit a world checkpoint stands (e.g. a full run's):

    RAYON_NUM_THREADS=1 python scripts/checkpoint_limit.py CKPT [--dt DT]

Loads the checkpoint, steps once (to evaluate its contacts) and prints the time, the bed's state,
the step, ``World.dt_limit`` and dt / limit; with ``--dt`` also DT / limit (another run's step).
"""

import argparse

import numpy as np

import dem_shapes as ds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("checkpoint")
    p.add_argument("--dt", type=float, default=0.0, help="a step to compare with the limit")
    a = p.parse_args()
    w = ds.World(dt=1e-6)
    w.load_checkpoint(a.checkpoint)
    dt = w.dt
    w.step(1)
    lim = w.dt_limit()
    top = float(np.quantile(w.positions[:, 2], 0.99))
    speed = float(np.linalg.norm(w.velocities, axis=1).mean())
    per = w.contacts()["i"].size / max(1, w.n_particles)
    print(
        f"{a.checkpoint}: t = {w.time:.3f} s, {w.n_particles} particles (99 % below z = "
        f"{top:.4f} m), mean |v| {speed:.2e} m/s, {per:.2f} contacts/particle; "
        f"dt {dt:.3e} s, limit {lim:.3e} s, dt/limit {dt / lim:.3f}"
        + (f"; {a.dt:.3e} s / limit {a.dt / lim:.3f}" if a.dt > 0 else "")
    )


if __name__ == "__main__":
    main()
