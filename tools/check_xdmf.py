#!/usr/bin/env python3
"""Checks that ParaView can read an XDMF series: parses every .xdmf file of a folder and
reads every HDF5 dataset it references with h5py, comparing the declared dimensions.
Exits 1 on the first problem. Usage: tools/check_xdmf.py SNAPSHOT_FOLDER"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py


def check(xdmf):
    root = ET.parse(xdmf).getroot()
    n_items = n_steps = 0
    for grid in root.iter("Grid"):
        if grid.get("GridType") == "Uniform":
            n_steps += 1
            if grid.find("Time") is None:
                raise SystemExit(f"{xdmf}: a time step without <Time>")
    for item in root.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        file_name, dataset = item.text.strip().split(":")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        with h5py.File(xdmf.parent / file_name, "r") as f:
            data = f[dataset][...]
        if data.shape != dims:
            raise SystemExit(f"{xdmf}: {file_name}:{dataset} has shape {data.shape}, "
                             f"the XDMF declares {dims}")
        n_items += 1
    print(f"{xdmf.name}: {n_steps} time steps, {n_items} datasets read")
    return n_steps


def main():
    folder = Path(sys.argv[1])
    files = sorted(folder.glob("*.xdmf"))
    if not files:
        raise SystemExit(f"no .xdmf in {folder}")
    for xdmf in files:
        if check(xdmf) == 0:
            raise SystemExit(f"{xdmf}: no time steps")
    print("XDMF OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
