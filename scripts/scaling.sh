#!/usr/bin/env bash
# Thread speed-up next to the machine's own two-process throughput gain, measured in one run.
# Usage: scripts/scaling.sh [label] [settle] [timed]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example scaling -q
bin=target/release/examples/scaling
args=("${1:-sphere}" "${2:-2000}" "${3:-200}")
echo "== 1 thread";            RAYON_NUM_THREADS=1 "$bin" "${args[@]}"
echo "== 2 threads";           RAYON_NUM_THREADS=2 "$bin" "${args[@]}"
echo "== two 1-thread processes at once"
RAYON_NUM_THREADS=1 "$bin" "${args[@]}" > /tmp/scaling_a.txt &
RAYON_NUM_THREADS=1 "$bin" "${args[@]}" > /tmp/scaling_b.txt
wait
cat /tmp/scaling_a.txt /tmp/scaling_b.txt
