#!/usr/bin/env bash
# One-off: the fused kernel's blocks a multiprocessor for float arithmetic (256 threads):
# main (fp32 and fp16s 4, 64 registers), v-shape5 (fp16s 5: 48), v-6-f16 (fp16s 6: 40),
# v-5-f32 (fp32 and fp16s 5); fused kernels and the Fig. 5 step; then the fp32 crossing of
# the box and the sparse storage at D = 140.
set -uo pipefail
export LD_LIBRARY_PATH=$PWD/.carry/lib
log=$OUT/shape.txt
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$log"
w=$(mktemp -d)
for p in fp32 fp16s; do
  numerics="precision = \"$p\""
  [[ "$p" == fp16s ]] && numerics='precision = "fp32"\npopulation_format = "fp16s"'
  sed "s/^precision = .*/$numerics/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
done
for rep in 1 2; do
  for b in main v-shape5 v-6-f16 v-5-f32; do
    for geo in "80 320 200" "320 640 40"; do
      set -- $geo
      echo "=== $b D=$1 L=$2 rep $rep" | tee -a "$log"
      timeout 60 .carry/$b/capflow bench --diameter $1 --length $2 --precision fp32 --cells both \
        --steps $3 --repeats 7 --warmup 20 --json "$OUT/shape.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
      timeout 60 .carry/$b/capflow bench --diameter $1 --length $2 --precision fp16s --cells both \
        --steps $3 --repeats 7 --warmup 20 --json "$OUT/shape.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
    done
  done
done
for b in main v-shape5 v-6-f16 v-5-f32; do
  for p in fp32 fp16s; do
    echo "=== $b Fig. 5 step $p" | tee -a "$log"
    timeout 100 .carry/$b/capflow bench --scene "$w/fig5_$p.toml" --steps 200 --repeats 5 --warmup 50 \
      --json "$OUT/scene.jsonl" 2>&1 | grep -E "^full step  |^fluid only|^capsule stages" | tee -a "$log"
  done
done
echo "=== crossing D=140 L=640" | tee -a "$log"
timeout 90 .carry/main/capflow bench --diameter 140 --length 640 --precision fp32 --cells both \
  --steps 40 --repeats 7 --warmup 10 --json "$OUT/cross.jsonl" 2>&1 | grep -E "^specialised" | tee -a "$log"
