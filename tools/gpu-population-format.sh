#!/usr/bin/env bash
# What 16-bit populations (numerics.population_format = "fp16s") buy on the card, with the
# carried solver (.carry/gpu-bin, tools/carry.sh --gpu-binary): the fused kernel in fp32,
# fp16s and fp64 on the paper's lattice and a large one, in both storages; the Fig. 5 step
# in fp32 and fp16s; the carried GPU tests; then (argument "run") the Fig. 5 case to
# t* = 400 in fp16s, its time series compared with the fp32 run's ("run-both": and fp32).
# Results: $OUT/population-format.txt, $OUT/bench-population-format.jsonl, $OUT/fig5-run*.
# Usage (repository root, GPU machine): tools/gpu-population-format.sh [run | run-both]
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
begin_log population-format
work=$(mktemp -d)
fluid() { # diameter length steps wall cells
  say "fused kernel, D = $1, L = $2, $4 walls, $5"
  timeout 150 "$capflow" bench --diameter "$1" --length "$2" --precision all --cells "$5" \
    --wall "$4" --steps "$3" --repeats 7 --warmup 20 --json "$json" 2>&1 |
    grep -E "^bandwidth|^specialised|rror" | tee -a "$log"
}
fluid 80 320 200 bouzidi both
fluid 80 320 200 bounce-back sparse
fluid 320 640 40 bouzidi both
for prec in fp32 fp16s; do
  numerics="precision = \"$prec\""
  [[ "$prec" == fp16s ]] && numerics='precision = "fp32"\npopulation_format = "fp16s"'
  sed "s/^precision = .*/$numerics/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
  say "Fig. 5 step, $prec"
  timeout 120 "$capflow" bench --scene "$work/fig5_$prec.toml" --steps 200 --repeats 5 \
    --warmup 50 --json "$json" > "$work/scene.txt" 2>&1
  echo "exit $?" >> "$work/scene.txt"
  cat "$work/scene.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|rror|^exit" "$work/scene.txt"
done
for t in "$bin"/tests/test_*; do
  [[ -x "$t" ]] || continue
  say "test $(basename "$t")"
  timeout 200 "$t" --gtest_brief=1 > "$work/test.txt" 2>&1
  echo "exit $?" | tee -a "$log"
  grep -E "PASSED|FAILED|Failure|fp16s" "$work/test.txt" | head -20 | tee -a "$log"
done
# run: fp16s; run-both: fp32 first (its time on the same card, its series bitwise the
# twentieth session's), kept in $OUT/fig5-run-fp32.
if [[ "${1:-}" == run-both ]]; then
  say "Fig. 5 to t* = 400, fp32"
  timeout 330 tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
  tail -2 "$out/fig5-run.log" | tee -a "$log"
  rm -rf "$out/fig5-run-fp32" && mv "$out/fig5-run" "$out/fig5-run-fp32"
  mv "$out/fig5-run.log" "$out/fig5-run-fp32.log"
fi
if [[ "${1:-}" == run || "${1:-}" == run-both ]]; then
  say "Fig. 5 to t* = 400, fp16s"
  timeout 330 tools/gpu-fig5-run.sh fp16s 2>&1 | tee -a "$log"
  tail -4 "$out/fig5-run.log" | tee -a "$log"
fi
say done
rm -rf "$work"
