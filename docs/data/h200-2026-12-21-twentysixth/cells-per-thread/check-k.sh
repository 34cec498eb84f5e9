#!/usr/bin/env bash
# One-off device check: the fused kernel with 2 and 4 cells a thread (grid-stride loop, k2
# and k4, on top of the 8-byte record) beside one cell a thread (rec8) and the old table
# chain (old-solver). Everything lands in $OUT/all.tar.gz.
set -uo pipefail
R=$OUT/r; mkdir -p "$R"
log=$R/cells-per-thread.txt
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
B="old-solver rec8 k2 k4"
for rep in a b; do for b in $B; do fluid $b 80 320 sparse 200 paper-$rep; done; done
for b in $B; do fluid $b 160 640 sparse 100 mid; done
for b in $B; do fluid $b 320 640 both 50 large; done
scene() { # build precision
  say "$1 Fig. 5 step $2"
  with "$1" timeout 100 ".carry/$1/capflow" bench --scene "$w/fig5_$2.toml" --steps 200 \
    --repeats 5 --warmup 50 --json "$R/scene-$1-$2.jsonl" > "$w/s.txt" 2>&1
  echo "exit $?" >> "$w/s.txt"; cat "$w/s.txt" >> "$log"
  grep -E "^full step  |^fluid only|^capsule stages|error|^exit" "$w/s.txt"
}
for p in fp32 fp64; do for b in rec8 k2 k4; do scene $b $p; done; done
NCU=$(ls /usr/local/cuda*/bin/ncu | head -1)
for b in k2 k4; do for d in "80 320" "320 640"; do
  set -- $d
  say "ncu $b fp32 sparse $1 x $2"
  with $b timeout 90 "$NCU" --clock-control none --kernel-name-base demangled \
    --kernel-name "regex:fused_cells" --launch-skip 4 --launch-count 1 \
    --section SpeedOfLight --section Occupancy --section WarpStateStats \
    --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum \
    .carry/$b/capflow bench --diameter $1 --length $2 --cells sparse --precision fp32 \
    --steps 4 --repeats 1 --warmup 2 > "$R/ncu-$b-$1.txt" 2>&1
  grep -E "dram__bytes|gpu__time_duration|Achieved Occupancy|Warp Cycles Per Issued|DRAM Throughput" \
    "$R/ncu-$b-$1.txt" | head -8 | tee -a "$log"
done; done
say done
tar -czf "$OUT/all.tar.gz" -C "$OUT" r && rm -rf "$R"
