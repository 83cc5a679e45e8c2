"""One full (study-size) bulk-scene run for one shape, resumable (docs/scenes.md, scenes 6–8).

    python scripts/full_run.py repose "SQ(N8)" DIR [--drain SECONDS] [--resume]
    python scripts/full_run.py jenike "SQ(N4)" DIR [--packing dense|loose] [--resume]
        (written to DIR/PACKING, so that both packings can share DIR)
    python scripts/full_run.py silo sphere DIR [--resume]

Writes DIR/SCENE.json and DIR/SCENE.png (and the scenes' field files), keeps engine checkpoints
in DIR/checkpoints (every 10 000 steps) so that `--resume` continues a stopped run, and prints
the scene's table. The study preset's step: adaptive (World time_step), at most 1e-5 s.
One process; set RAYON_NUM_THREADS for the threads it uses.
"""

import argparse
import importlib
from pathlib import Path

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
p.add_argument("scene", choices=["repose", "jenike", "silo"])
p.add_argument("label", help='shape label, e.g. "SQ(N4)", "MS(27)", sphere')
p.add_argument("out", type=Path)
p.add_argument("--packing", choices=["dense", "loose"], default="dense", help="jenike only")
p.add_argument(
    "--drain",
    type=float,
    default=0.0,
    help="repose only: after the 3 s discharge, go on for up to this long until the funnel "
    "is empty and the heap at rest",
)
p.add_argument("--resume", action="store_true")
p.add_argument("--quick", action="store_true", help="the scene's quick variant (a smoke test)")
a = p.parse_args()
if a.scene == "jenike":
    a.out = a.out / a.packing
a.out.mkdir(parents=True, exist_ok=True)
scene = getattr(importlib.import_module(f"dem_shapes.scenes.{a.scene}"), a.scene)
kw: dict = {
    "labels": [a.label],
    "processes": 1,
    "progress": True,
    "checkpoint_dir": a.out / "checkpoints",
    "resume": a.resume,
    "checkpoint_every": 10_000,
    "quick": a.quick,
}
if a.scene == "jenike":
    kw["packings"] = [a.packing]
if a.scene == "repose" and a.drain > 0:
    kw["drain_time"] = a.drain
res = scene(**kw)
res.save(a.out)
print(res.table(), flush=True)
