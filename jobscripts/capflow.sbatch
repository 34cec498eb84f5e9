#!/bin/bash
# A long capflow run on Slurm that survives its time limit: Slurm sends SIGUSR1 five
# minutes before the end (--signal), capflow writes a checkpoint and exits 4, and this
# script submits its own continuation, which restarts from the newest checkpoint.
#
#   sbatch --ntasks=2 jobscripts/capflow.sbatch SCENE.toml OUT_DIR
#
# One GPU per task (rank); the channel is split along z over the tasks. Set CAPFLOW to
# the binary (default: build/cuda/src/capflow) and CAPFLOW_MAX_CHAIN to bound the
# number of continuations (default 50).
#SBATCH --job-name=capflow
#SBATCH --ntasks=1
#SBATCH --gpus-per-task=1
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --output=capflow-%j.log
set -uo pipefail

scene=${1:?usage: sbatch jobscripts/capflow.sbatch SCENE.toml OUT_DIR}
out=${2:?usage: sbatch jobscripts/capflow.sbatch SCENE.toml OUT_DIR}
capflow=${CAPFLOW:-build/cuda/src/capflow}
chain=${CAPFLOW_CHAIN:-0}
max_chain=${CAPFLOW_MAX_CHAIN:-50}

restart=()
if compgen -G "$out/checkpoints/checkpoint_*.h5" > /dev/null; then
  restart=(--restart latest)
fi

# The solver runs in the background so that this shell can take the signal and pass it
# on (a batch shell waiting in the foreground never runs its trap).
srun --kill-on-bad-exit=1 "$capflow" run "$scene" --out "$out" "${restart[@]}" &
solver=$!
trap 'echo "capflow.sbatch: time limit near, asking capflow to checkpoint"; kill -USR1 $solver' USR1
wait $solver
code=$?
# wait returns early when the trap fires: wait for the solver's own exit.
while kill -0 $solver 2> /dev/null; do wait $solver; code=$?; done

case $code in
  0) echo "capflow.sbatch: run complete" ;;
  4)
    if (( chain + 1 >= max_chain )); then
      echo "capflow.sbatch: stopped after $max_chain continuations"; exit 4
    fi
    echo "capflow.sbatch: checkpoint written, submitting continuation $((chain + 1))"
    CAPFLOW_CHAIN=$((chain + 1)) sbatch --ntasks="${SLURM_NTASKS:-1}" "$0" "$scene" "$out" ;;
  3) echo "capflow.sbatch: numerical blow-up (see $out/blowup.h5; the last good checkpoints are kept)" ;;
  2) echo "capflow.sbatch: bad input (see the log)" ;;
  *) echo "capflow.sbatch: capflow exited with $code" ;;
esac
exit $code
