#!/usr/bin/env bash
# One-off: fp16s store variants (v1: 500ea18's stochastic rounding in integer arithmetic;
# rne: hardware round to nearest, no stochastic rounding; v3: random bits added, hardware
# round toward zero) beside fp32, on the paper's lattice and a large one; v3's test_lbm.
set -uo pipefail
export LD_LIBRARY_PATH=$PWD/.carry/lib
log=$OUT/variants.txt
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$log"
for rep in 1 2; do
for b in v1 rne v3; do
  d=.carry/$b; [[ $b == rne ]] && d=.carry/v-rne
  for geo in "80 320 200" "320 640 40"; do
    set -- $geo
    echo "=== $b D=$1 L=$2 rep $rep" | tee -a "$log"
    timeout 60 $d/capflow bench --diameter $1 --length $2 --precision fp16s --cells both --steps $3 \
      --repeats 7 --warmup 20 --json "$OUT/variants.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
  done
done
done
echo "=== fp32 reference (v3)" | tee -a "$log"
timeout 60 .carry/v3/capflow bench --diameter 80 --length 320 --precision fp32 --cells both --steps 200 \
  --repeats 7 --warmup 20 --json "$OUT/variants.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
echo "=== v3 test_lbm" | tee -a "$log"
timeout 100 .carry/v3/test_lbm --gtest_brief=1 2>&1 | grep -E "PASSED|FAILED|Failure" | tee -a "$log"
