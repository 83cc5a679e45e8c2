"""The price of one time-step stability limit (``World.dt_limit``) in steps, on a packing loaded
from a world checkpoint (e.g. a full Jenike run's):

    RAYON_NUM_THREADS=1 python scripts/limit_price.py CKPT [--repeats 5] [--steps 20]

Prints the median step time, the median limit time and their ratio, from the same run.
"""

import argparse
import statistics
import time

import dem_shapes as ds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("checkpoint")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--steps", type=int, default=20)
    a = p.parse_args()
    w = ds.World(dt=1e-6)
    w.load_checkpoint(a.checkpoint)
    w.step(5)  # the contact lists of the loaded state, evaluated once
    st, li = [], []
    for _ in range(a.repeats):
        t = time.perf_counter()
        w.step(a.steps)
        st.append((time.perf_counter() - t) / a.steps)
        t = time.perf_counter()
        w.dt_limit()
        li.append(time.perf_counter() - t)
    s, lim = statistics.median(st), statistics.median(li)
    print(
        f"{a.checkpoint}: {w.n_particles} bodies, step {s * 1e3:.2f} ms, limit {lim * 1e3:.1f} ms"
        f", limit / step {lim / s:.1f} (medians of {a.repeats})"
    )


if __name__ == "__main__":
    main()
