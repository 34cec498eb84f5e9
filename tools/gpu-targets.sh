#!/usr/bin/env bash
# Every figure of issue 6's targets table (docs/performance.md) in one call on the device,
# with the carried solver (.carry/gpu-bin, or $CAPFLOW_BIN; tools/carry.sh --gpu-binary
# builds it here): its GPU tests; the fused kernel on the paper's lattice and on a
# 320 x 320 x 640 tube, and the Fig. 5 step with its chain's stage table, in fp32, fp16s and
# fp64 (tools/gpu-ab.sh, two rounds); the Fig. 5 step with the Euler node advance; the
# Fig. 5 case end to end in the three (tools/gpu-fig5-run.sh; fp32 compared bitwise with
# the stored reference). On an H100 the whole batch takes about 12 minutes of steps, more
# than one device call's 10: give T_END (t*, at least 25, the scene's profile interval) for
# a shorter end-to-end run.
# Results: $OUT/targets.tgz (everything) and $OUT/targets.txt (the lines that fill the table).
# Usage (repository root, GPU machine, .carry carried): tools/gpu-targets.sh [T_END]
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
t_end=${1:-400}
if ! [[ "$t_end" =~ ^[0-9]+$ ]] || ((t_end < 25 || t_end > 400)); then
  echo "gpu-targets.sh: T_END is $t_end; allowed: a whole t* in [25, 400] (the scene profiles every 25)" >&2
  exit 2
fi
work=$(mktemp -d)
begin_log targets
OUT=$work tools/gpu-carried-tests.sh > /dev/null
cat "$work/carried-tests.txt" >> "$log"
OUT=$work tools/gpu-ab.sh "$bin" > /dev/null 2>&1
grep -E "^===|^specialised|^full step  |^fluid only|^sum of" "$work/ab.txt" >> "$log"
say "Fig. 5 step with the Euler node advance"
for prec in fp32 fp64; do
  sed -e "s/^precision = .*/precision = \"$prec\"/" \
    -e 's/^\[numerics\]$/[numerics]\nmembrane_integrator = "euler"/' \
    inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_euler_$prec.toml"
  echo "--- $prec" >> "$log"
  timeout 120 "$capflow" bench --scene "$work/fig5_euler_$prec.toml" --steps 200 --repeats 5 \
    --warmup 50 --json "$work/bench-euler.jsonl" 2>&1 | tee "$work/euler-$prec.txt" |
    grep -E "^full step  |^fluid only|^sum of" >> "$log"
done
for prec in fp32 fp16s fp64; do
  say "Fig. 5 to t* = $t_end, $prec"
  mkdir -p "$work/fig5-$prec"
  OUT=$work/fig5-$prec tools/gpu-fig5-run.sh "$prec" "$t_end" 2>&1 | grep -E "^done|^exit|^runs" >> "$log"
  rm -rf "$work/fig5-$prec/fig5-run/checkpoints"
done
say done
cat "$log"
tar -czf "$out/targets.tgz" -C "$work" .
rm -rf "$work"
