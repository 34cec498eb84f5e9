#!/usr/bin/env bash
# Puts into .carry/ (ignored by git) what the GPU machine lacks and the build needs:
# the toml++ headers (header-only use) and METIS. The device tool carries .carry with the tree.
set -euo pipefail
cd "$(dirname "$0")/.."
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
echo "carried: $(du -sh .carry | cut -f1) in .carry"
