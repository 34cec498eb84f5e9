#!/usr/bin/env python3
"""The time step at Re = 10: the paper's pulsatile Fig. 5 case (R/a0 = 2.5, Re = 10,
Ca = 0.05, f* = 0.02, A = 2, Skalak C = 100, bending on), coarsened to L = 10 a0 and
run to t* = 5 from r_c0/R = 0.3, at each resolution (cells per a0) x Vmax x membrane
integrator (rk4, euler). At fixed Re and resolution, Vmax sets the time step (steps per
t* grow as 1/Vmax) and the Mach number, so r_c/R converging as Vmax falls shows the
time-step error of each integrator, and the gap between them what Euler's cheaper node
advance costs in accuracy. Writes time_step_study.md (r_c/R and D12 at t* = 5, steps,
wall time) and time_step_study.png (r_c/R against t*). A run already finished in DIR
with the same scene is read, not run again, so a study stopped part-way resumes.
--amplitude sets the pulsation's A (the paper's 2 by default; 0 is the steady flow,
whose peak velocity is Vmax, not 3 Vmax).
Usage: tools/time_step_study.py --capflow build/cpu/src/capflow --out DIR
       [--cells 4 8] [--vmax 0.05 0.025 0.0125] [--amplitude 2]
"""
import argparse
import csv
import json
import sys
from pathlib import Path

from capsule_accuracy_cost import run

SCENE = """[channel]
shape = "tube"
radius_over_a0 = 2.5
length_over_a0 = 10.0
cells_per_a0 = {cells}
wall = "bouzidi"
[flow]
Re = 10.0
pulsation_frequency = 0.02
pulsation_amplitude = {amplitude}
max_velocity = {vmax}
[capsule]
law = "skalak"
Ca = 0.05
skalak_C = 100.0
bending_modulus = 7.8e-3
initial_radial_position = 0.3
mesh_level = {level}
[numerics]
collision = "trt"
precision = "fp64"
membrane_integrator = "{integrator}"
[run]
t_star_end = 5.0
sample_every = 0.25
progress_every = 1000.0
"""


def mesh_level(cells):
    # Membrane edges of about 1.2 lattice cells at every resolution (level 2 at 4 cells
    # per a0): level 3 at 4 cells per a0 (0.6-cell edges) blows up at t* = 11.5. At 24
    # cells level 5 (0.9-cell edges) is nearer 1.2 than level 4 (1.8).
    return {4: 2, 8: 3, 16: 4, 24: 5, 32: 5}[cells]


def reuse(out, name, text):
    """A finished run of the same scene in DIR (a study resumed): its exit 0 and summary."""
    summary = out / name / "summary.json"
    scene = out / f"{name}.toml"
    if summary.exists() and scene.exists() and scene.read_text() == text:
        return 0, json.loads(summary.read_text())
    return None


def trajectory(path):
    with open(path / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return ([float(r["t_star"]) for r in rows], [float(r["r_c_over_R"]) for r in rows],
            [float(r["D12"]) for r in rows])


def pyplot():
    """matplotlib's pyplot on the Agg backend, or None (with a note) where it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return None
    return plt


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--capflow", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--cells", type=int, nargs="+", default=[4, 8], choices=[4, 8, 16])
    parser.add_argument("--vmax", type=float, nargs="+", default=[0.05, 0.025, 0.0125])
    parser.add_argument("--amplitude", type=float, default=2.0)
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = [f"Pulsation amplitude A = {args.amplitude:g}", "",
             "| cells per a0 | Vmax | integrator | steps | r_c/R at t* = 5 | D12 at t* = 5 "
             "| wall [s] |", "|---|---|---|---|---|---|---|"]
    curves = []
    for cells in args.cells:
        for vmax in args.vmax:
            for integrator in ("rk4", "euler"):
                name = f"c{cells}_v{vmax:g}_{integrator}"
                text = SCENE.format(cells=cells, vmax=vmax, level=mesh_level(cells),
                                    integrator=integrator, amplitude=args.amplitude)
                rc, summary = reuse(out, name, text) or run(args.capflow, out, name, text)
                if summary is None:
                    lines.append(f"| {cells} | {vmax:g} | {integrator} | exit {rc} | - | - | - |")
                    continue
                t, r, d12 = trajectory(out / name)
                curves.append((cells, vmax, integrator, t, r))
                lines.append(f"| {cells} | {vmax:g} | {integrator} | {summary['steps']} | "
                             f"{r[-1]:.4f} | {d12[-1]:.4f} | {summary['wall_time_s']:.0f} |")
                print(lines[-1], flush=True)
    (out / "time_step_study.md").write_text("\n".join(lines) + "\n")
    plt = pyplot()
    if plt is None:
        return 0
    fig, axes = plt.subplots(1, len(args.cells), figsize=(5 * len(args.cells), 4), sharey=True,
                             squeeze=False)
    for ax, cells in zip(axes[0], args.cells):
        for c, vmax, integrator, t, r in curves:
            if c == cells:
                ax.plot(t, r, "-" if integrator == "rk4" else "--",
                        color=f"C{args.vmax.index(vmax)}", label=f"Vmax = {vmax:g}, {integrator}")
        ax.set_title(f"{cells} cells per a0")
        ax.set_xlabel("t*")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("r_c / R")
    fig.tight_layout()
    fig.savefig(out / "time_step_study.png", dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
