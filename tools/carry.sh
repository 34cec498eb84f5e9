#!/usr/bin/env bash
# Puts into .carry/ (ignored by git) what the GPU machine lacks and the build needs:
# the toml++ headers (header-only use). The device tool carries .carry with the tree.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p .carry/include
cp -r /usr/include/toml++ .carry/include/
echo "carried: $(du -sh .carry | cut -f1) in .carry"
