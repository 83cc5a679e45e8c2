#!/usr/bin/env bash
# Instructions per particle-step of two builds of the profile_bed example on the same settled
# cost bed: callgrind Ir, (Ir(S steps) - Ir(0)) / (S n). Deterministic, unlike timings here.
# usage: BASE=path/to/profile_bed NEW=path/to/profile_bed BEDS=dir scripts/ir_ab.sh STEPS LABEL...
# (BEDS/LABEL-without-parentheses.ckpt: made by PROFILE_BED_CKPT=... profile_bed LABEL 30000 0)
# N: the bed's particle count (default 2025, the cost bed; 20480 with PROFILE_BED_DIMS=32,32,20).
S=$1; shift
N=${N:-2025}
for L in "$@"; do F=$(echo "$L" | tr -d '()'); for v in base new; do
  if [ $v = base ]; then X=$BASE; else X=$NEW; fi
  ir() { RAYON_NUM_THREADS=1 PROFILE_BED_CKPT=$BEDS/$F.ckpt valgrind --tool=callgrind --callgrind-out-file=/dev/null "$X" "$L" 0 "$1" 2>&1 | grep -o 'Collected : [0-9]*' | grep -o '[0-9]*'; }
  a=$(ir 0); b=$(ir "$S")
  python3 -c "print('$v', '$L', round(($b-$a)/($S*$N)), 'instructions per particle-step')"
done; done
