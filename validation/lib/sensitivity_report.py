#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/sensitivity (standard library only).

  sensitivity_report.py OUT DURATION WALL_S MACHINE COMMIT  > section.md

Reads, for each run muM_murR: muM_murR-analyze.json and -series.csv
(`grancal analyze` of the run) and muM_murR-window.json (`analyze --from-time`, the same
window; its regime is reported). Each run's angle is the mean of all its samples from its
first avalanche + 0.1 s to its end, with the standard error of 5 batch means: the window
rule of validation/liggghts-drum.
"""
import json
import math
import os
import sys

from runs import angle_at, angle_rows, walls_of, window_stats

out, duration, wall, machine, commit = sys.argv[1:6]
mus, murs = ["0.25", "0.5", "0.75"], ["0.25", "1.0"]
repo = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
BATCHES = 5
SKIP_S = 0.1  # after the first avalanche, as validation/liggghts-drum


def measure(name):
    """One run: its angle window (mean, s.e., samples, start; None without an avalanche or a
    steady part), its first avalanche (None without one) and the JSON of `analyze` that
    describes that window (its regime and wall slip). Without an avalanche (a bed that never
    falls back, e.g. one the drum slips under) the window is the steady part analyze finds,
    with analyze's own standard error."""
    info = json.load(open(os.path.join(out, name + "-analyze.json")))
    t0 = info.get("first_avalanche_s")
    if t0 is None or (isinstance(t0, float) and math.isnan(t0)):
        a, t1 = info["angle_deg"], info.get("steady_from_s")
        return (None if t1 is None else (a["mean"], a["stderr"], a["samples"], t1)), None, info
    stats = window_stats(os.path.join(out, name + "-series.csv"), t0 + SKIP_S, BATCHES)
    described = json.load(open(os.path.join(out, name + "-window.json")))
    return (None if stats is None else (*stats, t0 + SKIP_S)), t0, described


runs = {(m, r): measure(f"mu{m}_mur{r}") for m in mus for r in murs}
bed = open(os.path.join(out, "bed_source")).read().strip()
notes_file = os.path.join(out, "notes")  # written by hand, e.g. when the runs were paused
notes = open(notes_file).read().strip() if os.path.exists(notes_file) else ""
case = open(os.path.join(out, "case_source")).read().strip()

print(f"""## Sensitivity of the sugar drum's angle to friction

`validation/sensitivity --case {os.path.relpath(case, repo)} --bed {os.path.relpath(bed, repo)} --duration {duration}`,
commit {commit}; machine: {machine}; {int(wall) / 60:.1f} min in all. 30 rpm, {duration} s of
rotation per run, six runs from one settled bed, walls: {walls_of(os.path.join(out, "mu0.5_mur1.0"))}; the particle-wall sliding friction follows
the particle-particle one, the walls keep no rolling friction. Angle in degrees: the mean of
every sample from the run's first avalanche + {SKIP_S} s to its end (before it the bed turns as a
solid body and its angle only rises), +- the standard error of {BATCHES} batch means; then the
first avalanche (s after the start, and the angle it fell from) and the regime that
`grancal analyze --from-time` gives the same window.{(" " + notes) if notes else ""}

| sliding friction | mu_r = 0.25 | mu_r = 1.0 | effect of mu_r (deg) |
|---|---|---|---|""")


def peak(name, t):
    return angle_at(angle_rows(os.path.join(out, name + "-series.csv")), t)


def cell(m, r):
    w, t, info = runs[(m, r)]
    if w is None:
        return f"no avalanche and no steady part in {duration} s, {info['regime']}"
    slip = info["features"]["wall_slip"]
    if t is None:
        return (f"**{w[0]:.2f} +- {w[1]:.2f}** ({w[2]} samples, analyze's steady part from {w[3]:.2f} s); "
                f"no avalanche; {info['regime']} (wall slip {slip:.2f})")
    return (f"**{w[0]:.2f} +- {w[1]:.2f}** ({w[2]} samples from {w[3]:.2f} s); first avalanche "
            f"{t:.2f} s at {peak(f'mu{m}_mur{r}', t):.1f}; {info['regime']} (wall slip {slip:.2f})")


def mean(m, r):
    w = runs[(m, r)][0]
    return float("nan") if w is None else w[0]


def se(m, r):
    w = runs[(m, r)][0]
    return float("nan") if w is None else w[1]


for m in mus:
    d = mean(m, "1.0") - mean(m, "0.25")
    print(f"| {m} | {cell(m, '0.25')} | {cell(m, '1.0')} | {d:+.2f} +- {math.hypot(se(m, '1.0'), se(m, '0.25')):.2f} |")
print()


def step(k, r):
    """Slope between mus[k] and mus[k + 1] at rolling friction r, flagged when the bed slips
    at either end (then it is the jump from a bed the drum slides under, not a local slope)."""
    a, b = mus[k], mus[k + 1]
    slope = (mean(b, r) - mean(a, r)) / (float(b) - float(a))
    err = math.hypot(se(a, r), se(b, r)) / (float(b) - float(a))
    slips = "slipping" in (runs[(a, r)][2]["regime"], runs[(b, r)][2]["regime"])
    return f"{slope:+.1f} +- {err:.1f}{' (across the onset of wall slip)' if slips else ''} from {a} to {b}"


for r in murs:
    print(f"- slope d(angle)/d(mu) at mu_r = {r}, deg per unit mu: {step(0, r)}, {step(1, r)}.")
