#!/usr/bin/env bash
# Timed A/B of two builds of the profile_bed example, interleaved, from the same checkpoints.
# usage: BASE=path/to/profile_bed NEW=path/to/profile_bed BEDS=dir scripts/time_ab.sh ROUNDS STEPS LABEL...
R=$1; S=$2; shift 2
for r in $(seq 1 "$R"); do for L in "$@"; do F=$(echo "$L" | tr -d '()'); for v in base new; do
  if [ $v = base ]; then X=$BASE; else X=$NEW; fi
  echo -n "$v r$r "; RAYON_NUM_THREADS=1 PROFILE_BED_CKPT=$BEDS/$F.ckpt "$X" "$L" 0 "$S" 2>&1 | tail -1
done; done; done
