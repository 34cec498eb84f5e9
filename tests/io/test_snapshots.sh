#!/usr/bin/env bash
# Snapshots of a short capsule run: every dataset the XDMF files reference is read back
# with h5py (what ParaView needs), and timeseries.h5 holds the CSV's columns.
# Usage: test_snapshots.sh CAPFLOW PYTHON SOURCE_DIR WORKDIR
set -euo pipefail
capflow=$1 python=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
sed -e 's/^t_star_end = .*/t_star_end = 0.5/' -e 's/^profile_every = .*/profile_every = 0.5/' \
    -e 's/^progress_every = .*/progress_every = 100.0\nsnapshot_every = 0.25\nsnapshot_stride = 2\nsnapshot_midplanes = true/' \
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
# The capsule is displaced along x only, so the whole flow is mirror-symmetric in y
# about the axis. The plane of normal x must then hold an even u_z(y) (a swapped or
# reversed axis breaks it), and the plane of normal y, the symmetry plane itself, must
# have u_y = 0 (one cell plane beside the axis, as without the mean of the two, has
# u_y of the capsule's secondary flow, printed below). 1e-6 of the largest u_z allows
# for the round-off of the spreading order over the 400 steps.
"$python" - "$work/out/snapshots" <<'PY'
import sys, glob, h5py, numpy as np
files = sorted(glob.glob(f"{sys.argv[1]}/snapshot_*.h5"))
with h5py.File(files[-1], "r") as f:
    ux = f["midplane_x/velocity"][...]
    uy = f["midplane_y/velocity"][...]
    beside = f["fluid/velocity"][...][:, 4, :, 1]  # the y = 8 plane (stride 2), 1.5 cells off
nz, ny, one, _ = ux.shape
assert one == 1 and uy.shape[1] == 1 and uy.shape[0] == nz, (ux.shape, uy.shape)
uz = ux[:, :, 0, 2]
scale = np.abs(uz).max()
assert scale > 0 and np.all(np.isfinite(uz))
asym = np.abs(uz - uz[:, ::-1]).max() / scale
assert asym < 1e-6, f"mid-plane u_z not even in y: {asym:.2e}"
u_y = np.abs(uy[:, 0, :, 1]).max() / scale
assert u_y < 1e-6, f"u_y on the symmetry plane: {u_y:.2e}"
print(f"mid-planes OK (u_z(y) even to {asym:.1e}, u_y on the symmetry plane {u_y:.1e}, "
      f"{np.abs(beside).max() / scale:.1e} 1.5 cells beside it)")
PY
