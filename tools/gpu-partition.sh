#!/usr/bin/env bash
# The coupling on multiprocessors of its own (numerics.coupling_multiprocessors) against
# shared ones, on the device, with the carried solver (.carry/gpu-bin, tools/carry.sh
# --gpu-binary): the carried test suites first (tools/gpu-carried-tests.sh; the bitwise
# overlap tests include the split), then the Fig. 5 step (sparse storage, fp32 and fp64)
# with 0 (shared), 8, 16, 24 and 32 multiprocessors kept for the coupling, the chain's
# stages timed alone and beside the fluid in each, then every row of the scene's bench
# with 16 kept.
# Last, the ceiling tool (.carry/tools/pull_ceiling) with the dense tube's rows aligned.
# Results: $OUT/partition.txt, $OUT/bench-partition.jsonl, $OUT/carried-tests.txt,
# $OUT/pull-ceiling.txt.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-partition.sh [counts]
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
log=$out/partition.txt
json=$out/bench-partition.jsonl
counts=${1:-0,8,16,24,32}
: > "$log"
export LD_LIBRARY_PATH=$PWD/.carry/gpu-bin:$PWD/.carry/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
capflow=.carry/gpu-bin/capflow
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee -a "$log"
echo "solver commit $(cut -c1-7 .carry/gpu-bin/commit)" | tee -a "$log"
say "carried test suites"
OUT=$out timeout 240 tools/gpu-carried-tests.sh > /dev/null 2>&1
cat "$out/carried-tests.txt" >> "$log"
grep -E "FAILED|passed" "$out/carried-tests.txt" | cut -c1-100
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
  say "Fig. 5 step, $prec, sparse, coupling multiprocessors $counts"
  timeout 150 "$capflow" bench --scene "$work/fig5_$prec.toml" --steps 200 --repeats 5 --warmup 50 \
    --coupling-multiprocessors "$counts" --json "$json" 2>&1 | tee -a "$log"
  # Every row of the scene's bench with 16 kept for the coupling (the other coupling
  # layout, the chain beside the fluid as the scene runs it).
  sed "s/^precision = .*/&\ncoupling_multiprocessors = 16/" "$work/fig5_$prec.toml" > "$work/fig5_${prec}_split.toml"
  say "Fig. 5 step, $prec, sparse, the scene with coupling_multiprocessors = 16"
  timeout 120 "$capflow" bench --scene "$work/fig5_${prec}_split.toml" --steps 200 --repeats 5 \
    --warmup 50 --json "$json" 2>&1 | tee -a "$log"
done
# The cheaper node advance with the split (fp32): what RK4's three extra interpolations
# cost when the chain has multiprocessors of its own.
sed "s/^coupling_multiprocessors = 16/&\nmembrane_integrator = \"euler\"/" "$work/fig5_fp32_split.toml" \
  > "$work/fig5_fp32_split_euler.toml"
say "Fig. 5 step, fp32, sparse, coupling_multiprocessors = 16, explicit Euler"
timeout 120 "$capflow" bench --scene "$work/fig5_fp32_split_euler.toml" --steps 200 --repeats 5 \
  --warmup 50 --json "$json" 2>&1 | grep -E "^full step|^fluid only|^capsule stages|^sum" | tee -a "$log"
rm -rf "$work"
# The ceiling tool's dense tube with rows aligned to a sector or a line (tube-d32B,
# tube-d128B) against unaligned (tube-dens) and the box: whether the sparse storage's
# rows that start anywhere hold it below the box's rate.
say "pull ceiling: the dense tube aligned"
timeout 90 .carry/tools/pull_ceiling > "$out/pull-ceiling.txt" 2>&1
grep -E "copy|tube-d|^pull\+BGK .*block 256 min_blocks 1" "$out/pull-ceiling.txt" | tee -a "$log"
