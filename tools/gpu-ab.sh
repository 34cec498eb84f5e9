#!/usr/bin/env bash
# Builds against each other on the same card, interleaved (all of them in turn, twice) so
# that the card's drift shows as the spread of each: the fused kernel on the
# paper's lattice (sparse storage, fp32, fp16s and fp64), the Fig. 5 step with its chain's
# stage table (fp32, fp16s, fp64), and once the large lattice (320 x 320 x 640: fp32 in
# the box, fp16s sparse, each precision's faster storage).
# Results: $OUT/ab.txt (everything the benches print), $OUT/bench-ab.jsonl.
# Usage (repository root, GPU machine): tools/gpu-ab.sh [SOLVER_DIR ...]
#   each SOLVER_DIR a capflow binary, its libraries and its commit (tools/carry.sh); by
#   default the baseline .carry/gpu-bin-base, then the carried solver (.carry/gpu-bin or
#   $CAPFLOW_BIN).
set -uo pipefail
cd "$(dirname "$0")/.."
source tools/gpu-session.sh
solvers=("$@")
[[ ${#solvers[@]} -gt 0 ]] || solvers=(.carry/gpu-bin-base "$bin")
begin_log ab
for dir in "${solvers[@]}"; do echo "solver $(cat "$dir/commit") ($dir)" | tee -a "$log"; done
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
  for dir in "${solvers[@]}"; do
    say "round $round: $dir ($(cat "$dir/commit"))"
    bench "$dir" --diameter 80 --length 320 --precision all --cells sparse --steps 200 \
      --repeats 7 --warmup 20
    for prec in fp32 fp16s fp64; do
      echo "--- Fig. 5 step, $prec" | tee -a "$log"
      bench "$dir" --scene "$work/fig5_$prec.toml" --steps 200 --repeats 5 --warmup 50
    done
  done
done
for dir in "${solvers[@]}"; do
  say "large lattice: $dir ($(cat "$dir/commit"))"
  bench "$dir" --diameter 320 --length 640 --precision fp32 --cells box --steps 40 --repeats 5 \
    --warmup 10
  bench "$dir" --diameter 320 --length 640 --precision fp16s --cells sparse --steps 40 \
    --repeats 5 --warmup 10
done
say done
rm -rf "$work"
