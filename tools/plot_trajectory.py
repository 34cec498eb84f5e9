#!/usr/bin/env python3
"""r_c/R against t* with the exponential fit r* = C2 exp(-C1 t*) of summary.json, and
T_iso against t* beside it (the paper's Figs. 2b and 5). One or more run folders; --t-max
cuts every run at that t* (runs of different lengths side by side); --no-fit leaves the
fit out (a capsule that settles off the axis, where the exponential does not apply).
Usage: tools/plot_trajectory.py RUN_DIR [RUN_DIR ...] --out trajectory.png [--t-max T]
       [--no-fit]"""
import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--out", default="trajectory.png")
    parser.add_argument("--t-max", type=float, default=np.inf)
    parser.add_argument("--no-fit", action="store_true")
    args = parser.parse_args()
    fig, (ax_r, ax_t) = plt.subplots(1, 2, figsize=(10, 4))
    for run in args.runs:
        data = np.genfromtxt(Path(run) / "timeseries.csv", delimiter=",", names=True)
        data = data[data["t_star"] <= args.t_max]
        summary = json.loads((Path(run) / "summary.json").read_text())
        label = Path(run).name
        line, = ax_r.plot(data["t_star"], data["r_c_over_R"], label=label)
        fit = summary.get("capsule", {})
        if fit.get("fit_points", 0) >= 3 and not args.no_fit:
            t = data["t_star"]
            ax_r.plot(t, fit["fit_c2"] * np.exp(-fit["fit_c1"] * t), "--", color=line.get_color(),
                      label=f"fit C1 = {fit['fit_c1']:.3g}")
        ax_t.plot(data["t_star"], data["T_iso_mean"], color=line.get_color(), label=label)
    ax_r.set_xlabel("t*")
    ax_r.set_ylabel("r_c / R")
    ax_r.legend()
    ax_t.set_xlabel("t*")
    ax_t.set_ylabel("<T_iso> / Gs")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
