#!/usr/bin/env bash
# A blow-up (an unstable volume penalty, no projection) is caught within a few steps:
# exit 3, a message naming the fluid cell, a diagnostic dump marked not restartable,
# and the checkpoints written before it still valid. Usage: test_blowup.sh CAPFLOW SRC WORK
set -uo pipefail
capflow=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
sed -e 's/^bending_modulus = 7.8e-3/bending_modulus = 7.8e-3\nvolume_stiffness = 2e4\nvolume_projection = false/' \
    -e 's/^t_star_end = .*/t_star_end = 5.0/' \
    -e 's/^progress_every = .*/progress_every = 100.0\ncheckpoint_every = 0.01/' \
    "$source/inputs/capsule_demo.toml" > "$work/scene.toml"
"$capflow" run "$work/scene.toml" --out "$work/out" > "$work/run.log" 2>&1
code=$?
cat "$work/run.log" | grep -E "blow-up|dump"
[[ $code -eq 3 ]] || { echo "FAIL: exit $code, expected 3"; exit 1; }
grep -q "numerical blow-up in the fluid at step .* at cell" "$work/run.log" || { echo "FAIL: message"; exit 1; }
"$capflow" verify "$work/out/blowup.h5"
[[ $? -eq 2 ]] || { echo "FAIL: the dump is not marked as not restartable"; exit 1; }
latest=$(ls "$work"/out/checkpoints/checkpoint_*.h5 | sort | tail -1)
"$capflow" verify "$latest" || { echo "FAIL: the last checkpoint before the blow-up"; exit 1; }
echo "PASS"
