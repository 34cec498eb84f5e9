#!/usr/bin/env bash
# One-off device check: the Bouzidi rule with 1 / (2 s) from a table (inv) beside the rule
# that divides (bzc: a36fa57); then inv's GPU tests, the Fig. 5 step, and (argument "run")
# the Fig. 5 case to t* = 400 in fp32 with its bitwise comparison.
set -uo pipefail
R=$OUT/r; mkdir -p "$R"
log=$R/bouzidi-inverse.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
export LD_LIBRARY_PATH=$PWD/.carry/lib
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
w=$(mktemp -d)
for p in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$p\"/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
done
fluid() { # build diameter length steps wall stage tag
  say "$1 $2 x $3, $5, wall stage $6"
  timeout 120 .carry/$1/capflow bench --diameter $2 --length $3 --precision both --cells both \
    --wall $5 --wall-stage $6 --steps $4 --repeats 7 --warmup 20 \
    --json "$R/fluid-$1-$2-$5-$6.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
}
for rep in 1 2; do
  for b in bzc inv; do fluid $b 80 320 200 bouzidi fused; done
done
for b in bzc inv; do fluid $b 80 320 200 bounce-back fused; done
fluid inv 80 320 200 bouzidi separate
for b in bzc inv; do fluid $b 320 640 50 bouzidi fused; done
scene() { # build precision
  say "$1 Fig. 5 step $2"
  timeout 100 ".carry/$1/capflow" bench --scene "$w/fig5_$2.toml" --steps 200 \
    --repeats 5 --warmup 50 --json "$R/scene-$1-$2.jsonl" > "$w/s.txt" 2>&1
  echo "exit $?" >> "$w/s.txt"; cat "$w/s.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
}
for p in fp32 fp64; do for b in bzc inv; do scene $b $p; done; done
for t in .carry/inv/tests/test_*; do
  [[ -x "$t" ]] || continue
  say "test $(basename "$t")"
  timeout 150 "$t" --gtest_brief=1 > "$w/t.txt" 2>&1; echo "exit $?" | tee -a "$log"
  grep -E "PASSED|FAILED|Failure" "$w/t.txt" | head -20 | tee -a "$log"
done
if [[ "${1:-}" == run ]]; then
  say "Fig. 5 to t* = 400, fp32, inv"
  OUT=$R CAPFLOW_BIN=.carry/inv timeout 330 tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
  tail -3 "$R/fig5-run.log" | tee -a "$log"
fi
say done
tar -czf "$OUT/all.tar.gz" -C "$OUT" r && rm -rf "$R"
