#!/usr/bin/env bash
# A change's outcome on the card it is measured on: the fused kernel (TRT and MRT with
# Bouzidi walls, BGK with bounce-back, on the paper's 80 x 80 x 320 lattice) and the
# Fig. 5 capsule step, timed with a baseline
# solver carried from an earlier commit (.carry/gpu-bin-base: a .carry/gpu-bin that
# `tools/carry.sh --gpu-binary` made then, renamed) and with this tree's solver
# (build/gpu, which tools/gpu-check.sh builds, or with CAPFLOW_PREBUILT=1 the carried
# .carry/gpu-bin), one after the other in the same call. Results in
# $OUT/against-baseline.txt.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-against-baseline.sh
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
export LD_LIBRARY_PATH="$PWD/.carry/gpu-bin-base:$PWD/.carry/lib:${LD_LIBRARY_PATH:-}"
timing=(--steps 200 --repeats 7 --warmup 50)
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
done
log=$out/against-baseline.txt
for build in baseline current; do
  capflow=build/gpu/src/capflow
  label="this tree"
  if [[ "${CAPFLOW_PREBUILT:-0}" == 1 ]]; then
    capflow=.carry/gpu-bin/capflow
    label="this tree ($(cut -c1-7 .carry/gpu-bin/commit), carried)"
  fi
  if [[ $build == baseline ]]; then
    capflow=.carry/gpu-bin-base/capflow
    label="baseline $(cut -c1-7 .carry/gpu-bin-base/commit)"
  fi
  echo "=== $label" | tee -a "$log"
  for operator in "trt bouzidi" "mrt bouzidi" "bgk bounce-back"; do
    read -r collision wall <<< "$operator"
    echo "--- $collision, $wall" | tee -a "$log"
    "$capflow" bench --diameter 80 --length 320 --collision "$collision" --wall "$wall" \
      --kernel specialised --precision both "${timing[@]}" 2>&1 | grep -E "fp32|fp64" | tee -a "$log"
  done
  for prec in fp32 fp64; do
    "$capflow" bench --scene "$work/fig5_$prec.toml" "${timing[@]}" 2>&1 \
      | grep -E "^scene|^full step|^fluid only|^capsule" | tee -a "$log"
  done
done
rm -rf "$work"
