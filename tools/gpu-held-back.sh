#!/usr/bin/env bash
# Held-back builds (.carry/gpu-bin-chain and .carry/gpu-bin-fold where carried, or the
# folders in $HELD_BACK, space-separated, each with tests) timed beside HEAD's
# (.carry/gpu-bin) on the device, the most telling measurement first, so that a call cut
# short by a small device budget still returns what matters: the Fig. 5 step in fp32 of
# every build (sparse storage; the capped rows and the chain's stage tables where the build
# has them), the last held-back build's core, IBM and membrane tests (its new GPU code
# paths), the step in fp64 of every build, the rest of its tests, then, with `run`, the
# Fig. 5 case to t* = 400 in fp32 with the held-back build of the fastest fp32 step,
# compared bitwise with the twentieth session's run. Everything goes to $OUT/held-back.txt
# as it comes, with each bench's JSON in $OUT/bench-NAME.jsonl (NAME: the build's folder).
# Shares tools/gpu-session.sh with the other device scripts.
# `quick` stops after the fp32 steps and those tests (for a device budget under ~350 s).
# Usage (repository root, GPU machine, .carry carried): tools/gpu-held-back.sh [run|quick]
set -uo pipefail
cd "$(dirname "$0")/.." || exit 1
default_held_back=
for dir in .carry/gpu-bin-chain .carry/gpu-bin-fold; do
  [[ -x $dir/capflow ]] && default_held_back+=" $dir"
done
read -r -a held_back <<< "${HELD_BACK:-$default_held_back}"
(( ${#held_back[@]} > 0 )) || { echo "no held-back build carried" >&2; exit 1; }
tested=${held_back[-1]}
head_bin=.carry/gpu-bin
CAPFLOW_BIN=$tested source tools/gpu-session.sh
begin_log held-back
for dir in "${held_back[@]}"; do
  echo "held back: $(cut -c1-7 "$dir/commit") ($dir)" | tee -a "$log"
done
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
  local dir=$1 prec=$2 name
  name=$(basename "$dir")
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
    [[ -x "$tested/tests/$test" ]] || continue
    say "held back ($(basename "$tested")): $test"
    with_build "$tested" timeout 120 "$tested/tests/$test" --gtest_brief=1 > "$work/t.log" 2>&1
    echo "exit $?" >> "$log"
    grep -E '^\[  (PASSED|FAILED)  \]|Failure|error:' "$work/t.log" | head -30 | tee -a "$log"
  done
}
# The fp32 step of a build's bench (its first JSON line with step_s), for the run's choice.
fp32_step() {
  grep -m1 -o '"step_s": [0-9.e+-]*' "$out/bench-$(basename "$1").jsonl" 2> /dev/null | cut -d' ' -f2
}
first_tests=(test_core test_ibm test_membrane)
for dir in "${held_back[@]}"; do bench "$dir" fp32; done
bench "$head_bin" fp32
tests "${first_tests[@]}"
[[ "${1:-}" == quick ]] && { rm -rf "$work"; exit 0; }
for dir in "${held_back[@]}"; do bench "$dir" fp64; done
bench "$head_bin" fp64
for test in "$tested"/tests/test_*; do
  name=$(basename "$test")
  [[ " ${first_tests[*]} " == *" $name "* ]] || tests "$name"
done
if [[ "${1:-}" == run ]]; then
  fastest=${held_back[0]}
  for dir in "${held_back[@]}"; do
    step=$(fp32_step "$dir")
    best=$(fp32_step "$fastest")
    [[ -n $step && -n $best ]] && awk -v a="$step" -v b="$best" 'BEGIN { exit !(a < b) }' &&
      fastest=$dir
  done
  say "held back ($(basename "$fastest")): Fig. 5 to t* = 400, fp32"
  OUT=$work CAPFLOW_BIN=$fastest tools/gpu-fig5-run.sh fp32 2>&1 | tee -a "$log"
fi
rm -rf "$work"
