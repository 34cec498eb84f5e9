#!/usr/bin/env bash
# One-off device check of the 8-byte record (gpu-bin-rec8) beside the 16-byte one
# (gpu-bin-rec16, 735179b) and the table chain before them (old-solver, a36cb54): the fluid
# kernel on three sections, the Fig. 5 step, the GPU tests, ncu's bytes, then the Fig. 5
# case to t* = 400 in fp32. Everything lands in $OUT/all.tar.gz (few files come back).
set -uo pipefail
R=$OUT/r; mkdir -p "$R"
log=$R/record8.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
w=$(mktemp -d)
for p in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$p\"/" inputs/paper/fig5_ca0.05_A2.toml > "$w/fig5_$p.toml"
done
with() { local b=$1; shift; LD_LIBRARY_PATH=$PWD/.carry/lib "$@"; }
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
fluid() { # build diameter length cells steps tag
  say "$1 fluid $2 x $3, $4"
  with $1 timeout 150 .carry/$1/capflow bench --diameter $2 --length $3 --precision both \
    --cells $4 --steps $5 --repeats 7 --warmup 20 --json "$R/fluid-$1-$6.jsonl" 2>&1 \
    | grep -E "^specialised" | tee -a "$log"
}
for rep in a b; do for b in old-solver gpu-bin-rec16 gpu-bin-rec8; do
  fluid $b 80 320 sparse 200 paper-$rep; done; done
for b in old-solver gpu-bin-rec16 gpu-bin-rec8; do fluid $b 160 640 sparse 100 mid; done
for b in old-solver gpu-bin-rec16; do fluid $b 320 640 sparse 50 large; done
fluid gpu-bin-rec8 320 640 both 50 large
fluid old-solver 320 640 sparse 50 large-again
scene() { # build precision
  say "$1 Fig. 5 step $2"
  with "$1" timeout 100 ".carry/$1/capflow" bench --scene "$w/fig5_$2.toml" --steps 200 \
    --repeats 5 --warmup 50 --json "$R/scene-$1-$2.jsonl" > "$w/s.txt" 2>&1
  echo "exit $?" >> "$w/s.txt"; cat "$w/s.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
}
for p in fp32 fp64; do for b in old-solver gpu-bin-rec8; do scene $b $p; done; done
for t in .carry/gpu-bin-rec8/tests/test_*; do
  say "test $(basename "$t")"
  with gpu-bin-rec8 timeout 150 "$t" --gtest_brief=1 > "$w/t.txt" 2>&1; echo "exit $?" | tee -a "$log"
  grep -E "PASSED|FAILED|Failure" "$w/t.txt" | head -20 | tee -a "$log"
done
NCU=$(ls /usr/local/cuda*/bin/ncu | head -1)
for d in "80 320" "320 640"; do
  set -- $d
  say "ncu gpu-bin-rec8 fp32 sparse $1 x $2"
  with gpu-bin-rec8 timeout 90 "$NCU" --clock-control none --kernel-name-base demangled \
    --kernel-name "regex:launch_cells" --launch-skip 4 --launch-count 1 \
    --section SpeedOfLight --section Occupancy --section WarpStateStats \
    --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum \
    .carry/gpu-bin-rec8/capflow bench --diameter $1 --length $2 --cells sparse --precision fp32 \
    --steps 4 --repeats 1 --warmup 2 > "$R/ncu-rec8-$1.txt" 2>&1
  grep -E "dram__bytes|gpu__time_duration|Achieved Occupancy|Warp Cycles Per Issued|spends" \
    "$R/ncu-rec8-$1.txt" | head -8 | tee -a "$log"
done
say "Fig. 5 to t* = 400, fp32, gpu-bin-rec8"
OUT=$R CAPFLOW_BIN=.carry/gpu-bin-rec8 timeout 330 tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
tail -4 "$R/fig5-run.log" | tee -a "$log"
say done
tar -czf "$OUT/all.tar.gz" -C "$OUT" r && rm -rf "$R"
