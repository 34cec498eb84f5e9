#!/usr/bin/env bash
# The paper's Fig. 2 at its own resolution on the GPU: the three steady-flow focusing
# runs (Ca = 0.05, 0.2, 1.2; 16 cells per a0, 80 x 80 x 320, level-4 mesh) side by side
# on the one card, to t* = T_STAR_END or until TIME_LIMIT seconds, whichever comes
# first. A run stopped by the limit gets SIGTERM, checkpoints and writes its summary
# (C1 fitted over what it reached). Results (csv, summary.json, logs) land in
# $OUT/fig2.tgz: the device tool returns at most 8 files.
#
# Usage (repository root, GPU machine): tools/gpu-fig2.sh [T_STAR_END] [TIME_LIMIT]
set -euo pipefail
cd "$(dirname "$0")/.."
t_end=${1:-20}
limit=${2:-450}
result_dir=${OUT:-out}
mkdir -p "$result_dir"
source tools/gpu-build-solver.sh "$result_dir"
work=/tmp/capflow-fig2
rm -rf "$work" && mkdir -p "$work"
for ca in 0.05 0.2 1.2; do
  sed -e "s/^t_star_end = .*/t_star_end = $t_end/" -e 's/^progress_every = .*/progress_every = 60.0/' \
    -e 's/^profile_every = .*/profile_every = 5.0/' \
    inputs/paper/fig2_ca$ca.toml > "$work/fig2_ca$ca.toml"
  timeout -s TERM "$limit" "$capflow" run "$work/fig2_ca$ca.toml" \
    --out "$work/ca$ca" > "$work/ca$ca.log" 2>&1 &
done
wait || true
tar czf "$result_dir/fig2.tgz" --exclude='*.h5' --exclude='*.xmf' -C "$work" .
for ca in 0.05 0.2 1.2; do
  echo "=== Ca = $ca"
  tail -4 "$work/ca$ca.log"
  grep -E '"(fit_c1|fit_c2|fit_rms_log_residual|focusing_time|t_star|mlups)"' "$work/ca$ca/summary.json" 2> /dev/null || true
done
