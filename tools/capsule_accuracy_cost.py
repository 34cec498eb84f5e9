#!/usr/bin/env python3
"""What the capsule's numerical choices cost: mesh level, delta kernel and membrane
integrator, one at a time from the baseline (level 3, peskin4, rk4), against

- D in the shear plane of the neo-Hookean capsule in simple shear (Ca = 0.15, i.e.
  Ca_E = 0.05 of Doddi & Bagchi 2008, D = 0.277), and
- C1 of the focusing fit in the coarsened Fig. 2 tube case (Re = 0.2, Ca = 1.2),

with the wall time of each run (`capflow run`, summary.json). Standard library only.
Usage: tools/capsule_accuracy_cost.py --capflow build/cuda/src/capflow --out DIR
"""
import argparse
import csv
import json
import subprocess
import sys
from pathlib import Path

SHEAR = """[channel]
shape = "plates"
radius_over_a0 = 4.0
width_over_a0 = 6.0
length_over_a0 = 6.0
cells_per_a0 = 5
wall = "bounce-back"
[flow]
drive = "shear"
Re = 0.05
max_velocity = 0.02
[capsule]
law = "neo-hookean"
Ca = 0.15
mesh_level = {level}
[numerics]
delta = "{delta}"
membrane_integrator = "{integrator}"
[run]
t_star_end = 8.0
sample_every = 0.5
progress_every = 1000.0
"""

TUBE = """[channel]
shape = "tube"
radius_over_a0 = 2.5
length_over_a0 = 4.0
cells_per_a0 = 8
wall = "bouzidi"
[flow]
Re = 0.2
tau = 10.0
[capsule]
law = "skalak"
Ca = 1.2
bending_modulus = 7.8e-3
initial_radial_position = 0.55
mesh_level = {level}
[numerics]
delta = "{delta}"
membrane_integrator = "{integrator}"
[run]
t_star_end = 1.5
sample_every = 0.1
progress_every = 1000.0
"""

VARIANTS = [("baseline", 3, "peskin4", "rk4"), ("mesh level 2", 2, "peskin4", "rk4"),
            ("mesh level 4", 4, "peskin4", "rk4"), ("roma3 kernel", 3, "roma3", "rk4"),
            ("linear2 kernel", 3, "linear2", "rk4"), ("euler integrator", 3, "peskin4", "euler")]


def run(capflow, out, name, text):
    scene = out / f"{name}.toml"
    scene.write_text(text)
    result = subprocess.run([capflow, "run", str(scene), "--out", str(out / name)],
                            stdout=subprocess.DEVNULL)
    summary = json.loads((out / name / "summary.json").read_text()) if result.returncode == 0 \
        else None
    return result.returncode, summary


def last_shear_d(path):
    with open(path / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["D_shear_plane"])


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--capflow", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = ["| variant | shear D (ref. 0.277) | shear wall [s] | tube C1 | tube fit residual "
             "| tube wall [s] |", "|---|---|---|---|---|---|"]
    for label, level, delta, integrator in VARIANTS:
        key = label.replace(" ", "_")
        rc_s, s = run(args.capflow, out, "shear_" + key,
                      SHEAR.format(level=level, delta=delta, integrator=integrator))
        rc_t, t = run(args.capflow, out, "tube_" + key,
                      TUBE.format(level=level, delta=delta, integrator=integrator))
        shear = (f"{last_shear_d(out / ('shear_' + key)):.4f} | {s['wall_time_s']:.1f}"
                 if s else f"exit {rc_s} | -")
        tube = (f"{t['capsule']['fit_c1']:.4f} | {t['capsule']['fit_rms_log_residual']:.4f} | "
                f"{t['wall_time_s']:.1f}" if t else f"exit {rc_t} | - | -")
        lines.append(f"| {label} | {shear} | {tube} |")
        print(lines[-1], flush=True)
    (out / "capsule_accuracy_cost.md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
