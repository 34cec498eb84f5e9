#!/usr/bin/env bash
# One-off device check of main a36cb54: the fp64 scene bench at 200 steps, the app and IBM
# tests, then the Fig. 5 case to t* = 400 in fp64 end to end.
set -uo pipefail
log=$OUT/fix.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
w=$(mktemp -d)
with() { LD_LIBRARY_PATH=$PWD/.carry/gpu-bin-new:$PWD/.carry/lib "$@"; }
for p in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$p\"/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
  echo "=== Fig. 5 step $p ($(date +%T))" | tee -a "$log"
  with timeout 100 .carry/gpu-bin-new/capflow bench --scene "$w/fig5_$p.toml" --steps 200 --repeats 5 \
    --warmup 50 --json "$OUT/scene-$p.jsonl" > "$w/s.txt" 2>&1; echo "exit $?" >> "$w/s.txt"
  cat "$w/s.txt" >> "$log"; grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
done
for t in test_app test_ibm; do
  echo "=== $t" | tee -a "$log"
  with timeout 100 .carry/gpu-bin-new/tests/$t --gtest_brief=1 2>&1 | grep -E "PASSED|FAILED|Failure" | tee -a "$log"
done
echo "=== Fig. 5 to t* = 400, fp64 ($(date +%T))" | tee -a "$log"
CAPFLOW_BIN=.carry/gpu-bin-new LD_LIBRARY_PATH=$PWD/.carry/gpu-bin-new:$PWD/.carry/lib \
  tools/gpu-fig5-run.sh fp64 2>&1 | tee -a "$log"
tail -4 "$OUT/fig5-run.log" | tee -a "$log"
