#!/usr/bin/env bash
# The shortest useful device batch (about a minute, no build, no PyTorch): the carried
# solver (.carry/gpu-bin) against the carried baseline (.carry/gpu-bin-base) on the
# same card, for the fused TRT-Bouzidi kernel and the Fig. 5 capsule step in fp32 and
# fp64, the first solver also with the other collision operators and wall rules, the
# other launches (tiles of the section, a thread per fluid cell; the Fig. 5 step too), on the
# Fig. 2 scene and on the large lattice (the others with MRT and on the large lattice
# too), then the CPU-GPU comparison of the capsule scene. The bandwidth limit is
# PEAK_BANDWIDTH (B/s, read + write), by default 0: each bench measures the card's copy rate;
# tools/gpu-carried-batch.sh passes the rate the pull ceiling measured on the card at
# hand. Results in $OUT/quick-compare.txt.
# Usage (repository root, GPU machine, .carry carried):
#   tools/gpu-quick-compare.sh [SOLVER_DIR ...]   (default: .carry/gpu-bin .carry/gpu-bin-base)
# Each SOLVER_DIR holds a capflow binary, its libraries and its commit (tools/carry.sh);
# the CPU-GPU comparison runs the first.
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
log=$out/quick-compare.txt
py=python3
for candidate in python3 /usr/bin/python3; do
  if "$candidate" -c 'import numpy' 2> /dev/null; then py=$candidate; break; fi
done
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
  # The same step with explicit Euler for the node advance: its cost beside RK4's. Equal
  # to RK4 at Re = 0.2, first order off it at Re = 10 (docs/accuracy-cost.md).
  sed "s/^precision = .*/precision = \"$prec\"\nmembrane_integrator = \"euler\"/" \
    inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_euler_$prec.toml"
done
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$log"
timing=(--steps 200 --repeats 5 --warmup 50)
peak=${PEAK_BANDWIDTH:-0}
echo "bandwidth limit: $peak B/s" | tee -a "$log"
solvers=("$@")
[[ ${#solvers[@]} -gt 0 ]] || solvers=(.carry/gpu-bin .carry/gpu-bin-base)
for dir in "${solvers[@]}"; do
  echo "=== $dir (commit $(cut -c1-7 "$dir/commit"))" | tee -a "$log"
  # The first solver also launches the box in tiles and a thread per fluid cell, and the
  # sparse storage (--cells all; the scenes' own storage, sparse for a tube from d61fa29
  # on, is what --scene times), and runs the wall rules in a pass of their own
  # (--wall-stage, from cb1c4e6 on).
  cells=(--cells box) stages=(fused)
  [[ "$dir" == "${solvers[0]}" ]] && cells=(--cells all --wall-stage both) stages=(fused separate)
  export LD_LIBRARY_PATH="$PWD/$dir:$PWD/.carry/lib"
  json=$out/bench-$(cut -c1-7 "$dir/commit").jsonl
  "$dir/capflow" bench --diameter 80 --length 320 --collision trt --wall bouzidi \
    --kernel specialised "${cells[@]}" --precision both "${timing[@]}" --peak-bandwidth "$peak" \
    --json "$json" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
  # The others also MRT and the large lattice, rules in the kernel: the first solver's
  # runs below have these rows too, so each change is measured against its baseline.
  if [[ "$dir" != "${solvers[0]}" ]]; then
    "$dir/capflow" bench --diameter 80 --length 320 --collision mrt --wall bouzidi \
      --kernel specialised --cells box --precision both "${timing[@]}" --peak-bandwidth "$peak" \
      --json "$json" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
    "$dir/capflow" bench --diameter 320 --length 640 --collision trt --wall bouzidi \
      --kernel specialised --cells box --precision both --steps 100 --repeats 5 --warmup 20 \
      --peak-bandwidth "$peak" --json "$json" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
  fi
  for prec in fp32 fp64; do
    for stage in "${stages[@]}"; do
      stage_option=()
      [[ ${#stages[@]} -gt 1 ]] && stage_option=(--wall-stage "$stage")
      "$dir/capflow" bench --scene "$work/fig5_$prec.toml" "${stage_option[@]}" "${timing[@]}" \
        --json "$json" 2>&1 | grep -E "^scene|^full step|^fluid only|^capsule" | tee -a "$log"
    done
  done
done
# The first solver's other collision operators and wall rules on the paper's lattice
# (what each choice costs), and the Fig. 2 step (Re = 0.2, MRT: the longest run).
export LD_LIBRARY_PATH="$PWD/${solvers[0]}:$PWD/.carry/lib"
for choice in "bgk bouzidi" "mrt bouzidi" "trt bounce-back" "bgk bounce-back"; do
  read -r collision wall <<< "$choice"
  "${solvers[0]}/capflow" bench --diameter 80 --length 320 --collision "$collision" --wall "$wall" \
    --kernel specialised --cells box --wall-stage both --precision both "${timing[@]}" \
    --peak-bandwidth "$peak" --json "$out/bench-choices.jsonl" 2>&1 | grep -E "fp32|fp64" \
    | tee -a "$log"
done
for stage in fused separate; do
  "${solvers[0]}/capflow" bench --scene inputs/paper/fig2_ca0.2.toml --wall-stage $stage \
    "${timing[@]}" --json "$out/bench-fig2.jsonl" 2>&1 \
    | grep -E "^scene|^full step|^fluid only|^capsule" | tee -a "$log"
done
for prec in fp32 fp64; do
  "${solvers[0]}/capflow" bench --scene "$work/fig5_euler_$prec.toml" "${timing[@]}" \
    --json "$out/bench-fig5-euler.jsonl" 2>&1 | grep -E "^scene|^full step|^fluid only|^capsule" \
    | tee -a "$log"
done
# The Fig. 5 step with the box launched in tiles of the section (first solver).
for prec in fp32 fp64; do
  for cells in tiles8 tiles16; do
    "${solvers[0]}/capflow" bench --scene "$work/fig5_$prec.toml" --cells $cells "${timing[@]}" \
      --json "$out/bench-fig5-tiles.jsonl" 2>&1 | grep -E "^scene|^full step|^fluid only|^capsule" \
      | tee -a "$log"
  done
done
# The large lattice (51.5 M fluid cells) with the first solver only.
"${solvers[0]}/capflow" bench --diameter 320 --length 640 --collision trt --wall bouzidi \
  --kernel specialised --cells all --wall-stage both --precision both --steps 100 --repeats 5 \
  --warmup 20 \
  --peak-bandwidth "$peak" --json "$out/bench-large.jsonl" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
export LD_LIBRARY_PATH="$PWD/${solvers[0]}:$PWD/.carry/lib"
"${solvers[0]}/capflow" run .carry/reference/capsule_short.toml --out "$work/capsule-gpu" > /dev/null
# The bound of tools/gpu-check.sh (1e-7, set before any GPU run; reasons there).
$py tools/compare_runs.py .carry/reference/capsule-cpu "$work/capsule-gpu" --tol 1e-7 2>&1 \
  | tail -2 | tee -a "$log"
rm -rf "$work"
