"""The command line ``dem-shapes``: run a scene, combine saved runs, run a benchmark."""

from __future__ import annotations

import argparse
import sys
import tempfile
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import InvalidParameterError

DESCRIPTION = """\
DEM for superquadric (SQ), multi-sphere (MS) and spherical particles: the scenes of
Soltanbeigi et al. (2018).

  dem-shapes run NAME [--quick] [--out DIR] [--resume]
      run a study scene, write DIR/NAME.json and DIR/NAME.png
  dem-shapes combine repose|jenike|silo FILE ... [--out DIR]
      draw saved runs (e.g. one study-size run per shape) in one figure
  dem-shapes bench cost|accuracy [--quick] [--out DIR]
      the cost benchmark (Fig. 15) or accuracy against cost
  dem-shapes bench peers --case impact|plate1|jenike|repose|silo [--out DIR]
      a scene's sphere variant here and in LIGGGHTS, side by side
  dem-shapes bench peers --case ms_impact|ms_packing [--labels MS(8) ...] [--out DIR]
      multi-spheres here and as Yade's clumps, side by side

Run "dem-shapes COMMAND --help" for a command's options."""

SCENE_HELP = {
    "impact": "scene 1 (§3.1, Fig. 4): one particle hits a flat wall face first at 0.01 m/s; "
    "rebound ratio v_post / v_pre and the velocity through the contact",
    "interlocking": "scene 2 (§3.2, Figs. 5-6): particle 3 falls onto particles 1 and 2 from "
    "x0 in [-r, r]; how far it sinks in (dz / r)",
    "sliding": "scene 3 (§3.3, Fig. 7): particle 3 driven over particles 1 and 2; tangential "
    "force trace and the work ratio W (1 for an ideal cube)",
    "plate1": "scene 4 (§3.4, Figs. 8-9): a plate turns under one particle; critical angle "
    "and mode (slide or tilt) against arctan mu_pw",
    "plate2": "scene 5 (§3.5, Figs. 10-11): a plate turns under three particles; critical "
    "angle of particle 3 against arctan mu_pp",
    "repose": "scene 6 (§4.1, Figs. 12-15): a funnel discharges onto the floor; heap "
    "profile, angle of repose, residual speeds, cost against spheres",
    "jenike": "scene 7 (§4.2, Figs. 16-25): Jenike direct shear, dense and loose; porosity, "
    "dilation, shear stress, peak friction angle, rotations, mid-section fields",
    "silo": "scene 8 (§4.3, Figs. 26-28): a flat-bottom silo discharges through a slot; "
    "discharged mass, flow rate, Beverloo fit, snapshots and stress fields",
}

RUN_EPILOG = (
    "scenes:\n"
    + "\n".join(
        textwrap.fill(text, 79, initial_indent=f"  {name:<13}", subsequent_indent=" " * 15)
        for name, text in SCENE_HELP.items()
    )
    + "\n\nThe quick variant (--quick) runs a few shapes in small set-ups (seconds to"
    "\nminutes); without it the study's variant runs (the bulk scenes take hours per"
    "\nshape: see scripts/full_run.py). The figure says which variant it shows."
)


def check_out_dir(out: str | Path, option: str = "--out") -> Path:
    """The output directory ``out``, created if missing and checked writable, before anything
    is computed: ``InvalidParameterError`` (``parameter`` = ``option``) saying what is wrong."""
    p = Path(out)
    if p.exists() and not p.is_dir():
        raise InvalidParameterError(
            f"{option} = {str(p)!r}: exists and is not a directory", parameter=option
        )
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InvalidParameterError(
            f"{option} = {str(p)!r}: cannot create the directory ({e.strerror or e})",
            parameter=option,
        ) from None
    try:
        with tempfile.NamedTemporaryFile(dir=p, prefix=".dem-shapes-probe-"):
            pass
    except OSError as e:
        raise InvalidParameterError(
            f"{option} = {str(p)!r}: the directory is not writable ({e.strerror or e})",
            parameter=option,
        ) from None
    return p


