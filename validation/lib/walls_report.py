#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/walls (standard library; plot with gnuplot).

  walls_report.py OUT ROT WALL_S MACHINE COMMIT SECTION ARGS POINTS WALLS LPOINT > section.md

OUT/runs holds, per friction point muM_murR and wall W (analytic or a segment count; and
liggghts72 for LIGGGHTS at LPOINT): the run folder, W-analyze.json and W-series.csv (`grancal
analyze` of the whole run), W-window.json (`analyze --from-time` of the point's window, for
the regime), W.wall_s and W.log; muM_murR.window_from_s is the point's window start.
"""
import csv
import json
import math
import os
import subprocess
import sys

from runs import fmt, window_stats

out, rot, wall, machine, commit, section, args, points, walls, lpoint = sys.argv[1:11]
rot = float(rot)
points = ["mu{}_mur{}".format(*p.split(":")) for p in points.split()]
walls = walls.split()
runs_dir = os.path.join(out, "runs")
repo = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
png = os.path.join(repo, "docs", "validation", f"{section}.png")
BATCHES = 5


def column_mean(series_csv, key, start):
    """Mean of one column of an analyze --series CSV over the samples from `start` (s) on."""
    v = [float(r[key]) for r in csv.DictReader(open(series_csv)) if float(r["time_s"]) >= start - 1e-9]
    v = [x for x in v if not math.isnan(x)]
    return sum(v) / len(v) if v else float("nan")


def row(point, w):
    """The table row of wall w at a point, or None when that run is not there."""
    base = os.path.join(runs_dir, f"{point}_{w}")
    if not os.path.exists(base + "-analyze.json"):
        return None
    start = float(open(os.path.join(runs_dir, f"{point}.window_from_s")).read())
    series = base + "-series.csv"
    whole = json.load(open(base + "-analyze.json"))
    window = json.load(open(base + "-window.json"))
    stats = window_stats(series, start, BATCHES)
    liggghts = w.startswith("liggghts")
    if liggghts:
        label, kink = "**LIGGGHTS 3.8**, 72-segment meshes", 5.0
        wall_s = float(open(os.path.join(base, "wall_s")).read())
        cores = f"{open(os.path.join(base, 'ranks')).read().strip()} rank(s)"
        warned = "-"
    else:
        summary = json.load(open(os.path.join(base, "summary.json")))
        kink = summary.get("wall_facet_deg")
        label = "analytic cylinder" if w == "analytic" else f"mesh, {w} segments"
        wall_s = float(open(base + ".wall_s").read())
        cores = f"{summary['threads']} thread(s)"
        warned = "yes" if "the bed slides on the faceted mesh wall" in open(base + ".log").read() else "no"
    angle = f"{stats[0]:.2f} +- {stats[1]:.2f}" if stats else "n/a (too few samples)"
    avalanche = whole.get("first_avalanche_s")
    return (f"| {label} | {fmt(kink, 1) if kink else '0 (smooth)'} | {angle} | {fmt(column_mean(series, 'wall_slip', start))} "
            f"| {fmt(1000 * column_mean(series, 'mean_speed_m_s', start), 1)} | {window['regime']} | {fmt(avalanche)} "
            f"| {warned} | {wall_s / 60:.1f} on {cores} |"), (label, series)


def plot(curves):
    """Angle and wall slip against time, one panel pair per point."""
    rows = len(curves)
    lines = [f'set terminal pngcairo size 1100,{380 * rows} font ",10"', f'set output "{png}"',
             f"set multiplot layout {rows},2", "set datafile separator ','", "set key bottom right font ',8'",
             "set xlabel 'time (s)'"]
    for point, series in curves:
        for col, ylabel in (("angle_deg", "angle (deg)"), ("wall_slip", "wall slip")):
            lines.append(f"set ylabel '{ylabel}'; set title '{point.replace('_', ' ')}'")
            parts = [f'"{s}" using "time_s":"{col}" with lines title "{label.replace("**", "")}"' for label, s in series]
            lines.append("plot " + ", ".join(parts))
    lines.append("unset multiplot")
    subprocess.run(["gnuplot"], input="\n".join(lines) + "\n", text=True, check=True)


window_rule = ("from 0.1 s after the latest first avalanche of its runs to the end (the liggghts-drum rule)"
               if "--window-from" not in args else "from the --window-from time to the end")
fill = open(os.path.join(out, "fill_source")).read().strip()
fill = os.path.relpath(fill, repo) if fill.startswith(repo + os.sep) else fill
first = os.path.join(runs_dir, f"{points[0]}_{walls[0]}", "summary.json")
particles = json.load(open(first))["particles"] if os.path.exists(first) else "?"
print(f"""## Drum walls at the slip onset: analytic cylinder against mesh drums

`validation/walls {args}`, commit {commit}; machine: {machine}; {int(wall) / 60:.1f} min in all.
The thesis's sugar drum (`validation/cases/sugar-drum-liggghts.toml`, {particles:,} spheres of 0.53 mm,
48 mm x 25 mm, static front plate, 30 rpm), one settled bed for every run (LIGGGHTS's fill,
`{fill}`), {rot:g} s of rotation per run, one run at a time. Walls: the
analytic cylinder and end discs (`sugar-drum-liggghts-analytic.toml`), or make_meshes.py's
Drum.stl (side and back disc, turning) and Glass.stl (front plate, static) with N segments
around, the files LIGGGHTS reads. mu is the sliding friction of particles and walls, mu_r the
rolling friction between particles (none at the walls). Per point one window, {window_rule}: the angle is the
mean of its samples (every 0.01 s) +- the standard error of {BATCHES} batch means, the wall slip
(0 carried by the wall, 1 at rest) and the mean particle speed are window means, the regime is
`grancal analyze --from-time`'s. "facet warning": whether the run warned that the facets grip
the bed. Wall time: each run alone, on a machine shared with other work.
""")
curves = []
for point in points:
    start = float(open(os.path.join(runs_dir, f"{point}.window_from_s")).read())
    mu, mur = point[2:].split("_mur")
    print(f"**mu {mu}, mu_r {mur}** (window from {start:.2f} s):\n")
    print("| walls | facet kink (deg) | angle (deg) | wall slip | mean speed (mm/s) | regime | first avalanche (s) "
          "| facet warning | wall time (min) |")
    print("|---|---|---|---|---|---|---|---|---|")
    series = []
    for w in walls + (["liggghts72"] if lpoint != "none" and point == "mu{}_mur{}".format(*lpoint.split(":")) else []):
        r = row(point, w)
        if r:
            print(r[0])
            series.append(r[1])
    print()
    curves.append((point, series))
plot(curves)
print(f"![angle and wall slip against time](validation/{section}.png)")
