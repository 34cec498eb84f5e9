#!/usr/bin/env python3
"""The capsule's equilibrium radial position <r_c>/R (the paper's Figs. 5, 9 and 10) against
the numerical parameters: a base scene (by default the paper's Fig. 5 case, Re = 10,
Ca = 0.05, A = 2) run at each resolution (cells per a0, with the mesh level that keeps
membrane edges near 1.2 cells) x Vmax (the Mach number; steps per t* grow as 1/Vmax) x
pulsation amplitude, each to --t-end. <r_c>/R is the mean of r_c/R over the last
--window t* (two periods of the paper's f* = 0.02 by default, the paper's statistics
window), with its range. The paper gives <r_c>/R ~ 0.2 for its Fig. 5 case; at Re = 10
<r_c>/R rises steeply with Re (its Fig. 9: no off-centre focusing at Re <= 6), so a small
error of the lift moves it far. Writes equilibrium_study.md and, where matplotlib is,
equilibrium_study.png (r_c/R against t*). A finished run of the same scene in DIR is
read, not run again.
--set SECTION.KEY=VALUE (repeatable) changes every run's scene after the study's own
settings (e.g. numerics.delta='"roma3"', flow.Re=15, capsule.mesh_level=4 in place of
the level the resolution picks); the keys the options set (cells_per_a0, max_velocity,
pulsation_amplitude, t_star_end, precision) are refused. --tag names such a variant in
the run directories, so that variants share one DIR.
Usage: tools/equilibrium_study.py --capflow build/cpu/src/capflow --out DIR
       [--scene inputs/paper/fig5_ca0.05_A2.toml] [--cells 16] [--vmax 0.05 0.025]
       [--amplitude 2] [--t-end 150] [--window 100] [--precision fp32]
       [--set SECTION.KEY=VALUE ...] [--tag NAME]
"""
import argparse
import re
import sys
from pathlib import Path

from capsule_accuracy_cost import run
from time_step_study import mesh_level, pyplot, reuse, trajectory


def override(text, key, value):
    """The scene text with `key = ...` set to value (the key must be in the scene)."""
    pattern = re.compile(rf"^{key} = .*$", re.MULTILINE)
    if not pattern.search(text):
        raise SystemExit(f"scene has no key '{key}'")
    return pattern.sub(f"{key} = {value}", text, count=1)


# Scene keys that the study's options set per run; --set may not change them.
OPTION_KEYS = ("cells_per_a0", "max_velocity", "pulsation_amplitude", "t_star_end", "precision")


def set_key(text, assignment):
    """The scene text with SECTION.KEY=VALUE applied: the key's line replaced where the
    section has it, else added under the section's header (added with the section where
    the scene has none)."""
    target, _, value = assignment.partition("=")
    section, _, key = target.partition(".")
    if not key or not value:
        raise SystemExit(f"--set wants SECTION.KEY=VALUE, got '{assignment}'")
    header = f"[{section}]"
    lines = text.splitlines()
    if header not in lines:
        return text.rstrip("\n") + f"\n\n{header}\n{key} = {value}\n"
    start = lines.index(header) + 1
    end = next((i for i in range(start, len(lines)) if lines[i].startswith("[")), len(lines))
    for i in range(start, end):
        if re.match(rf"^{key}\s*=", lines[i]):
            lines[i] = f"{key} = {value}"
            return "\n".join(lines) + "\n"
    lines.insert(start, f"{key} = {value}")
    return "\n".join(lines) + "\n"


def window_statistics(t, r, d12, window):
    """Mean, min and max of r_c/R and the mean D12 over the last `window` t*."""
    begin = t[-1] - window
    picked = [(ri, di) for ti, ri, di in zip(t, r, d12) if ti >= begin]
    rs = [p[0] for p in picked]
    return (sum(rs) / len(rs), min(rs), max(rs), sum(p[1] for p in picked) / len(picked),
            begin)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--capflow", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--scene", default="inputs/paper/fig5_ca0.05_A2.toml")
    parser.add_argument("--cells", type=int, nargs="+", default=[16], choices=[4, 8, 16, 24, 32])
    parser.add_argument("--vmax", type=float, nargs="+", default=[0.05, 0.025])
    parser.add_argument("--amplitude", type=float, nargs="+", default=[2.0])
    parser.add_argument("--t-end", type=float, default=150.0)
    parser.add_argument("--window", type=float, default=100.0)
    parser.add_argument("--precision", default="fp32", choices=["fp32", "fp64"])
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    parser.add_argument("--tag", default="")
    args = parser.parse_args()
    if args.window >= args.t_end:
        raise SystemExit("--window must be shorter than --t-end")
    for assignment in args.set:
        key = assignment.partition("=")[0].partition(".")[2]
        if key in OPTION_KEYS:
            raise SystemExit(f"--set {assignment}: '{key}' is set by an option of this study "
                             f"(--cells, --vmax, --amplitude, --t-end, --precision)")
    base = Path(args.scene).read_text()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    changes = f" with {', '.join(args.set)}" if args.set else ""
    lines = [f"Base scene {args.scene}{changes}, {args.precision}; <r_c>/R over the last "
             f"{args.window:g} t* of {args.t_end:g}", "",
             "| cells per a0 | Vmax | A | steps | <r_c>/R | min - max | <D12> | wall [s] |",
             "|---|---|---|---|---|---|---|---|"]
    curves = []
    for cells in args.cells:
        for vmax in args.vmax:
            for amplitude in args.amplitude:
                name = f"c{cells}_v{vmax:g}_A{amplitude:g}" + (f"_{args.tag}" if args.tag
                                                                   else "")
                text = base
                for key, value in (("cells_per_a0", cells), ("mesh_level", mesh_level(cells)),
                                   ("max_velocity", vmax), ("pulsation_amplitude", amplitude),
                                   ("t_star_end", args.t_end),
                                   ("profile_every", args.t_end / 2),
                                   ("precision", f'"{args.precision}"')):
                    text = override(text, key, value)
                for assignment in args.set:
                    text = set_key(text, assignment)
                rc, summary = reuse(out, name, text) or run(args.capflow, out, name, text)
                if summary is None:
                    lines.append(f"| {cells} | {vmax:g} | {amplitude:g} | exit {rc} "
                                 "| - | - | - | - |")
                    continue
                t, r, d12 = trajectory(out / name)
                mean, low, high, d12_mean, _ = window_statistics(t, r, d12, args.window)
                curves.append((cells, vmax, amplitude, t, r))
                lines.append(f"| {cells} | {vmax:g} | {amplitude:g} | {summary['steps']} | "
                             f"{mean:.4f} | {low:.4f} - {high:.4f} | {d12_mean:.4f} | "
                             f"{summary['wall_time_s']:.0f} |")
                print(lines[-1], flush=True)
    (out / "equilibrium_study.md").write_text("\n".join(lines) + "\n")
    plt = pyplot()
    if plt is None:
        return 0
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, (cells, vmax, amplitude, t, r) in enumerate(curves):
        ax.plot(t, r, color=f"C{i}",
                label=f"{cells} cells per a0, Vmax = {vmax:g}, A = {amplitude:g}")
    ax.axhline(0.2, color="k", linestyle=":", label="paper, Fig. 5 (Ca = 0.05, A = 2): ~0.2")
    ax.set_xlabel("t*")
    ax.set_ylabel("r_c / R")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "equilibrium_study.png", dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
