#!/usr/bin/env python3
"""Compares the CSV outputs of two capflow runs of the same scene (e.g. CPU and GPU).

Every numeric column of timeseries.csv and profiles.csv is compared; the difference of
a column is taken relative to that column's largest magnitude, so a flow rate passing
through zero does not inflate it, but never relative to less than --floor: columns
that are round-off by construction (the volume error under projection, ~1e-11; a
centroid coordinate that is zero by symmetry) would otherwise compare noise with
noise. The default floor, 1e-5, is the smallest level any reported (normalised)
quantity is asked to meet: the volume-error bound of 1e-3 %. Exits 1 if any column
differs by more than --tol.
Standard library only: the GPU machine has no numpy.
"""
import argparse
import csv
import sys
from pathlib import Path


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument("--tol", type=float, default=1e-10)
    parser.add_argument("--floor", type=float, default=1e-5)
    parser.add_argument("--files", nargs="+", default=["timeseries.csv", "profiles.csv"])
    args = parser.parse_args()
    worst = 0.0
    for name in args.files:
        a = read_columns(Path(args.first) / name)
        b = read_columns(Path(args.second) / name)
        if a.keys() != b.keys() or any(len(a[k]) != len(b[k]) for k in a):
            print(f"{name}: the two runs have different columns or lengths")
            return 1
        for key in a:
            scale = max(max(abs(v) for v in a[key]), args.floor)
            diff = max(abs(x - y) for x, y in zip(a[key], b[key])) / scale
            worst = max(worst, diff)
            print(f"{name:16s} {key:28s} max relative difference {diff:.3e}")
    verdict = "agree" if worst <= args.tol else "DIFFER"
    print(f"runs {verdict}: worst {worst:.3e} (tolerance {args.tol:.1e})")
    return 0 if worst <= args.tol else 1


if __name__ == "__main__":
    sys.exit(main())
