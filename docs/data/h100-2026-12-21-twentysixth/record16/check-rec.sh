#!/usr/bin/env bash
# One-off device check of 735179b (the sparse storage's one-record table) beside a36cb54's
# solver (the same fluid code as before the change): fluid kernel A/B/A/B, the Fig. 5 step,
# the GPU tests, and ncu's warp stalls of both sparse fp32 kernels.
set -uo pipefail
log=$OUT/record.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
w=$(mktemp -d)
for p in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$p\"/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
done
with() { local b=$1; shift; LD_LIBRARY_PATH=$PWD/.carry/$b:$PWD/.carry/lib "$@"; }
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
fluid() { # build diameter length cells steps tag
  say "$1 fluid $2 x $3, $4"
  with $1 timeout 150 .carry/$1/capflow bench --diameter $2 --length $3 --precision both \
    --cells $4 --steps $5 --repeats 7 --warmup 20 --json "$OUT/fluid-$1-$6.jsonl" 2>&1 \
    | tail -6 | tee -a "$log"
}
fluid old-solver 80 320 sparse 200 paper-a
fluid gpu-bin-rec 80 320 sparse 200 paper-a
fluid old-solver 80 320 sparse 200 paper-b
fluid gpu-bin-rec 80 320 sparse 200 paper-b
fluid old-solver 320 640 sparse 50 large
fluid gpu-bin-rec 320 640 both 50 large
scene() { # build precision
  say "$1 Fig. 5 step $2"
  with "$1" timeout 100 ".carry/$1/capflow" bench --scene "$w/fig5_$2.toml" --steps 200 \
    --repeats 5 --warmup 50 --json "$OUT/scene-$1-$2.jsonl" > "$w/s.txt" 2>&1
  echo "exit $?" >> "$w/s.txt"; cat "$w/s.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
}
for p in fp32 fp64; do for b in old-solver gpu-bin-rec; do scene $b $p; done; done
for t in .carry/gpu-bin-rec/tests/test_*; do
  say "test $(basename "$t")"
  with gpu-bin-rec timeout 150 "$t" --gtest_brief=1 > "$w/t.txt" 2>&1; echo "exit $?" | tee -a "$log"
  grep -E "PASSED|FAILED|Failure" "$w/t.txt" | head -20 | tee -a "$log"
done
NCU=$(ls /usr/local/cuda*/bin/ncu | head -1)
for b in old-solver gpu-bin-rec; do for d in "80 320" "320 640"; do
  set -- $d
  say "ncu $b fp32 sparse $1 x $2"
  with $b timeout 90 "$NCU" --clock-control none --kernel-name-base demangled \
    --kernel-name "regex:launch_cells" --launch-skip 4 --launch-count 1 \
    --section SpeedOfLight --section Occupancy --section WarpStateStats \
    --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum \
    .carry/$b/capflow bench --diameter $1 --length $2 --cells sparse --precision fp32 \
    --steps 4 --repeats 1 --warmup 2 > "$OUT/ncu-$b-$1.txt" 2>&1
  grep -E "dram__bytes|gpu__time_duration|Achieved Occupancy|Registers Per|Warp Cycles Per Issued|spends|stalled" \
    "$OUT/ncu-$b-$1.txt" | head -14 | tee -a "$log"
done; done
say done
