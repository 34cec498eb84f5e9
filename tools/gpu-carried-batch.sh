#!/usr/bin/env bash
# Every measurement that needs no build on the GPU machine, in one device call of about
# six minutes: the carried solvers side by side (tools/gpu-quick-compare.sh: every
# .carry/gpu-bin* present, this commit's first), the carried tests, the pull ceiling
# (.carry/tools/pull_ceiling, from tools/pull_ceiling.cu) and Nsight Compute on the
# fluid kernel and the capsule step (tools/gpu-profile.sh). Each part has its own time
# limit, so one that hangs costs its limit, not the call. Everything lands in
# $OUT/batch.tgz (the device returns at most 8 files), the printed output also in
# $OUT/batch.txt.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-carried-batch.sh
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
work=$(mktemp -d)
solvers=(.carry/gpu-bin)
for dir in .carry/gpu-bin-*; do
  [[ -x "$dir/capflow" ]] && solvers+=("$dir")
done
{
  nvidia-smi
  OUT=$work timeout 200 bash tools/gpu-quick-compare.sh "${solvers[@]}"
  OUT=$work timeout 100 bash tools/gpu-carried-tests.sh
  timeout 60 .carry/tools/pull_ceiling
  OUT=$work CAPFLOW_PREBUILT=1 timeout 150 bash tools/gpu-profile.sh
} > "$work/batch.txt" 2>&1
mkdir -p "$out"
cp "$work/batch.txt" "$out/batch.txt"
tar czf "$out/batch.tgz" -C "$work" .
rm -rf "$work"
grep -v '^\s*$' "$out/batch.txt" | tail -150
