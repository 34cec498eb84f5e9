#!/usr/bin/env python3
"""The u_z profile across the channel at every profile time of a run against the exact
(Womersley, Poiseuille or Couette) solution. Usage: tools/plot_profile.py RUN_DIR
--out profile.png"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run")
    parser.add_argument("--out", default="profile.png")
    args = parser.parse_args()
    data = np.genfromtxt(Path(args.run) / "profiles.csv", delimiter=",", names=True)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for i, t in enumerate(np.unique(data["t_star"])):
        rows = data[data["t_star"] == t]
        colour = plt.cm.viridis(i / max(1, len(np.unique(data["t_star"])) - 1))
        ax.plot(rows["r_over_R"], rows["u_z_over_Vmax"], "o", ms=3, color=colour,
                label=f"t* = {t:.3g}")
        if np.all(np.isfinite(rows["exact"])):
            ax.plot(rows["r_over_R"], rows["exact"], "-", color=colour, lw=1)
    ax.set_xlabel("r / R")
    ax.set_ylabel("u_z / Vmax")
    ax.set_title("capflow (dots) and the exact solution (lines)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
