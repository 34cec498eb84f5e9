#!/usr/bin/env bash
# One-off device check: is it the collision (TRT vs BGK) or the walls (Bouzidi vs
# bounce-back) that holds capflow's sparse fp32 kernel below the ceiling tool's dense tube
# on a large section? rec8 (8-byte record build), box and sparse; then the ceiling tool.
set -uo pipefail
R=$OUT/r; mkdir -p "$R"
log=$R/operators.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
export LD_LIBRARY_PATH=$PWD/.carry/lib PATH=/usr/local/cuda/bin:$PATH
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
for d in "80 320 200" "320 640 50"; do
  set -- $d
  for op in "trt bouzidi" "bgk bouzidi" "trt bounce-back" "bgk bounce-back" "mrt bouzidi"; do
    set -- $1 $2 $3 $op
    say "rec8 $1 x $2, $4, $5"
    timeout 120 .carry/rec8/capflow bench --diameter $1 --length $2 --precision both --cells both \
      --collision $4 --wall $5 --steps $3 --repeats 7 --warmup 20 \
      --json "$R/ops-$1-$4-$5.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
    set -- $1 $2 $3
  done
done
say "ceiling tool"
nvcc -O3 -arch=sm_90 -std=c++17 tools/pull_ceiling.cu -o "$R/pull_ceiling" 2>&1 | tail -3
timeout 200 "$R/pull_ceiling" 2>&1 | tee "$R/pull-ceiling.txt" | tee -a "$log"
rm -f "$R/pull_ceiling"
say done
tar -czf "$OUT/all.tar.gz" -C "$OUT" r && rm -rf "$R"
