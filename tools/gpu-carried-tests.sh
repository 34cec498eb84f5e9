#!/usr/bin/env bash
# The unit and validation tests on the GPU without a build there: the test binaries
# `tools/carry.sh --gpu-binary` built on the CPU machine (CUDA backend, no MPI or HDF5,
# in .carry/gpu-bin/tests, or $CAPFLOW_BIN/tests). The tests that need MPI or HDF5 are not among them; the full
# suite runs with tools/gpu-check.sh. Results in $OUT/carried-tests.txt, one line a binary.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-carried-tests.sh
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
log=$out/carried-tests.txt
echo "test binaries of commit $(cut -c1-7 "$bin/commit") ($bin)" | tee "$log"
failed=0
# A build carried for timing only holds no test binaries: nothing to run.
shopt -s nullglob
for test in "$bin"/tests/test_*; do
  name=$(basename "$test")
  start=$(date +%s)
  if "$test" --gtest_brief=1 > "$out/$name.log" 2>&1; then status=passed; else status=FAILED; failed=1; fi
  passed=$(grep -c '^\[       OK \]' "$out/$name.log")
  summary=$(grep -E '^\[  (PASSED|FAILED)  \]' "$out/$name.log" | head -2 | tr '\n' ' ')
  echo "$name: $status in $(($(date +%s) - start)) s; $summary" | tee -a "$log"
  [[ "$status" == FAILED ]] && grep -E '^\[  FAILED  \]|Failure|error' "$out/$name.log" | head -20 | tee -a "$log"
done
# The logs of the binaries that passed say nothing the summary does not.
for f in "$out"/test_*.log; do grep -q '^\[  FAILED' "$f" || rm -f "$f"; done
exit $failed