def _parser() -> argparse.ArgumentParser:
    from .scenes import SCENES

    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="dem-shapes", description=DESCRIPTION, formatter_class=raw
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    run = sub.add_parser(
        "run",
        help="run a study scene, write OUT/NAME.json and OUT/NAME.png",
        description="Run one of the study's scenes and write OUT/NAME.json (results, config,\n"
        "timing) and OUT/NAME.png (its figure); print its table.",
        epilog=RUN_EPILOG,
        formatter_class=raw,
    )
    run.add_argument("scene", choices=sorted(SCENES), metavar="NAME", help="the scene (below)")
    run.add_argument("--quick", action="store_true", help="the quick variant (what tests run)")
    run.add_argument("--out", default="results", help="output directory (default: results)")
    run.add_argument("--no-progress", action="store_true", help="no progress bars")
    run.add_argument(
        "--resume",
        action="store_true",
        help="repose, jenike, silo: continue each case from its last checkpoint in OUT/checkpoints",
    )
    comb = sub.add_parser(
        "combine",
        help="draw saved runs of repose, jenike or silo in one figure",
        description="Read saved runs of one bulk scene (e.g. one study-size run per shape), "
        "merge their cases and write OUT/NAME.json and OUT/NAME.png.",
    )
    comb.add_argument("scene", choices=["repose", "jenike", "silo"], metavar="NAME")
    comb.add_argument("files", nargs="+", metavar="SCENE_JSON", help="saved NAME.json files")
    comb.add_argument("--out", default="results", help="output directory (default: results)")
    bench = sub.add_parser(
        "bench",
        help="benchmarks: cost (Fig. 15), accuracy against cost, or a peer code side by side",
        description="cost: wall time per particle-step of each shape on a settled bed, "
        "relative to the volume-equivalent sphere (the study's Fig. 15). accuracy: the error "
        "of each fidelity knob (Newton tolerance, dt, sub-spheres, blockiness) against its cost. "
        "peers: a scene's sphere variant here and in LIGGGHTS-PUBLIC, or multi-spheres here "
        "and as Yade's clumps (ms_impact, ms_packing), one core each "
        "(OUT/peers_CASE.json and .png).",
    )
    bench.add_argument("name", choices=["cost", "accuracy", "peers"], metavar="NAME")
    bench.add_argument("--out", default="results", help="output directory (default: results)")
    bench.add_argument("--quick", action="store_true", help="a small variant used by the tests")
    bench.add_argument(
        "--size",
        default="small",
        choices=["small", "large"],
        help="cost: small = 2025 particles, large = 20480",
    )
    bench.add_argument(
        "--labels",
        nargs="*",
        default=None,
        help="cost: shape labels; peers, ms_impact: MS labels (default MS(8) MS(27)); "
        "peers, ms_packing: the one MS label (default MS(8))",
    )
    bench.add_argument("--settle-steps", type=int, default=30_000, help="cost: settling steps")
    bench.add_argument("--timed-steps", type=int, default=20_000, help="cost: timed steps")
    bench.add_argument("--no-progress", action="store_true", help="no progress bars")
    bench.add_argument(
        "--effects",
        action="store_true",
        help="cost: also time frictionless / no rotation / EPSD on each bed",
    )
    bench.add_argument(
        "--combine",
        nargs="+",
        default=None,
        metavar="COST_JSON",
        help="cost: no run; draw OUT/cost.png (Fig. 15) from these saved cost.json files",
    )
    bench.add_argument(
        "--case",
        default="impact",
        choices=["impact", "plate1", "jenike", "repose", "silo", "ms_impact", "ms_packing"],
        help="peers: the case (default: impact); ms_* run in Yade, the others in LIGGGHTS",
    )
    bench.add_argument(
        "--decks",
        default=None,
        help="peers: the peer's input folder (benches/peers/liggghts, benches/peers/yade)",
    )
    bench.add_argument(
        "--binary", default=None, help="peers: the peer's executable (liggghts, yade)"
    )
    bench.add_argument(
        "--seeds",
        type=int,
        nargs="+",
        default=[1],
        help="peers, jenike, repose, silo and ms_packing: the fills' seeds",
    )
    bench.add_argument(
        "--packing", default="dense", choices=["dense", "loose"], help="peers, jenike: packing"
    )
    bench.add_argument(
        "--no-curves",
        action="store_true",
        help="peers: the JSON without the series (a summary; the figure has them)",
    )
    bench.add_argument(
        "--rolling",
        default="cdt",
        choices=["cdt", "cdt_liggghts"],
        help="peers, repose: the engine's rolling-resistance form (cdt_liggghts: LIGGGHTS's)",
    )
    bench.add_argument(
        "--tangential",
        default="history",
        choices=["history", "history_liggghts"],
        help="peers, silo: the engine's Coulomb cap (history_liggghts: LIGGGHTS's)",
    )
    bench.add_argument(
        "--variant",
        default="quick",
        choices=["quick", "half", "study"],
        help="peers, jenike, repose and silo: the scene's preset",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); returns the exit code
    (2 for bad input, with its message on stderr)."""
    args = _parser().parse_args(argv)
    try:
        return _command(args)
    except InvalidParameterError as e:  # bad input: its message; a failed run keeps its traceback
        print(f"dem-shapes: error: {e}", file=sys.stderr)
        return 2


def _command(args: argparse.Namespace) -> int:
    from .scenes import BULK, SCENES

    out = check_out_dir(args.out)  # before anything is computed
    if args.command == "combine":
        from .scenes._combine import combine as combine_runs

        merged, j, p = combine_runs(args.scene, args.files, out)
        print(merged.table())
        print(f"wrote {j} and {p}")
        return 0
    if args.command == "bench" and args.name == "accuracy":
        from .bench import accuracy

        report = accuracy(quick=args.quick)
        print(report.table())
        j, p = report.save(out)
        print(f"wrote {j} and {p}")
        return 0
    if args.command == "bench" and args.name == "peers":
        import os

        os.environ.setdefault("RAYON_NUM_THREADS", "1")  # one core each, before any step
        from .bench.peers import compare

        options: dict[str, Any] = {}
        if args.case == "jenike":
            options = {"seeds": args.seeds, "packing": args.packing, "variant": args.variant}
        elif args.case == "repose":
            options = {"seeds": args.seeds, "variant": args.variant, "rolling": args.rolling}
        elif args.case == "silo":
            options = {"seeds": args.seeds, "variant": args.variant}
            if args.tangential != "history":
                options["overrides"] = {"tangential": args.tangential}
        elif args.case == "ms_impact" and args.labels:
            options = {"labels": tuple(args.labels)}
        elif args.case == "ms_packing":
            if args.labels and len(args.labels) != 1:
                raise InvalidParameterError(
                    f"--labels {' '.join(args.labels)}: ms_packing takes one MS label",
                    parameter="--labels",
                )
            options = {"seeds": tuple(args.seeds)}
            if args.labels:
                options["label"] = args.labels[0]
            if args.quick:  # the tests' bed: 64 clumps, 0.15 s
                options |= {"dims": (4, 4, 4), "settle_time": 0.15}
        cmp = compare(args.case, decks=args.decks, binary=args.binary, **options)
        print(cmp.table())
        j, p = cmp.save(out, curves=not args.no_curves)
        print(f"wrote {j} and {p}")
        return 0
    if args.command == "bench" and args.combine:
        from .bench.cost import combine

        table, png = combine(args.combine, out)
        print(table)
        print(f"wrote {png}")
        return 0
    if args.command == "bench":
        from .bench import cost

        res = cost(
            labels=args.labels,
            size=args.size,
            settle_steps=args.settle_steps,
            timed_steps=args.timed_steps,
            quick=args.quick,
            progress=not args.no_progress,
            effects=args.effects,
            out_dir=out,
        )
        print(res.table())
        j, p = res.save(out)
        print(f"wrote {j} and {p}")
        return 0
    scene: Any = SCENES[args.scene]
    kwargs: dict[str, Any] = {}
    if args.scene in BULK and not args.quick:
        kwargs = {"checkpoint_dir": out / "checkpoints", "resume": args.resume}
    result = scene(quick=args.quick, progress=not args.no_progress, **kwargs)
    print(result.table())
    j, p = result.save(out)
    print(f"wrote {j} and {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
