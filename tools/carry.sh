#!/usr/bin/env bash
# Puts into .carry/ (ignored by git) what the GPU machine lacks and the build needs:
# the toml++ headers (header-only use) and METIS. The device tool carries .carry with the tree.
set -euo pipefail
cd "$(dirname "$0")/.."
# quietly COMMAND...: COMMAND with its output kept back, shown (the last 40 lines) only
# where it fails: a build's compiler errors go to ninja's standard output.
quietly() {
  local output
  output=$(mktemp)
  if ! "$@" > "$output" 2>&1; then
    tail -40 "$output" >&2
    echo "carry.sh: failed: $*" >&2
    rm -f "$output"
    exit 1
  fi
  rm -f "$output"
}
mkdir -p .carry/include
cp -r /usr/include/toml++ .carry/include/
# METIS (Debian's 5.1.0, 32-bit idx_t): header and shared library; it needs only libc/libm.
mkdir -p .carry/lib
cp /usr/include/metis.h .carry/include/
for name in libmetis.so libmetis.so.5; do cp -L /usr/lib/x86_64-linux-gnu/$name .carry/lib/$name; done
# CPU references for tools/gpu-check.sh (fp64 runs of the same scenes on this machine).
capflow=${CAPFLOW:-build/cpu/src/capflow}
mkdir -p .carry/reference
"$capflow" run inputs/validation/womersley_tube.toml --out .carry/reference/womersley-cpu > /dev/null
sed -e 's/^t_star_end = .*/t_star_end = 2.0/' -e 's/^profile_every = .*/profile_every = 1.0/' inputs/capsule_demo.toml > .carry/reference/capsule_short.toml
"$capflow" run .carry/reference/capsule_short.toml --out .carry/reference/capsule-cpu > /dev/null
# With --gpu-binary: a CUDA solver and its test binaries built here without MPI and
# HDF5 (their libraries are the CUDA runtime, fmt and METIS, carried beside them), for
# a device session too short to build them: tools/gpu-bench-prebuilt.sh runs the
# solver, tools/gpu-carried-tests.sh the tests. `--gpu-binary NAME` puts them into
# .carry/NAME instead of .carry/gpu-bin: an earlier commit's solver, checked out and built
# so, for tools/gpu-quick-compare.sh to time beside this one. `--gpu-binary NAME COMMIT`
# builds COMMIT in a worktree of its own (/tmp/capflow-NAME), tests included: a change
# held back from main until a card has run it (docs/performance.md says which).
if [[ "${1:-}" == --gpu-binary ]]; then
  target=.carry/${2:-gpu-bin}
  source=.
  if [[ -n "${3:-}" ]]; then
    source=/tmp/capflow-$2
    git worktree remove --force "$source" 2> /dev/null || rm -rf "$source"
    git worktree prune
    git worktree add --detach "$source" "$3" > /dev/null
  fi
  export PATH=/usr/local/cuda/bin:$PATH
  quietly cmake -S "$source" -B "$source/build/cuda-portable" -G Ninja -DCAPFLOW_ENABLE_CUDA=ON \
    -DCMAKE_CUDA_ARCHITECTURES=90 -DCAPFLOW_ENABLE_MPI=OFF -DCAPFLOW_ENABLE_HDF5=OFF \
    -DCAPFLOW_ENABLE_TESTS=ON -DCMAKE_BUILD_TYPE=Release -DCMAKE_COMPILE_WARNING_AS_ERROR=ON
  quietly cmake --build "$source/build/cuda-portable"
  rm -rf "$target"
  mkdir -p "$target/tests"
  cp "$source/build/cuda-portable/src/capflow" "$target/"
  # The test binaries (~25 MB) only for this commit's solver or a held-back one: the
  # device tool carries 64 MiB.
  [[ -z "${2:-}" || -n "${3:-}" ]] && find "$source/build/cuda-portable/tests" -maxdepth 1 \
    -type f -executable -name "test_*" -exec cp {} "$target/tests/" \;
  cp -L /usr/local/cuda/lib64/libcudart.so.13 /usr/lib/x86_64-linux-gnu/libfmt.so.9 "$target/"
  git -C "$source" rev-parse HEAD > "$target/commit"
  echo "carried the CUDA solver and tests: $(du -sh "$target" | cut -f1) in $target"
fi
# With --mpi-binary: a CUDA solver and test_parallel built with MPI (no HDF5) into
# .carry/mpi-bin, for the batch's distributed tests and 2-rank timing on the one GPU (the
# device's Open MPI 4.1 runs Debian's 4.1 build).
if [[ "${1:-}" == --mpi-binary ]]; then
  export PATH=/usr/local/cuda/bin:$PATH
  quietly cmake -S . -B build/cuda-mpi -G Ninja -DCAPFLOW_ENABLE_CUDA=ON -DCMAKE_CUDA_ARCHITECTURES=90 \
    -DCAPFLOW_ENABLE_MPI=ON -DCAPFLOW_ENABLE_HDF5=OFF -DCAPFLOW_ENABLE_TESTS=ON \
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_COMPILE_WARNING_AS_ERROR=ON
  quietly cmake --build build/cuda-mpi --target capflow test_parallel
  rm -rf .carry/mpi-bin
  mkdir -p .carry/mpi-bin
  cp build/cuda-mpi/src/capflow build/cuda-mpi/tests/test_parallel .carry/mpi-bin/
  git rev-parse HEAD > .carry/mpi-bin/commit
  echo "carried the CUDA + MPI solver and test_parallel: $(du -sh .carry/mpi-bin | cut -f1)"
fi
echo "carried: $(du -sh .carry | cut -f1) in .carry"
