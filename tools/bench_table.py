#!/usr/bin/env python3
"""Markdown tables for docs/performance.md from the JSON lines of `capflow bench --json`.

Usage: tools/bench_table.py FILE.jsonl [...]
Fluid-kernel records (with "kernel") become one table, scene-stage records (with
"scene") another. Standard library only.
"""
import json
import sys


def main():
    fluid, scenes = [], []
    for path in sys.argv[1:]:
        with open(path) as f:
            for line in f:
                if line.strip():
                    r = json.loads(line)
                    (fluid if "kernel" in r else scenes).append(r)
    if fluid:
        print("| lattice | collision | walls | kernel | precision | step [ms] | MLUPS "
              "| B/cell | GB/s | of 2.99 TB/s |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for r in fluid:
            print(f"| {r['diameter']}×{r['diameter']}×{r['length']} ({r['fluid_cells'] / 1e6:.2f} M "
                  f"fluid) | {r['collision']} | {r['wall']} | {r['kernel']} | {r['precision']} "
                  f"| {1e3 * r['median_step_s']:.4f} | {r['mlups']:.0f} "
                  f"| {r['bytes_per_update']:.1f} | {r['bandwidth_gbs']:.0f} "
                  f"| {100 * r['fraction_of_peak']:.1f} % |")
    if scenes:
        print()
        print("| scene | precision | ranks | full step [ms] | fluid [ms] | capsule [ms] "
              "| step / fluid | halo [ms] | halo kB/rank | MLUPS |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for r in scenes:
            print(f"| {r['scene']} | {r['precision']} | {r['ranks']} | {1e3 * r['step_s']:.4f} "
                  f"| {1e3 * r['fluid_s']:.4f} | {1e3 * r['capsule_s']:.4f} "
                  f"| {r['step_s'] / r['fluid_s']:.3f} | {1e3 * r['halo_s']:.4f} "
                  f"| {r['halo_bytes'] / 1e3:.0f} | {r['mlups']:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
