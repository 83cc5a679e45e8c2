"""Full repose run (scenes.md §6, 6000 particles) for one shape; dt auto (min(1e-5, 0.9 stable)).

python scripts/repose_full.py "SQ(N4)" DIR [--resume]
"""

import importlib
import sys
from pathlib import Path

R = importlib.import_module("dem_shapes.scenes.repose")
label = sys.argv[1]
out = Path(sys.argv[2])
out.mkdir(parents=True, exist_ok=True)
resume = "--resume" in sys.argv
res = R.repose(
    labels=[label],
    dt=0.0,
    processes=1,
    progress=True,
    checkpoint_dir=out / "checkpoints",
    resume=resume,
    checkpoint_every=10_000,
)
res.save(out)
print(res.table(), flush=True)
