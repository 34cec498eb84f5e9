#!/usr/bin/env bash
# A stop signal (SIGUSR1, Slurm's warning) makes the run checkpoint and exit 4; a run
# killed with SIGKILL at any moment, even inside a checkpoint write, leaves its newest
# checkpoint valid. Usage: test_signals.sh CAPFLOW WORKDIR
set -uo pipefail
capflow=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
cat > "$work/scene.toml" <<'SCENE'
[channel]
radius_over_a0 = 2.5
length_over_a0 = 20.0
cells_per_a0 = 8
[flow]
Re = 10.0
[run]
t_star_end = 1000.0
sample_every = 0.05
checkpoint_every = 0.01
checkpoint_keep = 2
progress_every = 1.0
SCENE
fail() { echo "FAIL: $*"; exit 1; }

# 1. SIGUSR1: checkpoint, exit code 4, and the checkpoint restarts.
"$capflow" run "$work/scene.toml" --out "$work/signal" > "$work/signal.log" 2>&1 &
pid=$!
for _ in $(seq 100); do grep -q "^checkpoint" "$work/signal.log" && break; sleep 0.2; done
kill -USR1 $pid
wait $pid
code=$?
[[ $code -eq 4 ]] || fail "exit code $code after SIGUSR1 (expected 4)"
grep -q "stop signal" "$work/signal.log" || fail "no stop message"
latest=$(ls "$work"/signal/checkpoints/checkpoint_*.h5 | sort | tail -1)
"$capflow" verify "$latest" || fail "the signal's checkpoint does not verify"
echo "SIGUSR1: exit 4, $(basename "$latest") valid"

# 2. SIGKILL at random moments: the newest checkpoint is always valid.
for attempt in 1 2 3 4 5; do
  rm -rf "$work/kill"
  "$capflow" run "$work/scene.toml" --out "$work/kill" > "$work/kill.log" 2>&1 &
  pid=$!
  for _ in $(seq 100); do grep -q "^checkpoint" "$work/kill.log" && break; sleep 0.1; done
  if (( attempt <= 3 )); then
    # Inside a write: as soon as a temporary file exists.
    for _ in $(seq 2000); do compgen -G "$work/kill/checkpoints/*.tmp" > /dev/null && break; sleep 0.005; done
  else
    sleep "0.$((RANDOM % 10))$((RANDOM % 10))"
  fi
  kill -9 $pid
  wait $pid 2> /dev/null
  latest=$(ls "$work"/kill/checkpoints/checkpoint_*.h5 2> /dev/null | sort | tail -1)
  [[ -n "$latest" ]] || fail "attempt $attempt: no checkpoint left"
  "$capflow" verify "$latest" > /dev/null || fail "attempt $attempt: $latest does not verify"
  tmp=$(ls "$work"/kill/checkpoints/*.tmp 2> /dev/null | wc -l)
  echo "SIGKILL attempt $attempt: $(basename "$latest") valid ($tmp unfinished .tmp left)"
done
echo "PASS"
