#!/usr/bin/env bash
# One-off device check: where the sparse fp32 kernel loses to the box on a large section
# (ncu, rec8 = 8-byte record build), then the Fig. 5 case to t* = 400 in fp64 with rec8.
set -uo pipefail
R=$OUT/r; mkdir -p "$R"
log=$R/ncu-and-fp64.txt
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$log"
export LD_LIBRARY_PATH=$PWD/.carry/lib
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
NCU=$(ls /usr/local/cuda*/bin/ncu | head -1)
for c in "box 320 640" "sparse 320 640" "sparse 80 320"; do
  set -- $c
  say "ncu rec8 fp32 $1 $2 x $3"
  timeout 120 "$NCU" --clock-control none --kernel-name-base demangled \
    --kernel-name "regex:launch_cells" --launch-skip 4 --launch-count 1 \
    --section SpeedOfLight --section MemoryWorkloadAnalysis --section MemoryWorkloadAnalysis_Tables \
    --section Occupancy --section WarpStateStats --section SchedulerStats --section LaunchStats \
    --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum,lts__t_sector_hit_rate.pct,l1tex__t_sector_hit_rate.pct,l1tex__t_sectors_pipe_lsu_mem_global_op_ld.sum,l1tex__t_requests_pipe_lsu_mem_global_op_ld.sum,lts__t_sectors_srcunit_tex_op_read.sum,lts__t_sectors_srcunit_tex_op_write.sum,smsp__warps_issue_stalled_long_scoreboard_per_warp_active.pct,smsp__warps_issue_stalled_lg_throttle_per_warp_active.pct \
    .carry/rec8/capflow bench --diameter $2 --length $3 --cells $1 --precision fp32 \
    --steps 4 --repeats 1 --warmup 2 > "$R/ncu-$1-$2.txt" 2>&1
  grep -E "dram__|gpu__time|hit_rate|sectors|requests|stalled|Achieved Occupancy|Warp Cycles Per Issued|Throughput  |Eligible|Issued Warp" \
    "$R/ncu-$1-$2.txt" | head -30 | tee -a "$log"
done
say "Fig. 5 to t* = 400, fp64, rec8"
OUT=$R CAPFLOW_BIN=.carry/rec8 timeout 420 tools/gpu-fig5-run.sh fp64 2>&1 | tee -a "$log"
tail -3 "$R/fig5-run.log" | tee -a "$log"
say done
tar -czf "$OUT/all.tar.gz" -C "$OUT" r && rm -rf "$R"
