#!/usr/bin/env bash
# A run continued from a checkpoint writes the outputs of the run that never stopped:
# timeseries.csv, profiles.csv and summary.json byte for byte (the wall time and the
# first step aside), both from the end-of-run checkpoint of a shorter run and from a
# checkpoint in the middle, where a sample falls on the checkpoint's step. profile_every
# (0.4) is off the sample grid (0.25) and the middle checkpoint (t* = 1) off its own:
# the run writes a profile at every profile step all the same, and the restart none at
# the checkpoint.
# Usage: test_restart_outputs.sh CAPFLOW WORKDIR
set -uo pipefail
capflow=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
scene() {
  cat <<SCENE
[channel]
radius_over_a0 = 2.5
length_over_a0 = 5.0
cells_per_a0 = 4
[flow]
Re = 10.0
pulsation_frequency = 0.5
pulsation_amplitude = 1.0
[capsule]
Ca = 0.5
mesh_level = 2
initial_radial_position = 0.3
[run]
t_star_end = $1
sample_every = 0.25
profile_every = 0.4
checkpoint_every = 1.0
progress_every = 1000.0
SCENE
}
scene 2.0 > "$work/short.toml"
scene 4.0 > "$work/long.toml"
fail() { echo "FAIL: $*"; exit 1; }
run() { "$capflow" run "$@" > /dev/null 2>&1 || fail "capflow run $* exited $?"; }
same() {
  for f in timeseries.csv profiles.csv; do
    cmp -s "$work/$1/$f" "$work/straight/$f" || fail "$1/$f differs from the uninterrupted run"
  done
  diff <(grep -v '"wall\|"first_step\|mlups' "$work/$1/summary.json") \
    <(grep -v '"wall\|"first_step\|mlups' "$work/straight/summary.json") > /dev/null ||
    fail "$1/summary.json differs from the uninterrupted run"
}
run "$work/long.toml" --out "$work/straight"
profile_times=$(tail -n +2 "$work/straight/profiles.csv" | cut -d, -f1 | uniq | tr '\n' ' ')
[[ "$profile_times" == "0 0.4 0.8 1.2 1.6 2 2.4 2.8 3.2 3.6 4 " ]] ||
  fail "profiles at t* = $profile_times, expected every 0.4 from 0 to 4"
run "$work/short.toml" --out "$work/continued"
run "$work/long.toml" --out "$work/continued" --restart latest
same continued
mkdir -p "$work/middle"
cp "$work/straight/timeseries.csv" "$work/straight/profiles.csv" "$work/middle/"
middle=$(ls "$work"/straight/checkpoints/checkpoint_*.h5 | sort | head -1)
run "$work/long.toml" --out "$work/middle" --restart "$middle"
same middle
echo "PASS: continued from t* = 2 and from $(basename "$middle"): outputs identical"
