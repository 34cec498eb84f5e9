#!/usr/bin/env bash
# A blow-up (an unstable volume penalty, no projection) is caught within a few steps:
# exit 3, a message naming the fluid cell, a diagnostic dump marked not restartable,
# and the checkpoints written before it still valid; with the scene's fp64 populations
# and with 16-bit ones (fp16s: a population past 2 becomes infinite, population_format.hpp).
# Usage: test_blowup.sh CAPFLOW SRC WORK
set -uo pipefail
capflow=$1 source=$2 work=$3
for format in full fp16s; do
  run=$work/$format
  rm -rf "$run" && mkdir -p "$run"
  numerics='precision = "fp64"'
  [[ $format == fp16s ]] && numerics='precision = "fp32"\npopulation_format = "fp16s"'
  sed -e 's/^bending_modulus = 7.8e-3/bending_modulus = 7.8e-3\nvolume_stiffness = 2e4\nvolume_projection = false/' \
      -e 's/^t_star_end = .*/t_star_end = 5.0/' \
      -e 's/^progress_every = .*/progress_every = 100.0\ncheckpoint_every = 0.01/' \
      -e "s/^precision = .*/$numerics/" \
      "$source/inputs/capsule_demo.toml" > "$run/scene.toml"
  "$capflow" run "$run/scene.toml" --out "$run/out" > "$run/run.log" 2>&1
  code=$?
  grep -E "blow-up|dump" "$run/run.log"
  [[ $code -eq 3 ]] || { echo "FAIL ($format): exit $code, expected 3"; exit 1; }
  grep -q "numerical blow-up in the fluid at step .* at cell" "$run/run.log" ||
    { echo "FAIL ($format): message"; exit 1; }
  "$capflow" verify "$run/out/blowup.h5"
  [[ $? -eq 2 ]] || { echo "FAIL ($format): the dump is not marked as not restartable"; exit 1; }
  latest=$(ls "$run"/out/checkpoints/checkpoint_*.h5 | sort | tail -1)
  "$capflow" verify "$latest" || { echo "FAIL ($format): the last checkpoint before the blow-up"; exit 1; }
done
echo "PASS"
