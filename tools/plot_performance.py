#!/usr/bin/env python3
"""The fused kernel's speed against the memory-bandwidth limit, from `capflow bench --json`.

Usage: tools/plot_performance.py [--with-wall-pass] [--mlups] OUT.png
       LABEL=FILE.jsonl[,FILE.jsonl] [LABEL=...]

One group of bars per kernel configuration (lattice, collision, walls, launch), one bar
per precision and label (e.g. a baseline commit and the current one on the same card;
a label's records may come from several files),
as the fraction of the bandwidth limit that each record carries (`fraction_of_peak`),
with the MLUPS written on the bar; --mlups plots the MLUPS themselves instead, which is
what compares fp16s (half the bytes an update) with fp32 and fp64. Precisions: fp32, fp16s,
fp64, those present. Records of the wall rules in a pass of their own are left out unless
--with-wall-pass. Needs numpy and matplotlib.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_records(path):
    with open(path) as f:
        return [r for r in (json.loads(line) for line in f if line.strip()) if "kernel" in r]


def configuration(r):
    stage = ", wall pass" if r.get("wall_stage") == "separate" else ""
    return (f"{r['diameter']}×{r['diameter']}×{r['length']}\n{r['collision']}, {r['wall']}"
            f"\n{r['kernel']}, {r.get('launch', 'box')}{stage}")


def main():
    args = sys.argv[1:]
    with_wall_pass = "--with-wall-pass" in args
    plot_mlups = "--mlups" in args
    args = [a for a in args if a not in ("--with-wall-pass", "--mlups")]
    if len(args) < 2:
        print(__doc__)
        return 2
    out = args[0]
    series = []
    for arg in args[1:]:
        label, _, paths = arg.partition("=")
        records = [r for path in paths.split(",") for r in read_records(path)
                   if with_wall_pass or r.get("wall_stage") != "separate"]
        series.append((label, records))
    configs = []
    for _, records in series:
        for r in records:
            if configuration(r) not in configs:
                configs.append(configuration(r))
    present = {r["precision"] for _, records in series for r in records}
    precisions = [p for p in ("fp32", "fp16s", "fp64") if p in present]
    bars = [(label, precision) for label, records in series for precision in precisions
            if any(r["precision"] == precision for r in records)]
    width = 0.8 / len(bars)
    fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(configs)), 4.5))
    for b, (label, precision) in enumerate(bars):
        records = dict(series)[label]
        values, mlups = [], []
        for c in configs:
            match = [r for r in records if configuration(r) == c and r["precision"] == precision]
            key = "mlups" if plot_mlups else "fraction_of_peak"
            values.append(match[-1][key] if match else np.nan)
            mlups.append(match[-1]["mlups"] if match else np.nan)
        x = np.arange(len(configs)) + (b - (len(bars) - 1) / 2) * width
        rects = ax.bar(x, values, width, label=f"{label} {precision}")
        for rect, m in zip(rects, mlups):
            if np.isfinite(m):
                ax.annotate(f"{m:,.0f}", (rect.get_x() + rect.get_width() / 2, rect.get_height()),
                            ha="center", va="bottom", fontsize=7, rotation=90)
    if plot_mlups:
        ax.set_ylabel("MLUPS (fluid cells)")
        ax.set_ylim(0, 1.25 * max(r["mlups"] for _, records in series for r in records))
    else:
        ax.axhline(1.0, color="k", lw=1)
        ax.axhline(0.94, color="k", lw=0.8, ls="--")
        ax.text(len(configs) - 0.5, 0.95, "target 94 %", ha="right", va="bottom", fontsize=8)
        ax.set_ylim(0, 1.15)
        ax.set_ylabel("fraction of the bandwidth limit (MLUPS on the bars)")
    ax.set_xticks(np.arange(len(configs)))
    ax.set_xticklabels(configs, fontsize=8)
    devices = sorted({r["device"] for _, records in series for r in records})
    ax.set_title(f"fused stream-collide, {', '.join(devices)}", fontsize=10)
    ax.legend(fontsize=8, ncol=2, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    return 0


if __name__ == "__main__":
    sys.exit(main())
