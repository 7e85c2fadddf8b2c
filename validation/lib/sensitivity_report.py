#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/sensitivity (standard library only).

  sensitivity_report.py OUT DURATION WALL_S MACHINE COMMIT  > section.md
"""
import json
import os
import sys

out, duration, wall, machine, commit = sys.argv[1:6]
mus, murs = ["0.25", "0.5", "0.75"], ["0.25", "1.0"]
runs = {(m, r): json.load(open(os.path.join(out, f"mu{m}_mur{r}", "summary.json"))) for m in mus for r in murs}
bed = open(os.path.join(out, "bed_source")).read().strip()

print(f"""## Sensitivity of the sugar drum's angle to friction

`validation/sensitivity --duration {duration}`, commit {commit}; machine: {machine}; {int(wall) / 60:.1f} min in
all. `examples/sugar-drum.toml` at 30 rpm, {duration} s of rotation per run, six runs from one
settled bed (`{os.path.relpath(bed, os.path.join(os.path.dirname(__file__), "..", ".."))}`); the
particle-wall sliding friction follows the particle-particle one. Angle in degrees, mean +-
standard error over the steady part (all samples when the run did not become steady), and
the regime:

| sliding friction | mu_r = 0.25 | mu_r = 1.0 | effect of mu_r |
|---|---|---|---|""")


def cell(s):
    a = s["angle_deg"]
    return f"{a['mean']:.2f} +- {a['stderr']:.2f}{'' if s['steady'] else ' (not steady)'}, {s['regime']}"


for m in mus:
    lo, hi = runs[(m, "0.25")], runs[(m, "1.0")]
    print(f"| {m} | {cell(lo)} | {cell(hi)} | {hi['angle_deg']['mean'] - lo['angle_deg']['mean']:+.2f} |")
for r in murs:
    a = [runs[(m, r)]["angle_deg"]["mean"] for m in mus]
    print(f"\nSlope d(angle)/d(mu) at mu_r = {r}: {(a[1] - a[0]) / 0.25:+.1f} deg per unit mu from 0.25 to 0.5, "
          f"{(a[2] - a[1]) / 0.25:+.1f} from 0.5 to 0.75.")
