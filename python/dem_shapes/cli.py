"""Command line: ``dem-shapes run SCENE [--quick] [--out DIR]`` and
``dem-shapes bench accuracy [--quick] [--out DIR]``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence


def main(argv: Sequence[str] | None = None) -> int:
    from .scenes import SCENES

    parser = argparse.ArgumentParser(prog="dem-shapes", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study scene, write SCENE.json and SCENE.png")
    run.add_argument("scene", choices=sorted(SCENES))
    run.add_argument("--quick", action="store_true", help="the small variant used by the tests")
    run.add_argument("--out", default="results", help="output directory (default: results)")
    run.add_argument("--no-progress", action="store_true")
    bench = sub.add_parser("bench", help="benchmarks: error against cost of the fidelity knobs")
    bench.add_argument("name", choices=["accuracy"])
    bench.add_argument("--quick", action="store_true", help="a small variant used by the tests")
    bench.add_argument("--out", default="results", help="output directory (default: results)")
    args = parser.parse_args(argv)
    if args.command == "bench":
        from .bench import accuracy

        res = accuracy(args.out, quick=args.quick)
        print(res["table"])
        print(f"wrote {args.out}/accuracy.json and {args.out}/accuracy.png")
    if args.command == "run":
        result = SCENES[args.scene](quick=args.quick, progress=not args.no_progress)
        print(result.table())
        j, p = result.save(args.out)
        print(f"wrote {j} and {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
