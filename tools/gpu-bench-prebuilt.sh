#!/usr/bin/env bash
# The GPU measurements that need only the solver, run from the CUDA binary that
# `tools/carry.sh --gpu-binary` built on the CPU machine (.carry/gpu-bin): for a device
# session too short for tools/gpu-check.sh, whose first step is a build of several
# minutes. Fused kernel (box and fluid-cell launch, fp32 and fp64) on the paper's
# lattice and a 51 M-fluid-cell one, the capsule step's stages, and the CPU-GPU capsule
# comparison. Usage (repository root): OUT=DIR tools/gpu-bench-prebuilt.sh
set -uo pipefail
out=${OUT:-/tmp/gpu-bench-prebuilt}
mkdir -p "$out"
export LD_LIBRARY_PATH="$PWD/.carry/gpu-bin:$PWD/.carry/lib:${LD_LIBRARY_PATH:-}"
capflow=.carry/gpu-bin/capflow
py=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import numpy' 2> /dev/null; then py=$candidate; break; fi
done
echo "binary of commit $(cat .carry/gpu-bin/commit)" | tee "$out/commit.txt"
nvidia-smi --query-gpu=name,memory.total,clocks.max.memory,driver_version --format=csv \
  | tee "$out/device.txt"
"$capflow" info | tee "$out/info.txt"
peak=$(timeout 90 python3 tools/copy_bandwidth.py 2> "$out/copy-bandwidth.err" || echo 2.99e12)
echo "device-to-device copy (read + write): $peak B/s" | tee "$out/copy-bandwidth.txt"
timing=(--steps 200 --repeats 7 --warmup 50)
"$capflow" bench --diameter 80 --length 320 --collision trt --wall bouzidi --cells both \
  --precision both "${timing[@]}" --peak-bandwidth "$peak" --json "$out/bench.jsonl" \
  | tee "$out/bench.txt"
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$out/fig5_$prec.toml"
  "$capflow" bench --scene "$out/fig5_$prec.toml" "${timing[@]}" \
    --json "$out/bench-capsule.jsonl" | tee -a "$out/bench-capsule.txt"
done
sed 's/^\[numerics\]$/[numerics]\nmembrane_integrator = "euler"/' "$out/fig5_fp32.toml" > "$out/fig5_fp32_euler.toml"
"$capflow" bench --scene "$out/fig5_fp32_euler.toml" "${timing[@]}" \
  --json "$out/bench-capsule.jsonl" | tee -a "$out/bench-capsule.txt"
"$capflow" run inputs/validation/womersley_tube.toml --out "$out/womersley-gpu" | tail -2
# The bounds of tools/gpu-check.sh (set before any GPU run; reasons there).
$py tools/compare_runs.py .carry/reference/womersley-cpu "$out/womersley-gpu" --tol 1e-10 \
  | tail -3 | tee "$out/compare-womersley.txt"
"$capflow" run .carry/reference/capsule_short.toml --out "$out/capsule-gpu" | tail -2
$py tools/compare_runs.py .carry/reference/capsule-cpu "$out/capsule-gpu" --tol 1e-7 \
  | tail -3 | tee "$out/compare-capsule.txt"
"$capflow" bench --diameter 320 --length 640 --collision trt --wall bouzidi --cells both \
  --precision both --steps 100 --repeats 5 --warmup 20 --peak-bandwidth "$peak" \
  --json "$out/bench.jsonl" | tee -a "$out/bench.txt"
