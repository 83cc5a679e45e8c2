"""Carry a long run's last checkpoint from one machine to the next, through git.

    python scripts/carry.py pack CKPT_DIR OUT.tar.xz
    python scripts/carry.py unpack OUT.tar.xz CKPT_DIR
    python scripts/carry.py show OUT.tar.xz

A full Jenike run at the stable step takes 3-7 h; a session lasts 3 h, its processes stop with it,
and the next one may get another machine. `pack` copies the scene's records (`*.npz`) in CKPT_DIR
(a `full_run.py` run's `DIR/checkpoints`) with the one engine file each names, checks that the
copies match (the engine file's step is the records') and writes them xz-compressed, so it may be
pointed at the directory of a run that is still going; `unpack` puts them back
into a fresh CKPT_DIR so that `full_run.py ... --resume` continues the run, bit for bit (the engine
file carries the whole world, ARCHITECTURE.md). `show` prints what a carry file holds: the stages
done, the simulated time, the step changes and the largest dt / limit so far.
"""

import argparse
import io
import shutil
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np

import dem_shapes as ds
from dem_shapes.errors import CheckpointError
from dem_shapes.scenes._bulk import load_state, restore_world


def records(z: dict) -> str:
    names = [str(s) for s in z.get("stage_names", [])]
    done = [int(c) for c in z.get("stage_done", [])]
    times = [float(t) for t in z.get("stage_time", [-1.0] * len(names))]
    lines = [f"world step {int(z['world_steps'])}, engine file {z['engine_file']}"]
    for n, d, t in zip(names, done, times, strict=True):
        lines.append(f"  {n}: {d} steps" + (f", {t:.6f} s" if t >= 0 else ""))
    for t, dt in np.asarray(z.get("dt_changes", np.zeros((0, 2)))).reshape(-1, 2):
        lines.append(f"  dt lowered at t = {t:.4f} s to {dt:.4e} s")
    if "limit_ratio_max" in z:
        since = int(z.get("limit_ratio_since", 0))
        lines.append(
            f"  dt / limit, largest: {float(z['limit_ratio_max']):.3f} (from step {since})"
        )
    lines.append(f"  wall seconds so far: {float(z.get('wall_seconds', np.nan)):.0f}")
    return "\n".join(lines)


def _snapshot(ckpt_dir: Path, snap: Path) -> list[tuple[Path, dict]]:
    """Copy each records file of ``ckpt_dir`` into ``snap``, then the engine file it names (if
    it is there), and return the copied records with their contents; exits if there are none.
    The scenes write the engine file before the records that name it and delete it only after
    newer records are in place, so a live run can at worst delete it between the two copies
    (checked afterwards, then taken again)."""
    found = sorted(p for p in ckpt_dir.glob("*.npz") if ".tmp." not in p.name)
    if not found:
        raise SystemExit(f"{ckpt_dir}: no checkpoint records (*.npz)")
    copied = []
    for rec in found:
        mine = Path(shutil.copy2(rec, snap / rec.name))
        z = load_state(mine.with_suffix(""))
        engine = ckpt_dir / str(z["engine_file"])
        try:
            shutil.copy2(engine, snap / engine.name)
        except FileNotFoundError:
            pass  # missing, or replaced just now: the check below says which
        copied.append((mine, z))
    return copied


def _check(snap: Path, copied: list[tuple[Path, dict]]) -> list[Path]:
    """Every copied records file with its engine file: there, whole (length, CRC) and at the
    records' step (the scenes' own ``restore_world``); raises ``CheckpointError`` otherwise."""
    members = []
    for mine, z in copied:
        path = mine.with_suffix("")  # the checkpoint path the scenes' records are named for
        restore_world(ds.World(dt=1e-5), path, z)
        members += [mine, snap / str(z["engine_file"])]
        print(records(z))
    return members


def pack(ckpt_dir: Path, out: Path, tries: int = 3) -> None:
    """Snapshot ``ckpt_dir``, check every records file's engine file in the snapshot, then write
    them all to ``out`` (through a temporary file, so a refused or failed pack leaves an earlier
    ``out`` as it was). A directory a run is still writing checkpoints into is safe: what is
    checked is what is packed, and a snapshot taken while a checkpoint landed is taken again."""
    for attempt in range(tries):
        with tempfile.TemporaryDirectory(dir=out.parent) as tmpdir:
            snap = Path(tmpdir)
            copied = _snapshot(ckpt_dir, snap)
            try:
                members = _check(snap, copied)
            except CheckpointError as e:
                if attempt + 1 < tries:
                    time.sleep(1.0)  # a checkpoint may have landed between the copies
                    continue
                raise SystemExit(str(e).replace(str(snap), str(ckpt_dir))) from e
            tmp = out.with_name(out.name + ".tmp")
            with tarfile.open(tmp, "w:xz") as tar:
                for m in members:
                    tar.add(m, arcname=m.name)
            tmp.replace(out)
            print(f"{out}: {out.stat().st_size / 1e6:.1f} MB")
            return


def unpack(src: Path, ckpt_dir: Path) -> None:
    """Put a carry file's checkpoints into ``ckpt_dir``, which must hold no records yet (so a
    run that went further on this machine is not overwritten)."""
    if ckpt_dir.exists() and any(ckpt_dir.glob("*.npz")):
        raise SystemExit(f"{ckpt_dir}: holds checkpoint records already; unpack into a new one")
    ckpt_dir.mkdir(parents=True, exist_ok=True)
    with tarfile.open(src, "r:xz") as tar:
        tar.extractall(ckpt_dir, filter="data")
    show(src)


def show(src: Path) -> None:
    with tarfile.open(src, "r:xz") as tar:
        for m in tar.getmembers():
            if m.name.endswith(".npz"):
                data = tar.extractfile(m)
                assert data is not None
                with np.load(io.BytesIO(data.read()), allow_pickle=False) as f:
                    print(f"{m.name}: " + records({k: f[k] for k in f.files}))


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    a_pack = sub.add_parser("pack")
    a_pack.add_argument("ckpt_dir", type=Path)
    a_pack.add_argument("out", type=Path)
    a_unpack = sub.add_parser("unpack")
    a_unpack.add_argument("src", type=Path)
    a_unpack.add_argument("ckpt_dir", type=Path)
    a_show = sub.add_parser("show")
    a_show.add_argument("src", type=Path)
    a = p.parse_args()
    if a.cmd == "pack":
        pack(a.ckpt_dir, a.out)
    elif a.cmd == "unpack":
        unpack(a.src, a.ckpt_dir)
    else:
        show(a.src)
