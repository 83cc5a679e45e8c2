#!/usr/bin/env bash
# A/B comparison of two builds of the engine on the same saved beds.
#
#   scripts/ab.sh [-r ROUNDS] [-s STEPS] [-t THREADS] [--callgrind] A_BIN B_BIN CKPT...
#
# A_BIN and B_BIN are two builds' `ab_step` binaries (`cargo build --release --example ab_step`
# at each commit, then copy target/release/examples/ab_step aside); each CKPT is an engine
# checkpoint (`World.save_checkpoint`, a long run's DIR/checkpoints/*.ckpt, or a settled cost bed:
# `PROFILE_BED_CKPT=FILE target/release/examples/profile_bed LABEL 30000 0`).
#
# Timing (default): ROUNDS rounds (default 5); in each, every bed is stepped STEPS times
# (default 500) from the checkpoint by A and by B, one process each, the order A, B in odd rounds
# and B, A in even ones, so that both builds meet the same load. Prints per bed whether the two
# builds' state digests agree (crc32 of every position, velocity, angular velocity and
# quaternion after STEPS steps: "identical" means bit-identical trajectories), the median
# µs per particle-step of each build, B / A, and the bed's particles and contacts.
#
# --callgrind: instead of timing, count instructions with valgrind --tool=callgrind:
# (Ir(STEPS steps) - Ir(0 steps)) / (STEPS × particles), which removes loading the checkpoint.
# Deterministic, so one round; about 50× slower than a timed run (use -s 20 ... 50).
#
# THREADS (default 1) is RAYON_NUM_THREADS for every run.
set -euo pipefail

rounds=5 steps=500 threads=1 callgrind=0
while [ $# -gt 0 ]; do
  case "$1" in
    -r) rounds=$2; shift 2 ;;
    -s) steps=$2; shift 2 ;;
    -t) threads=$2; shift 2 ;;
    --callgrind) callgrind=1; shift ;;
    -h|--help) sed -n '2,/^set -e/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "ab.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ $# -lt 3 ]; then
  echo "usage: scripts/ab.sh [-r ROUNDS] [-s STEPS] [-t THREADS] [--callgrind] A_BIN B_BIN CKPT..." >&2
  exit 2
fi
a_bin=$1 b_bin=$2; shift 2
for x in "$a_bin" "$b_bin"; do [ -x "$x" ] || { echo "ab.sh: $x is not an executable" >&2; exit 2; }; done
for f in "$@"; do [ -r "$f" ] || { echo "ab.sh: cannot read $f" >&2; exit 2; }; done
[ "$callgrind" = 0 ] || command -v valgrind > /dev/null || { echo "ab.sh: valgrind not found" >&2; exit 2; }

log=$(mktemp)
trap 'rm -f "$log"' EXIT

# one line of ab_step output: "ab_step: DIGEST US PARTICLES CONTACTS"
step() { RAYON_NUM_THREADS=$threads "$1" "$2" "$3" 1 | grep '^ab_step:'; }
# instructions of one ab_step run of N steps (callgrind's own total), and its output line
ir() {
  local out
  out=$(RAYON_NUM_THREADS=$threads valgrind --tool=callgrind --callgrind-out-file=/dev/null \
        "$1" "$2" "$3" 1 2>&1)
  echo "$(grep -o 'Collected : [0-9]*' <<< "$out" | grep -o '[0-9]*$') $(grep '^ab_step:' <<< "$out")"
}

if [ "$callgrind" = 1 ]; then
  for f in "$@"; do
    for v in A B; do
      if [ $v = A ]; then x=$a_bin; else x=$b_bin; fi
      read -r i0 _ <<< "$(ir "$x" "$f" 0)"
      read -r i1 _ d _ n c <<< "$(ir "$x" "$f" "$steps")"
      echo "$f $v $d $(( (i1 - i0) / (steps * n) )) $n $c" >> "$log"
    done
  done
else
  for r in $(seq 1 "$rounds"); do
    for f in "$@"; do
      if [ $((r % 2)) = 1 ]; then order="A B"; else order="B A"; fi
      for v in $order; do
        if [ $v = A ]; then x=$a_bin; else x=$b_bin; fi
        read -r _ d us n c <<< "$(step "$x" "$f" "$steps")"
        echo "$f $v $d $us $n $c" >> "$log"
      done
    done
    echo "round $r of $rounds done" >&2
  done
fi

unit="µs/p-step"; [ "$callgrind" = 0 ] || unit="Ir/p-step"
python3 - "$log" "$unit" "$steps" "$threads" <<'EOF'
import statistics, sys
from collections import defaultdict

log, unit, steps, threads = sys.argv[1:]
runs = defaultdict(lambda: {"A": [], "B": []})
meta = {}
for line in open(log):
    f, v, d, x, n, c = line.split()
    runs[f][v].append((d, float(x)))
    meta[f] = (n, c)
print(f"{steps} steps per run, RAYON_NUM_THREADS={threads}; B / A < 1: B is cheaper")
w = max(len(f) for f in runs)
print(f"{'bed':{w}}  {'digests':12} {'A ' + unit:>14} {'B ' + unit:>14} {'B / A':>7} "
      f"{'particles':>9} {'contacts':>8}")
for f, r in runs.items():
    da, db = {d for d, _ in r["A"]}, {d for d, _ in r["B"]}
    if len(da) > 1 or len(db) > 1:
        same = "NOT REPEATED"  # a build disagrees with itself between rounds
    else:
        same = "identical" if da == db else "DIFFERENT"
    a = statistics.median(x for _, x in r["A"])
    b = statistics.median(x for _, x in r["B"])
    fmt = "{:14.4f}" if unit.startswith("µs") else "{:14.0f}"
    print(f"{f:{w}}  {same:12} {fmt.format(a)} {fmt.format(b)} {b / a:7.3f} "
          f"{meta[f][0]:>9} {meta[f][1]:>8}")
EOF
