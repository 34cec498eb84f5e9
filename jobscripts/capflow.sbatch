#!/bin/bash
# A long capflow run on Slurm that survives its time limit: Slurm sends SIGUSR1 five
# minutes before the end (--signal), capflow writes a checkpoint and exits 4, and this
# script submits its own continuation, which restarts from the newest checkpoint.
#
#   sbatch --ntasks=2 jobscripts/capflow.sbatch SCENE.toml OUT_DIR
#   sbatch jobscripts/capflow.sbatch SCENE1.toml OUT1 SCENE2.toml OUT2 ...
#
# One GPU per task (rank); the channel is split along z over the tasks. With several
# scene/folder pairs (one task) the runs share the job's GPU side by side: a capsule
# run leaves the card idle while its coupling chain runs, and three Fig. 2 runs on one
# H100 made 4,500 MLUPS together, more than the fluid kernel alone (docs/performance.md).
# Each run checkpoints on the signal; the continuation carries the unfinished ones.
# Set CAPFLOW to the binary (default: build/cuda/src/capflow) and CAPFLOW_MAX_CHAIN to
# bound the number of continuations (default 50), CAPFLOW_SRUN_MPI to the srun MPI
# plugin (default pmix: Open MPI 4 and 5 start under srun only through PMIx where the
# cluster's MpiDefault is none; `srun --mpi=list` shows the site's).
#SBATCH --job-name=capflow
#SBATCH --ntasks=1
#SBATCH --gpus-per-task=1
#SBATCH --cpus-per-task=4
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@300
#SBATCH --output=capflow-%j.log
set -uo pipefail

usage="usage: sbatch jobscripts/capflow.sbatch SCENE.toml OUT_DIR [SCENE.toml OUT_DIR ...]"
if (( $# < 2 || $# % 2 != 0 )); then
  echo "$usage"; exit 2
fi
pairs=("$@")
n_runs=$(( $# / 2 ))
capflow=${CAPFLOW:-build/cuda/src/capflow}
chain=${CAPFLOW_CHAIN:-0}
max_chain=${CAPFLOW_MAX_CHAIN:-50}

if [[ ! -x "$capflow" ]] && ! command -v "$capflow" > /dev/null; then
  echo "capflow.sbatch: no capflow binary at '$capflow' (set CAPFLOW)"; exit 2
fi
if (( n_runs > 1 && ${SLURM_NTASKS:-1} > 1 )); then
  echo "capflow.sbatch: runs side by side need one task each job (got ${SLURM_NTASKS} tasks)"
  exit 2
fi

# The solvers run in the background so that this shell can take the signal and pass it
# on (a batch shell waiting in the foreground never runs its trap). One run starts
# through srun (any number of ranks); runs side by side are single-rank processes of
# this job step, which need no MPI launcher.
solvers=()
for ((r = 0; r < n_runs; ++r)); do
  scene=${pairs[2 * r]} out=${pairs[2 * r + 1]}
  restart=()
  if compgen -G "$out/checkpoints/checkpoint_*.h5" > /dev/null; then
    restart=(--restart latest)
  fi
  if (( n_runs == 1 )); then
    srun --mpi="${CAPFLOW_SRUN_MPI:-pmix}" --kill-on-bad-exit=1 "$capflow" run "$scene" --out "$out" "${restart[@]}" &
  else
    mkdir -p "$out"
    "$capflow" run "$scene" --out "$out" "${restart[@]}" >> "$out/run.log" 2>&1 &
  fi
  solvers+=($!)
done
trap 'echo "capflow.sbatch: time limit near, asking capflow to checkpoint"; kill -USR1 "${solvers[@]}" 2> /dev/null' USR1

codes=()
for pid in "${solvers[@]}"; do
  wait "$pid"
  code=$?
  # wait returns early when the trap fires: wait for the solver's own exit.
  while kill -0 "$pid" 2> /dev/null; do wait "$pid"; code=$?; done
  codes+=("$code")
done

unfinished=()
status=0
for ((r = 0; r < n_runs; ++r)); do
  code=${codes[r]} out=${pairs[2 * r + 1]}
  case $code in
    0) echo "capflow.sbatch: $out: run complete" ;;
    4) echo "capflow.sbatch: $out: checkpoint written"
       unfinished+=("${pairs[2 * r]}" "$out") ;;
    3) echo "capflow.sbatch: $out: numerical blow-up (see $out/blowup.h5; the last good checkpoints are kept)" ;;
    2) echo "capflow.sbatch: $out: bad input (see the log)" ;;
    *) echo "capflow.sbatch: $out: capflow exited with $code" ;;
  esac
  (( code != 0 && code != 4 && status == 0 )) && status=$code
done

if (( ${#unfinished[@]} > 0 )); then
  if (( chain + 1 >= max_chain )); then
    echo "capflow.sbatch: stopped after $max_chain continuations"; exit 4
  fi
  echo "capflow.sbatch: submitting continuation $((chain + 1)) for $(( ${#unfinished[@]} / 2 )) run(s)"
  # The continuation asks for what this job got, command-line overrides included
  # (resubmitting "$0" alone would fall back to the #SBATCH lines above).
  same=(--ntasks="${SLURM_NTASKS:-1}" --job-name="${SLURM_JOB_NAME:-capflow}")
  [[ -n "${SLURM_CPUS_PER_TASK:-}" ]] && same+=(--cpus-per-task="$SLURM_CPUS_PER_TASK")
  [[ -n "${SLURM_GPUS_PER_TASK:-}" ]] && same+=(--gpus-per-task="$SLURM_GPUS_PER_TASK")
  [[ -n "${SLURM_JOB_PARTITION:-}" ]] && same+=(--partition="$SLURM_JOB_PARTITION")
  [[ -n "${SLURM_JOB_ACCOUNT:-}" ]] && same+=(--account="$SLURM_JOB_ACCOUNT")
  limit=$(squeue -h -j "${SLURM_JOB_ID:-0}" -o %l 2> /dev/null || true)
  [[ -n "$limit" && "$limit" != UNLIMITED && "$limit" != INVALID ]] && same+=(--time="$limit")
  CAPFLOW_CHAIN=$((chain + 1)) sbatch "${same[@]}" "$0" "${unfinished[@]}"
  (( status == 0 )) && status=4
fi
exit $status
