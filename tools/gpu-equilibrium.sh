#!/usr/bin/env bash
# The Fig. 5 equilibrium <r_c>/R (Re = 10, Ca = 0.05, A = 2) against the numerical
# parameters, on the device with the carried solver (.carry/gpu-bin), each run to t* = 60
# with <r_c>/R over t* 35-60 (the window every run of docs/validation.md's resolution
# series has). The parts (arguments, in order):
#   kernel    the Roma 3-point delta at 4 and 8 cells per a0 (Vmax 0.05; the 4-point
#             kernel's runs are the resolution series; at 16 cells and Vmax 0.05 it blows
#             up, docs/validation.md) and the steady flow (A = 0) at 16: 2 min
#   tau       resolution at fixed tau (diffusive scaling: tau = 0.8 is 4, 8, 16 cells per
#             a0 at Vmax 0.05, 0.025, 0.0125; tau = 1.1 is 8 and 16 at 0.05 and 0.025)
#             and tau at 16 cells (Vmax 0.0125 to 0.066, tau 0.8 to 2.08): 6-7 min
#   variants  16 cells, Vmax 0.05: MRT, BGK, Re = 15: 3 min
#   mach      the paper's setting (16 cells per a0) at Vmax 0.025 and 0.0125 (tau 1.1 and
#             0.8, peak Mach 0.13 and 0.065) with the 4-point kernel, then the 3-point one
#             (run in the twentieth session): 9 min
#   fine      the resolution series of docs/validation.md (4, 8, 16 cells per a0 at Vmax
#             0.05) continued to 24 and 32 (7 and 16 M cells, level-5 mesh): 7-9 min
# Results: $OUT/equilibrium.tgz (every run's trajectory, summary and scene, and the
# tables equilibrium_study.md), packed every 30 s and after each study, so that a call
# stopped at its limit still returns the trajectories so far.
# Usage (repository root, GPU machine, .carry carried): tools/gpu-equilibrium.sh tau [...]
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
pack() {
    local packed
    packed=$(mktemp)
    tar czf "$packed" -C "$work" . 2> /dev/null && mv "$packed" "$out/equilibrium.tgz"
}
(while sleep 30; do pack; done) &
packer=$!
export LD_LIBRARY_PATH=$PWD/.carry/gpu-bin:$PWD/.carry/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
study() {
    local dir=$1
    shift
    echo "=== $dir: $* ($(date +%T))"
    python3 tools/equilibrium_study.py --capflow .carry/gpu-bin/capflow --out "$work/$dir" \
        --t-end 60 --window 25 "$@"
    pack
}
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader
for part in "$@"; do
    case $part in
    kernel)
        study roma3 --cells 4 8 --vmax 0.05 --set 'numerics.delta="roma3"' --tag roma3
        study steady --cells 16 --vmax 0.05 --amplitude 0
        ;;
    tau)
        study tau --cells 4 --vmax 0.05
        study tau --cells 8 --vmax 0.05 0.025
        study tau --cells 16 --vmax 0.066 0.05 0.025 0.0125
        ;;
    variants)
        study mrt --cells 16 --vmax 0.05 --set 'numerics.collision="mrt"' --tag mrt
        study bgk --cells 16 --vmax 0.05 --set 'numerics.collision="bgk"' --tag bgk
        study re15 --cells 16 --vmax 0.05 --set flow.Re=15 --tag re15
        ;;
    mach)
        study tau --cells 16 --vmax 0.025 0.0125
        study roma3 --cells 16 --vmax 0.025 0.0125 --set 'numerics.delta="roma3"' --tag roma3
        ;;
    fine) study fine --cells 24 32 --vmax 0.05 ;;
    *) echo "unknown part '$part' (mach, kernel, tau, variants, fine)" >&2 ;;
    esac
done
kill $packer
pack
rm -rf "$work"
