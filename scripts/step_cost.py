"""The cost of a step from a saved state: µs per particle-step of windows of STEPS steps.

    python scripts/step_cost.py CHECKPOINT [--steps 100] [--windows 3]

Loads an engine checkpoint (a long run's `DIR/checkpoints/*.ckpt`), steps 20 steps to warm up,
then times the windows and prints the median and every window (ms per step). Run it with two
installs alternately, on the same file, to compare engines on a state that matters; set
RAYON_NUM_THREADS for the threads. (Session 14 compared the MS contact passes this way.)
"""

import argparse
import time

import numpy as np

import dem_shapes as ds

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
p.add_argument("checkpoint")
p.add_argument("--steps", type=int, default=100)
p.add_argument("--windows", type=int, default=3)
a = p.parse_args()
if a.steps < 1 or a.windows < 1:
    p.error("--steps and --windows must be >= 1")
w = ds.World(dt=1e-5)
w.load_checkpoint(a.checkpoint)
w.step(20)
ts = []
for _ in range(a.windows):
    t0 = time.perf_counter()
    w.step(a.steps)
    ts.append(time.perf_counter() - t0)
us = np.median(ts) / a.steps / w.n_particles * 1e6
each = " ".join(f"{t / a.steps * 1e3:.1f}" for t in ts)
print(f"{a.checkpoint}: {w.n_particles} particles, {us:.3f} us per particle-step ({each} ms/step)")
