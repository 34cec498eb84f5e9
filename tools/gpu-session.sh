# Sourced by the device scripts (tools/gpu-*.sh), from the repository root: the output
# folder $out ($OUT on the device, ./out elsewhere; absolute, created), the carried
# solver ($capflow, .carry/gpu-bin) and its libraries on the library path, CUDA's tools
# on the path, say(), which prints a section header to the screen and to $log, and
# begin_log.
out=${OUT:-out}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export PATH=/usr/local/cuda/bin:$PATH
export LD_LIBRARY_PATH=$PWD/.carry/gpu-bin:$PWD/.carry/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
capflow=.carry/gpu-bin/capflow
say() { echo "=== $* ($(date +%T))" | tee -a "$log"; }
# begin_log NAME: $log = $out/NAME.txt (emptied) and $json = $out/bench-NAME.jsonl, headed
# by the card and the carried solver's commit.
begin_log() {
  log=$out/$1.txt
  json=$out/bench-$1.jsonl
  : > "$log"
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee -a "$log"
  echo "solver commit $(cut -c1-7 .carry/gpu-bin/commit)" | tee -a "$log"
}
