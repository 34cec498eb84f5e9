# Sourced by the device scripts (tools/gpu-*.sh), from the repository root: the output
# folder $out ($OUT on the device, ./out elsewhere; absolute, created), the carried
# solver ($capflow, in $bin: .carry/gpu-bin, or $CAPFLOW_BIN where set: another carried
# build, e.g. .carry/gpu-bin-chain) and its libraries on the library path, CUDA's tools
# on the path, say(), which prints a section header to the screen and to $log, and
# begin_log.
out=${OUT:-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export PATH=/usr/local/cuda/bin:$PATH
bin=${CAPFLOW_BIN:-.carry/gpu-bin}
export LD_LIBRARY_PATH=$PWD/$bin:$PWD/.carry/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
capflow=$bin/capflow
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
# begin_log NAME: $log = $out/NAME.txt (emptied) and $json = $out/bench-NAME.jsonl, headed
# by the card and the carried solver's commit.
begin_log() {
  log=$out/$1.txt
  json=$out/bench-$1.jsonl
  : > "$log"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee -a "$log"
  echo "solver commit $(cut -c1-7 "$bin/commit") ($bin)" | tee -a "$log"
}
