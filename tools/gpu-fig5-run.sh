#!/usr/bin/env bash
# The paper's Fig. 5 case (Re = 10, Ca = 0.05, f* = 0.02, A = 2, 32 cells per diameter)
# end to end to t* = 400 on the device with the carried solver (.carry/gpu-bin); in fp32
# its r_c/R and every other column are compared with the twentieth session's run of the
# same scene (a change that only reorders work must not change a digit); fp16s (fp32
# arithmetic, 16-bit populations) is compared with it too, and its differences printed.
# With T_END below 400 the run stops there and is compared with the reference's rows up
# to it.
# Results: $OUT/fig5-run/ (timeseries, summary) and $OUT/fig5-run.log.
# Usage (repository root, GPU machine): tools/gpu-fig5-run.sh [fp32|fp64|fp16s] [T_END]
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
prec=${1:-fp32}
t_end=${2:-400}
scene=$(mktemp --suffix=.toml)
numerics="precision = \"$prec\""
[[ "$prec" == fp16s ]] && numerics='precision = "fp32"\npopulation_format = "fp16s"'
sed -e "s/^precision = .*/$numerics/" -e "s/^t_star_end = .*/t_star_end = $t_end/" \
  inputs/paper/fig5_ca0.05_A2.toml > "$scene"
run=$out/fig5-run
rm -rf "$run"
"$capflow" run "$scene" --out "$run" > "$out/fig5-run.log" 2>&1
echo "exit $?" >> "$out/fig5-run.log"
grep -E "^done|exit" "$out/fig5-run.log"
reference=docs/data/h200-2026-12-20-twentieth/fig5-sparse-t400
if [[ "$t_end" != 400 ]]; then
  # The reference's header and its rows to t* = T_END (a sample every 0.5 t*).
  mkdir -p "$run/reference"
  rows=$(awk -v t="$t_end" 'BEGIN { printf "%d", 2 * t + 2.5 }')
  head -n "$rows" "$reference/timeseries.csv" > "$run/reference/timeseries.csv"
  reference=$run/reference
fi
[[ "$prec" == fp32 ]] && python3 tools/compare_runs.py "$reference" "$run" --files timeseries.csv \
  --tol 0 2>&1 | tail -2
[[ "$prec" == fp16s ]] && python3 tools/compare_runs.py "$reference" "$run" --files timeseries.csv \
  --tol 1 2>&1 | tail -20
rm -f "$scene"
