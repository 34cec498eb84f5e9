#!/usr/bin/env bash
# The capsule chain's stages on the device, with the carried solver (.carry/gpu-bin,
# tools/carry.sh --gpu-binary): the carried test suites (tools/gpu-carried-tests.sh),
# then the Fig. 5 step (sparse storage, fp32 and fp64) with the chain's stages timed alone
# and beside the fluid (`capflow bench --scene`), the step with the explicit Euler advance,
# then the Fig. 5 case end to end to
# t* = 400 in fp32 (tools/gpu-fig5-run.sh), compared bitwise with the twentieth session's.
# Results: $OUT/chain.txt, $OUT/bench-chain.jsonl, $OUT/carried-tests.txt, $OUT/fig5-run*.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-chain.sh [no-run]
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
begin_log chain
say "carried test suites"
OUT=$out timeout 240 tools/gpu-carried-tests.sh > /dev/null 2>&1
cat "$out/carried-tests.txt" >> "$log"
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
  say "Fig. 5 step, $prec, sparse"
  timeout 150 "$capflow" bench --scene "$work/fig5_$prec.toml" --steps 200 --repeats 5 --warmup 50 \
    --json "$json" 2>&1 | tee -a "$log"
done
# The cheaper node advance (fp32): what RK4's three extra interpolations cost now.
sed "s/^precision = .*/&\nmembrane_integrator = \"euler\"/" "$work/fig5_fp32.toml" > "$work/fig5_euler.toml"
say "Fig. 5 step, fp32, sparse, explicit Euler"
timeout 120 "$capflow" bench --scene "$work/fig5_euler.toml" --steps 200 --repeats 5 --warmup 50 \
  --json "$json" 2>&1 | grep -E "^full step|^fluid only|^capsule stages|^sum" | tee -a "$log"
rm -rf "$work"
if [[ "${1:-}" != no-run ]]; then
  say "Fig. 5 to t* = 400, fp32"
  OUT=$out tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
fi
