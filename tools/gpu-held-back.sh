#!/usr/bin/env bash
# A held-back build (.carry/gpu-bin-chain, or $HELD_BACK) timed beside HEAD's
# (.carry/gpu-bin) on the device, the most telling measurement first, so that a call cut
# short by a small device budget still returns what matters: the Fig. 5 step in fp32 of
# both builds (sparse storage; the capped rows and the chain's stage tables where the build
# has them), the held-back build's core and IBM tests (its new GPU code paths), the step
# in fp64 of both, the rest of its tests, then, with `run`, the Fig. 5 case to t* = 400 in
# fp32, compared bitwise with the twentieth session's run. Everything goes to
# $OUT/held-back.txt as it comes, with each bench's JSON in $OUT/bench-{held-back,head}.jsonl
# (three files, so all come back). Shares tools/gpu-session.sh with the other device scripts.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-held-back.sh [run]
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
held_back=${HELD_BACK:-.carry/gpu-bin-chain}
head_bin=.carry/gpu-bin
CAPFLOW_BIN=$held_back source tools/gpu-session.sh
begin_log held-back
echo "head: $(cut -c1-7 "$head_bin/commit") ($head_bin)" | tee -a "$log"
work=$(mktemp -d)
for prec in fp32 fp64; do
  sed "s/^precision = .*/precision = \"$prec\"/" inputs/paper/fig5_ca0.05_A2.toml \
    > "$work/fig5_$prec.toml"
done
# with_build DIR COMMAND...: COMMAND with DIR's libraries on the library path.
with_build() {
  local dir=$1
  shift
  LD_LIBRARY_PATH=$PWD/$dir:$PWD/.carry/lib "$@"
}
bench() {
  local name=$1 dir=$2 prec=$3
  say "$name, Fig. 5 step, $prec, sparse"
  with_build "$dir" timeout 100 "$dir/capflow" bench --scene "$work/fig5_$prec.toml" \
    --steps 200 --repeats 5 --warmup 50 --json "$out/bench-$name.jsonl" > "$work/b.txt" 2>&1
  echo "exit $?" >> "$work/b.txt"
  cat "$work/b.txt" >> "$log"
  grep -E "^full step|^fluid only|^capsule stages|^exit" "$work/b.txt"
}
tests() {
  local test
  for test in "$@"; do
    [[ -x "$held_back/tests/$test" ]] || continue
    say "held back: $test"
    with_build "$held_back" timeout 120 "$held_back/tests/$test" --gtest_brief=1 \
      > "$work/t.log" 2>&1
    echo "exit $?" >> "$log"
    grep -E '^\[  (PASSED|FAILED)  \]|Failure|error:' "$work/t.log" | head -30 | tee -a "$log"
  done
}
bench held-back "$held_back" fp32
bench head "$head_bin" fp32
tests test_core test_ibm
bench held-back "$held_back" fp64
bench head "$head_bin" fp64
for test in "$held_back"/tests/test_*; do
  name=$(basename "$test")
  [[ "$name" == test_core || "$name" == test_ibm ]] || tests "$name"
done
if [[ "${1:-}" == run ]]; then
  say "held back: Fig. 5 to t* = 400, fp32"
  OUT=$work CAPFLOW_BIN=$held_back tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
fi
rm -rf "$work"
