#!/bin/bash
# A parameter sweep on Slurm: one scene per (Re, Ca, f*) from a template scene, each
# submitted as its own job of jobscripts/capflow.sbatch (so each member checkpoints and
# continues on its own).
#
#   jobscripts/sweep.sh TEMPLATE.toml SWEEP_DIR "0.2 10 30" "0.05 1.2" "0 0.02 0.2"
#
# The template must contain the lines 'Re = ...', 'Ca = ...' and
# 'pulsation_frequency = ...' (as inputs/paper/fig5_*.toml do); f* = 0 is steady.
# CAPFLOW_SBATCH_OPTIONS is added to every sbatch (the site's partition, account, time
# limit, ...): e.g. CAPFLOW_SBATCH_OPTIONS="--partition=gpu --time=12:00:00".
# CAPFLOW_RUNS_PER_GPU=N packs N members into each job, side by side on its GPU (for
# capsule scenes that leave the card idle during their coupling; default 1).
set -euo pipefail
template=${1:?template scene}
dir=${2:?sweep folder}
res=${3:?list of Re}
cas=${4:?list of Ca}
freqs=${5:?list of f*}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$dir"
n=0
: > "$dir/members.txt"
for re in $res; do
  for ca in $cas; do
    for f in $freqs; do
      name="Re${re}_Ca${ca}_f${f}"
      sed -e "s/^Re = .*/Re = $re/" -e "s/^Ca = .*/Ca = $ca/" \
          -e "s/^pulsation_frequency = .*/pulsation_frequency = $f/" "$template" > "$dir/$name.toml"
      if [[ "$f" == "0" || "$f" == "0.0" ]]; then
        sed -i "s/^pulsation_amplitude = .*/pulsation_amplitude = 0.0/" "$dir/$name.toml"
      fi
      "${CAPFLOW:-build/cuda/src/capflow}" check "$dir/$name.toml" > /dev/null
      echo "$name" >> "$dir/members.txt"
      n=$((n + 1))
    done
  done
done
echo "$n scenes in $dir (each checked with capflow check)"
per_job=${CAPFLOW_RUNS_PER_GPU:-1}
mapfile -t members < "$dir/members.txt"
for ((first = 0; first < ${#members[@]}; first += per_job)); do
  pairs=()
  for name in "${members[@]:first:per_job}"; do
    pairs+=("$dir/$name.toml" "$dir/$name")
  done
  # shellcheck disable=SC2086 # the options are words on purpose
  sbatch --job-name="capflow-${members[first]}" ${CAPFLOW_SBATCH_OPTIONS:-} \
    "$here/capflow.sbatch" "${pairs[@]}"
done
