#!/usr/bin/env bash
# A change against its baseline on the same card, interleaved (baseline, change, baseline,
# change) so that the card's drift shows as the spread of each: the fused kernel on the
# paper's lattice (sparse storage, fp32, fp16s and fp64), the Fig. 5 step with its chain's
# stage table (fp32, fp16s, fp64), and once the large lattice (320 x 320 x 640: fp32 in
# the box, fp16s sparse, each precision's faster storage).
# Results: $OUT/ab.txt (everything the benches print), $OUT/bench-ab.jsonl.
# Usage (repository root, GPU machine): tools/gpu-ab.sh [BASE_DIR]
#   the change: the carried solver (.carry/gpu-bin or $CAPFLOW_BIN); the baseline: BASE_DIR
#   (default .carry/gpu-bin-base), a capflow binary and its commit (tools/carry.sh).
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
base=${1:-.carry/gpu-bin-base}
begin_log ab
echo "baseline commit $(cut -c1-7 "$base/commit") ($base)" | tee -a "$log"
work=$(mktemp -d)
for prec in fp32 fp16s fp64; do
  numerics="precision = \"$prec\""
  [[ "$prec" == fp16s ]] && numerics='precision = "fp32"\npopulation_format = "fp16s"'
  sed "s/^precision = .*/$numerics/" inputs/paper/fig5_ca0.05_A2.toml > "$work/fig5_$prec.toml"
done
# bench SOLVER_DIR ARGS...: one bench of that solver, all it prints kept in the log.
bench() {
  local dir=$1
  shift
  LD_LIBRARY_PATH=$PWD/$dir:$PWD/.carry/lib timeout 150 "$dir/capflow" bench "$@" \
    --json "$json" > "$work/bench.txt" 2>&1
  echo "exit $?" >> "$work/bench.txt"
  cat "$work/bench.txt" >> "$log"
  grep -E "^specialised|^full step  |^fluid only|^capsule stages|^sum of|rror|^exit [^0]" \
    "$work/bench.txt"
}
for round in 1 2; do
  for dir in "$base" "$bin"; do
    say "round $round: $dir (commit $(cut -c1-7 "$dir/commit"))"
    bench "$dir" --diameter 80 --length 320 --precision all --cells sparse --steps 200 \
      --repeats 7 --warmup 20
    for prec in fp32 fp16s fp64; do
      echo "--- Fig. 5 step, $prec" | tee -a "$log"
      bench "$dir" --scene "$work/fig5_$prec.toml" --steps 200 --repeats 5 --warmup 50
    done
  done
done
for dir in "$base" "$bin"; do
  say "large lattice: $dir (commit $(cut -c1-7 "$dir/commit"))"
  bench "$dir" --diameter 320 --length 640 --precision fp32 --cells box --steps 40 --repeats 5 \
    --warmup 10
  bench "$dir" --diameter 320 --length 640 --precision fp16s --cells sparse --steps 40 \
    --repeats 5 --warmup 10
done
say done
rm -rf "$work"
