#!/bin/bash
# A long capflow run on Slurm that survives its time limit: Slurm sends SIGUSR1 five
# minutes before the end (--signal), capflow writes a checkpoint and exits 4, and this
# script submits its own continuation, which restarts from the newest checkpoint.
#
#   sbatch --ntasks=2 jobscripts/capflow.sbatch SCENE.toml OUT_DIR
#
# One GPU per task (rank); the channel is split along z over the tasks. Set CAPFLOW to
# the binary (default: build/cuda/src/capflow) and CAPFLOW_MAX_CHAIN to bound the
# number of continuations (default 50), CAPFLOW_SRUN_MPI to the srun MPI plugin (default
# pmix: Open MPI 4 and 5 start under srun only through PMIx where the cluster's
# MpiDefault is none; `srun --mpi=list` shows the site's).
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

if [[ ! -x "$capflow" ]] && ! command -v "$capflow" > /dev/null; then
  echo "capflow.sbatch: no capflow binary at '$capflow' (set CAPFLOW)"; exit 2
fi

restart=()
if compgen -G "$out/checkpoints/checkpoint_*.h5" > /dev/null; then
  restart=(--restart latest)
fi

# The solver runs in the background so that this shell can take the signal and pass it
# on (a batch shell waiting in the foreground never runs its trap).
srun --mpi="${CAPFLOW_SRUN_MPI:-pmix}" --kill-on-bad-exit=1 "$capflow" run "$scene" --out "$out" "${restart[@]}" &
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
    # The continuation asks for what this job got, command-line overrides included
    # (resubmitting "$0" alone would fall back to the #SBATCH lines above).
    same=(--ntasks="${SLURM_NTASKS:-1}" --job-name="${SLURM_JOB_NAME:-capflow}")
    [[ -n "${SLURM_CPUS_PER_TASK:-}" ]] && same+=(--cpus-per-task="$SLURM_CPUS_PER_TASK")
    [[ -n "${SLURM_GPUS_PER_TASK:-}" ]] && same+=(--gpus-per-task="$SLURM_GPUS_PER_TASK")
    [[ -n "${SLURM_JOB_PARTITION:-}" ]] && same+=(--partition="$SLURM_JOB_PARTITION")
    [[ -n "${SLURM_JOB_ACCOUNT:-}" ]] && same+=(--account="$SLURM_JOB_ACCOUNT")
    limit=$(squeue -h -j "${SLURM_JOB_ID:-0}" -o %l 2> /dev/null || true)
    [[ -n "$limit" && "$limit" != UNLIMITED && "$limit" != INVALID ]] && same+=(--time="$limit")
    CAPFLOW_CHAIN=$((chain + 1)) sbatch "${same[@]}" "$0" "$scene" "$out" ;;
  3) echo "capflow.sbatch: numerical blow-up (see $out/blowup.h5; the last good checkpoints are kept)" ;;
  2) echo "capflow.sbatch: bad input (see the log)" ;;
  *) echo "capflow.sbatch: capflow exited with $code" ;;
esac
exit $code
