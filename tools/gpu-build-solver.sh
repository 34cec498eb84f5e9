#!/usr/bin/env bash
# Builds the CUDA solver alone (sm_90) into build/gpu on the GPU machine, with the
# headers and libraries it lacks from .carry; logs into LOG_DIR. Sourced by the device
# scripts (tools/gpu-fig2.sh, tools/gpu-profile.sh), which then run build/gpu/src/capflow.
# Usage (repository root): source tools/gpu-build-solver.sh LOG_DIR
log_dir=$1
export PATH=/usr/local/cuda/bin:$PATH
export LD_LIBRARY_PATH="$PWD/.carry/lib:${LD_LIBRARY_PATH:-}"
cmake -S . -B build/gpu -G Ninja -DCAPFLOW_ENABLE_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
  -DCAPFLOW_EXTRA_INCLUDE_DIRS="$PWD/.carry/include" \
  -DCAPFLOW_EXTRA_LIBRARY_DIRS="$PWD/.carry/lib" > "$log_dir/configure.log" &&
  cmake --build build/gpu -j 16 --target capflow > "$log_dir/build.log" 2>&1 ||
  { tail -30 "$log_dir/build.log"; exit 1; }
