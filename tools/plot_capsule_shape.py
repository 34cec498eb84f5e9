#!/usr/bin/env python3
"""Side views (x-z plane, flow to the right) of the capsule at chosen times, coloured by
T_iso, from a run's snapshots, with the tube walls (the paper's Figs. 2a and 5a).
Usage: tools/plot_capsule_shape.py SNAPSHOT_DIR --times 0 10 50 --radius R --out shape.png
(R: the channel's half-width in cells; by default taken from the fluid grid)."""
import argparse
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("snapshots")
    parser.add_argument("--times", nargs="*", type=float, default=None)
    parser.add_argument("--radius", type=float, default=None)
    parser.add_argument("--out", default="shape.png")
    args = parser.parse_args()
    files = sorted(Path(args.snapshots).glob("snapshot_*.h5"))
    times = [h5py.File(f, "r").attrs["t_star"] for f in files]
    wanted = args.times if args.times else [times[0], times[len(times) // 2], times[-1]]
    chosen = [files[int(np.argmin(np.abs(np.array(times) - t)))] for t in wanted]
    fig, axes = plt.subplots(len(chosen), 1, figsize=(7, 2.2 * len(chosen)), squeeze=False)
    for ax, path in zip(axes[:, 0], chosen):
        with h5py.File(path, "r") as f:
            x = f["membrane/points"][...]
            tri = f["membrane/triangles"][...]
            t_iso = f["membrane/T_iso"][...]
            grid = f["fluid/velocity"].shape
            t_star = f.attrs["t_star"]
        radius = args.radius if args.radius else 0.5 * grid[2] * 1.0
        axis = radius - 0.5
        centre_z = x[:, 2].mean()
        # Triangles facing the viewer (normal toward -y) drawn, coloured by T_iso.
        a, b, c = x[tri[:, 0]], x[tri[:, 1]], x[tri[:, 2]]
        normal_y = np.cross(b - a, c - a)[:, 1]
        front = normal_y < 0
        polys = [np.c_[p[:, 2] - centre_z, p[:, 0] - axis] for p in np.stack([a, b, c], 1)[front]]
        from matplotlib.collections import PolyCollection
        collection = PolyCollection(polys, array=t_iso[front], cmap="coolwarm", edgecolors="none")
        ax.add_collection(collection)
        ax.axhline(radius, color="k")
        ax.axhline(-radius, color="k")
        ax.axhline(0.0, color="grey", ls=":")
        ax.set_xlim(-2 * radius, 2 * radius)
        ax.set_ylim(-1.1 * radius, 1.1 * radius)
        ax.set_aspect("equal")
        ax.set_title(f"t* = {t_star:.3g}", fontsize=9)
        fig.colorbar(collection, ax=ax, label="T_iso / Gs")
    axes[-1, 0].set_xlabel("z - z_c (cells)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
