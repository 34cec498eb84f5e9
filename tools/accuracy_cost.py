#!/usr/bin/env python3
"""What accuracy costs in time: the paper's pulsatile tube flow (R/a0 = 2.5, Re = 10,
f* = 0.02, A = 2) at 20, 40 and 80 cells per diameter, for every wall rule, collision
operator and precision (--precisions: fp32, fp64, and fp16s, fp32 arithmetic with 16-bit
populations).

Error: `capflow run` on a one-cell-long periodic tube (the flow does not vary along z)
for two periods from the developed Womersley state; the reported error is the mean
over the last period of the relative L2 velocity error against the exact Womersley
solution (summary.json, last_period.l2_error_mean).
Cost: `capflow bench` of the same kernel on the full L = 20 a0 channel, times the steps
per unit t*: the wall time one unit of t* costs on the paper's channel.

Scaling: `acoustic` (default) keeps Vmax = 0.05 lattice units at every resolution, so
the Mach number is fixed and tau grows with D (tau - 1/2 = 3 Vmax D / Re); `diffusive`
lowers Vmax as 1/D from 0.05 at the coarsest resolution, so tau stays fixed and the
steps per t* grow as D^2 instead of D.

Standard library only (the GPU machine has no numpy). Writes a Markdown table and a
JSON file. Usage: tools/accuracy_cost.py --capflow build/cuda/src/capflow --out DIR
"""
import argparse
import itertools
import json
import subprocess
import sys
from pathlib import Path

SCENE = """[channel]
shape = "tube"
radius_over_a0 = 2.5
length_over_a0 = {length}
cells_per_a0 = {cells_per_a0}
wall = "{wall}"

[flow]
Re = 10.0
pulsation_frequency = 0.02
pulsation_amplitude = 2.0
max_velocity = {max_velocity}

[numerics]
collision = "{collision}"
{numerics}

[run]
t_star_end = 100.0
sample_every = 0.5
profile_every = 50.0
progress_every = 1000.0
"""


def numerics(precision):
    """The [numerics] lines of a precision: fp16s is fp32 arithmetic, 16-bit populations."""
    if precision == "fp16s":
        return 'precision = "fp32"\npopulation_format = "fp16s"'
    return f'precision = "{precision}"'


def bench(capflow, diameter, length, collision, wall, json_path, precisions):
    json_path.unlink(missing_ok=True)
    which = "all" if "fp16s" in precisions else "both"
    subprocess.run([capflow, "bench", "--diameter", str(diameter), "--length", str(length),
                    "--collision", collision, "--wall", wall, "--precision", which,
                    "--kernel", "specialised", "--steps", "200", "--repeats", "5",
                    "--warmup", "50", "--json", str(json_path)],
                   check=True, stdout=subprocess.DEVNULL)
    rows = [json.loads(line) for line in json_path.read_text().splitlines()]
    return {r["precision"]: r["median_step_s"] for r in rows}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--capflow", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--cells-per-a0", type=int, nargs="+", default=[4, 8, 16])
    parser.add_argument("--scaling", choices=["acoustic", "diffusive"], default="acoustic")
    parser.add_argument("--walls", nargs="+", default=["bounce-back", "bouzidi"])
    parser.add_argument("--collisions", nargs="+", default=["bgk", "trt", "mrt"])
    parser.add_argument("--precisions", nargs="+", default=["fp32", "fp64"],
                        choices=["fp32", "fp16s", "fp64"])
    args = parser.parse_args()
    coarsest = min(args.cells_per_a0)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for c, wall, collision in itertools.product(args.cells_per_a0, args.walls,
                                                args.collisions):
        diameter, length = 5 * c, 20 * c
        max_velocity = 0.05 * (coarsest / c if args.scaling == "diffusive" else 1.0)
        step_s = bench(args.capflow, diameter, length, collision, wall, out / "bench.jsonl",
                       args.precisions)
        for precision in args.precisions:
            name = f"D{diameter}_{wall}_{collision}_{precision}"
            scene = out / f"{name}.toml"
            scene.write_text(SCENE.format(length=1.0 / c, cells_per_a0=c, wall=wall,
                                          collision=collision, numerics=numerics(precision),
                                          max_velocity=max_velocity))
            run_dir = out / name
            subprocess.run([args.capflow, "run", str(scene), "--out", str(run_dir)], check=True,
                           stdout=subprocess.DEVNULL)
            summary = json.loads((run_dir / "summary.json").read_text())
            steps_per_t = summary["derived"]["steps_per_t_star"]
            row = {"diameter": diameter, "wall": wall, "collision": collision,
                   "precision": precision, "max_velocity": max_velocity,
                   "tau": summary["derived"]["tau"],
                   "l2_error": summary["last_period"]["l2_error_mean"],
                   "phase_lag_deg": summary["last_period"]["flow_rate_phase_lag_deg"],
                   "steps_per_t_star": steps_per_t, "step_s": step_s[precision],
                   "seconds_per_t_star": steps_per_t * step_s[precision]}
            results.append(row)
            print(f"{name:32s} error {row['l2_error']:.3e}  "
                  f"{row['seconds_per_t_star']:.4f} s per t*", flush=True)
    (out / "accuracy_cost.json").write_text(json.dumps(results, indent=1))
    lines = ["| D [cells] | wall | collision | precision | Vmax | tau | L2 error "
             "| phase lag [deg] | step [ms] | s per t* (L = 20 a0) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r['diameter']} | {r['wall']} | {r['collision']} | {r['precision']} | "
                     f"{r['max_velocity']:.4g} | {r['tau']:.3f} | {r['l2_error']:.2e} | "
                     f"{r['phase_lag_deg']:.3f} | "
                     f"{1e3 * r['step_s']:.3f} | {r['seconds_per_t_star']:.3f} |")
    (out / "accuracy_cost.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
