#!/usr/bin/env bash
# One-off device check of the restored chain (main e8ad229) beside HEAD's old solver.
set -uo pipefail
log=$OUT/restored.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
w=$(mktemp -d)
for p in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$p\"/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
done
with() { local b=$1; shift; LD_LIBRARY_PATH=$PWD/.carry/$b:$PWD/.carry/lib "$@"; }
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
scene() { # build precision steps
  say "$1 Fig. 5 step $2, $3 steps"
  with "$1" timeout 100 ".carry/$1/capflow" bench --scene "$w/fig5_$2.toml" --steps "$3" \
    --repeats 5 --warmup 50 --json "$OUT/scene-$1-$2-$3.jsonl" > "$w/s.txt" 2>&1
  echo "exit $?" >> "$w/s.txt"; cat "$w/s.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
}
for b in gpu-bin chain-solver gpu-bin-new; do scene $b fp32 200; done
for b in gpu-bin chain-solver gpu-bin-new; do scene $b fp64 100; done
for b in chain-solver gpu-bin-new; do scene $b fp64 200; done
for b in gpu-bin gpu-bin-new; do
  say "$b fluid, paper's lattice"
  with $b ".carry/$b/capflow" bench --diameter 80 --length 320 --precision both --cells both \
    --steps 200 --repeats 7 --json "$OUT/fluid-$b.jsonl" 2>&1 | tail -5 | tee -a "$log"
done
for t in .carry/gpu-bin-new/tests/test_{core,ibm,membrane,app,lbm,geometry,io,analysis,validation}; do
  say "test $(basename "$t")"
  with gpu-bin-new timeout 100 "$t" --gtest_brief=1 > "$w/t.txt" 2>&1; echo "exit $?" | tee -a "$log"
  grep -E "PASSED|FAILED|Failure" "$w/t.txt" | head -20 | tee -a "$log"
done
say "gpu-bin fp64 OOM: where it throws"
G=$(ls /usr/local/cuda*/bin/cuda-gdb | head -1)
with gpu-bin timeout 150 "$G" -batch -ex "catch throw" -ex run -ex bt --args .carry/gpu-bin/capflow \
  bench --scene "$w/fig5_fp64.toml" --steps 200 --repeats 5 --warmup 10 2>&1 | grep -E "^#|error|Catchpoint" | head -30 | tee -a "$log"
say "gpu-bin-new fluid, large lattice"
with gpu-bin-new timeout 120 .carry/gpu-bin-new/capflow bench --diameter 320 --length 640 --precision both \
  --cells both --steps 100 --repeats 5 --warmup 20 --json "$OUT/fluid-large.jsonl" 2>&1 | tail -5 | tee -a "$log"
say done
