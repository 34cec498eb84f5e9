#!/usr/bin/env bash
# One-off: (1) the fp16s kernel's block shape: 256 x 4 (main, 9d71422) against 256 x 3
# (up to 85 registers, no spills) and 256 x 5 (48 registers); (2) where the box and the
# sparse storage cross, by section, in fp32, fp16s and fp64 (main).
set -uo pipefail
export LD_LIBRARY_PATH=$PWD/.carry/lib
log=$OUT/cross16.txt
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$log"
for rep in 1 2; do
  for b in main v-shape3 v-shape5; do
    for geo in "80 320 200" "320 640 40"; do
      set -- $geo
      echo "=== $b D=$1 L=$2 rep $rep" | tee -a "$log"
      timeout 60 .carry/$b/capflow bench --diameter $1 --length $2 --precision fp16s --cells both \
        --steps $3 --repeats 7 --warmup 20 --json "$OUT/shape.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
    done
  done
done
for d in 120 160 200 240 320; do
  echo "=== crossing D=$d L=640" | tee -a "$log"
  timeout 90 .carry/main/capflow bench --diameter $d --length 640 --precision all --cells both \
    --steps 40 --repeats 7 --warmup 10 --json "$OUT/cross.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
done
