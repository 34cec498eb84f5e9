#!/usr/bin/env bash
# Snapshots of a short capsule run: every dataset the XDMF files reference is read back
# with h5py (what ParaView needs), and timeseries.h5 holds the CSV's columns.
# Usage: test_snapshots.sh CAPFLOW PYTHON SOURCE_DIR WORKDIR
set -euo pipefail
capflow=$1 python=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
sed -e 's/^t_star_end = .*/t_star_end = 0.5/' -e 's/^profile_every = .*/profile_every = 0.5/' \
    -e 's/^progress_every = .*/progress_every = 100.0\nsnapshot_every = 0.25\nsnapshot_stride = 2/' \
    "$source/inputs/capsule_demo.toml" > "$work/scene.toml"
"$capflow" run "$work/scene.toml" --out "$work/out" > "$work/run.log"
"$python" "$source/tools/check_xdmf.py" "$work/out/snapshots"
"$python" - "$work/out" <<'PY'
import sys, h5py, numpy as np
out = sys.argv[1]
csv = np.genfromtxt(f"{out}/timeseries.csv", delimiter=",", names=True)
with h5py.File(f"{out}/timeseries.h5", "r") as f:
    for name in csv.dtype.names:
        assert np.allclose(f[name][...], csv[name], equal_nan=True, rtol=1e-11), name
print("timeseries.h5 OK")
PY
