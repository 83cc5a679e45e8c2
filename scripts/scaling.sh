#!/usr/bin/env bash
# Step cost against particle count (the settled 900-particle cost bed laid k x k side by side,
# 900 ... 202 500 particles, timed in interleaved rounds), and the thread speed-up next to the
# two-process throughput gain of the same cores, measured in one run.
# Usage: scripts/scaling.sh [label] [relax steps] [timed steps] [k,k,...] [rounds]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example scaling -q
bin=target/release/examples/scaling
args=("${1:-sphere}" "${2:-2000}" "${3:-300}" "${4:-1,2,3,5,7,10,15}" "${5:-7}")
echo "== 1 thread";            RAYON_NUM_THREADS=1 "$bin" "${args[@]}"
echo "== 2 threads";           RAYON_NUM_THREADS=2 "$bin" "${args[@]}"
echo "== two 1-thread processes at once"
RAYON_NUM_THREADS=1 "$bin" "${args[@]}" > /tmp/scaling_a.txt &
RAYON_NUM_THREADS=1 "$bin" "${args[@]}" > /tmp/scaling_b.txt
wait
cat /tmp/scaling_a.txt /tmp/scaling_b.txt
