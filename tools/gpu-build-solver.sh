#!/usr/bin/env bash
# Builds the CUDA solver alone (sm_90) into build/gpu on the GPU machine, with the
# headers and libraries it lacks from .carry; logs into LOG_DIR. Sourced by the device
# scripts (tools/gpu-fig2.sh, tools/gpu-profile.sh), which then run $capflow.
# Usage (repository root): source tools/gpu-build-solver.sh LOG_DIR
log_dir=$1
export PATH=/usr/local/cuda/bin:$PATH
export LD_LIBRARY_PATH="$PWD/.carry/lib:${LD_LIBRARY_PATH:-}"
# CAPFLOW_PREBUILT=1: the solver `tools/carry.sh --gpu-binary` built on the CPU machine
# (.carry/gpu-bin, no MPI or HDF5), for a session with too little device time to build.
if [[ "${CAPFLOW_PREBUILT:-0}" == 1 ]]; then
  capflow=$PWD/.carry/gpu-bin/capflow
  export LD_LIBRARY_PATH="$PWD/.carry/gpu-bin:$LD_LIBRARY_PATH"
else
  cmake -S . -B build/gpu -G Ninja -DCAPFLOW_ENABLE_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
    -DCAPFLOW_EXTRA_INCLUDE_DIRS="$PWD/.carry/include" \
    -DCAPFLOW_EXTRA_LIBRARY_DIRS="$PWD/.carry/lib" > "$log_dir/configure.log" &&
    cmake --build build/gpu -j 16 --target capflow > "$log_dir/build.log" 2>&1 ||
    { tail -30 "$log_dir/build.log"; exit 1; }
  capflow=$PWD/build/gpu/src/capflow
fi
