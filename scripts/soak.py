"""Long soak of the SQ–SQ contact corpus against the independent reference.

    python scripts/soak.py --seeds 200 [--first 1000] [--spec-gap]

Prints the per-region table (fallback rate, worst overlap / normal error among converged cases,
max iterations) and every failing case (region, seed) so that it replays with
``corpus.make_case(region, seed)``. Rust side: ``PROPTEST_CASES=20000 cargo test --release
--test contact_corpus``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))

import corpus  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--seeds", type=int, default=50, help="seeds per region")
    p.add_argument("--first", type=int, default=1000, help="first seed")
    p.add_argument("--spec-gap", action="store_true", help="also the f-level (spec) definition")
    a = p.parse_args()
    t0 = time.perf_counter()
    rows = []
    for c in corpus.cases(a.seeds, a.first):
        r = corpus.evaluate(c, spec_gap=a.spec_gap)
        rows.append(r)
        if r["status"] == "FAIL":
            print("FAIL", r, flush=True)
    print(corpus.summarise(rows))
    print(f"{len(rows)} cases in {time.perf_counter() - t0:.0f} s")
    return int(any(r["status"] == "FAIL" for r in rows))


if __name__ == "__main__":
    sys.exit(main())
