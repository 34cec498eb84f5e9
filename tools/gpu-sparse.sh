#!/usr/bin/env bash
# The sparse population storage against the box on the device, with the carried solver
# (.carry/gpu-bin, tools/carry.sh --gpu-binary), in about a minute (55 s on an H200):
# the card's copy rate (tools/pull_ceiling), the bitwise tests of the storages and launches on the GPU,
# the fused TRT-Bouzidi kernel (both storages, both wall stages, fp32 and fp64) on the
# paper's lattice (80 x 80 x 320) and on the large one (320 x 320 x 640, 52 M cells in
# the box), the Fig. 5 capsule step in both storages, and Nsight Compute's DRAM bytes
# and time of the fused kernel in both. Results: $OUT/sparse.txt, $OUT/bench-sparse.jsonl
# and the profiles $OUT/ncu-sparse-*.txt.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-sparse.sh
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
begin_log sparse
say "pull ceiling (the card's copy rate)"
timeout 90 .carry/tools/pull_ceiling > "$out/pull-ceiling.txt" 2>&1
grep -E "copy|tube" "$out/pull-ceiling.txt" | head -12 | tee -a "$log"
peak=$(sed -n 's/.*device-to-device copy \([0-9.e+]*\) B\/s.*/\1/p' "$out/pull-ceiling.txt")
peak=${peak:-3.0e12}
# The distributed tests need MPI: the carried MPI build (.carry/mpi-bin, tools/carry.sh
# --mpi-binary), on 1 and 2 ranks of the one GPU.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
for ranks in 1 2; do
  say "bitwise tests on the GPU, $ranks rank(s) (storages, launches, wall stages; mpi-bin $(cut -c1-7 .carry/mpi-bin/commit))"
  timeout 120 mpirun -n $ranks -x LD_LIBRARY_PATH .carry/mpi-bin/test_parallel --gtest_brief=1 \
    --gtest_color=no --gtest_filter='*Sparse*:*Tiles*:*WallPass*' 2>&1 \
    | grep -E "PASSED|FAILED|differing|Failure" | sort | uniq -c | head -12 | tee -a "$log"
done
timing=(--steps 200 --repeats 5 --warmup 50)
say "fused kernel, paper's lattice"
timeout 120 "$capflow" bench --diameter 80 --length 320 --collision trt --wall bouzidi \
  --kernel specialised --cells both --wall-stage both --precision both "${timing[@]}" \
  --peak-bandwidth "$peak" --json "$json" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
say "fused kernel, large lattice"
timeout 180 "$capflow" bench --diameter 320 --length 640 --collision trt --wall bouzidi \
  --kernel specialised --cells both --precision both --steps 100 --repeats 5 --warmup 20 \
  --peak-bandwidth "$peak" --json "$json" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
  for cells in box sparse; do
    say "Fig. 5 step, $prec, $cells"
    timeout 120 "$capflow" bench --scene "$work/fig5_$prec.toml" --cells "$cells" "${timing[@]}" \
      --json "$json" 2>&1 | grep -E "^scene|^full step|^fluid only|^capsule stages" | tee -a "$log"
  done
done
for prec in fp32 fp64; do
  for cells in box sparse; do
    name=ncu-sparse-$prec-$cells.txt
    timeout 90 ncu --clock-control none --kernel-name-base demangled \
      --kernel-name "regex:launch_cells" --launch-skip 3 --launch-count 1 \
      --section Occupancy --section LaunchStats \
      --metrics dram__bytes_read.sum,dram__bytes_write.sum,gpu__time_duration.sum \
      "$capflow" bench --diameter 80 --length 320 --collision trt --wall bouzidi \
      --kernel specialised --cells "$cells" --precision "$prec" --steps 4 --repeats 1 --warmup 2 \
      > "$out/$name" 2>&1
    say "Nsight Compute, fused kernel, $prec, $cells"
    grep -E "dram__bytes|gpu__time_duration|Achieved Occupancy|Registers Per" "$out/$name" \
      | tee -a "$log"
  done
done
rm -rf "$work"
