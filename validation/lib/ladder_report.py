#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/ladder (standard library; plot with gnuplot).

  ladder_report.py OUT WALL_S MACHINE COMMIT SECTION ARGS SPEEDS LADDER CAP_S MIN_AFTER_STEP_S CASE > section.md

OUT holds bed/ (the --settle-only run) and bed.wall_s; OUT/runs holds ladder/ (the speed
ladder's run folder), rpmN/ (the separate run at N rpm), each with its NAME.wall_s and NAME.log.
"""
import json
import math
import os
import subprocess
import sys

from runs import angle_rows

out, wall, machine, commit, section, args, speeds, ladder, cap, mas, case = sys.argv[1:12]
speeds = [float(s) for s in speeds.split()]
ladder = [float(s) for s in ladder.split()]
runs_dir = os.path.join(out, "runs")
repo = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
png = os.path.join(repo, "docs", "validation", f"{section}.png")
SETS = 25  # the thesis's 5 x 5 friction grid


def rpm_name(v):
    return f"{v:g}"


def wall_s(name):
    return float(open(os.path.join(runs_dir, f"{name}.wall_s")).read())


def load(name):
    return json.load(open(os.path.join(runs_dir, name, "summary.json")))


def angle(m):
    a = m.get("angle_deg")
    return (a["mean"], a["stderr"]) if isinstance(a, dict) else (math.nan, math.nan)


def how_ended(m, end, start):
    return "early stop" if m["early_stopped"] else f"cap ({end - start:.2f} s)"


lad = load("ladder")
stages = lad["stages"]
sep = {s: load(f"rpm{rpm_name(s)}") for s in speeds}
bed_wall = float(open(os.path.join(out, "bed.wall_s")).read())
bed = json.load(open(os.path.join(out, "bed", "summary.json")))

print(f"""## Speed ladder against separate runs (sugar drum)

`{("validation/ladder " + args).strip()}`, commit {commit}; machine: {machine}; {int(wall) / 60:.1f} min in all.
`{case}` ({lad['particles']:,} spheres{"; the main job's case: 48 mm x 25 mm drum, mu 0.5, mu_r 1.0, analytic walls" if case.endswith("sugar-drum.toml") else ""}), one bed filled and settled once (`--settle-only`, 1 thread,
{bed_wall:.0f} s, fill {bed['fill_fraction']:.3f}, solid fraction {bed['solid_fraction']:.3f}). From it, side by side on
one thread each: one run per speed from rest, and one speed ladder {' -> '.join(rpm_name(v) for v in ladder)} rpm
(`rotation.step_up_rpm`; no ramp between the stages). Every run and stage ends at the case's
early stop (headline angle steady, standard error <= 0.5 deg, not before 1 s of rotation
and, from rest, not before the bed's first avalanche; a ladder stage after a step not before
`early_stop.min_after_step_s = {mas}` s) or after
{cap} s. Angles: each run's or stage's own headline (docs/MEASUREMENT.md: the steady part
of its series) +- its standard error; "combined" is sqrt(se_1^2 + se_2^2).
""")
print("| rpm | separate run: angle (deg) | its window (s) | ended | ladder stage: angle (deg) | its window (s, stage clock) "
      "| ended | ladder - separate (deg) | in combined s.e. |")
print("|---|---|---|---|---|---|---|---|---|")
agree1 = agree2 = 0
for s in speeds:
    m = sep[s]
    st = next(x for x in stages if abs(x["rpm"] - s) < 1e-9)
    (a1, e1), (a2, e2) = angle(m), angle(st)
    d = a2 - a1
    z = abs(d) / math.hypot(e1, e2) if e1 > 0 or e2 > 0 else math.nan
    agree1 += z <= 1.0
    agree2 += z <= 2.0
    w1, w2 = m["window"], st["window"]
    print(f"| {rpm_name(s)} | {a1:.2f} +- {e1:.2f} | {w1['from_s']:.2f}-{w1['to_s']:.2f} ({w1['rule']}) "
          f"| {how_ended(m, m['simulated_s'], 0.0)} | {a2:.2f} +- {e2:.2f} "
          f"| {w2['from_s'] - st['start_s']:.2f}-{w2['to_s'] - st['start_s']:.2f} ({w2['rule']}) "
          f"| {how_ended(st, st['end_s'], st['start_s'])} | {d:+.2f} | {z:.2f} |")
n = len(speeds)
print(f"\n{agree1} of {n} speeds agree within one combined standard error, {agree2} of {n} within two.")
if ladder[0] in sep and angle(sep[ladder[0]]) == angle(stages[0]):
    print(f"At {rpm_name(ladder[0])} rpm the ladder's first stage and the separate run are one simulation (same bed, same "
          "thread count, both from rest): the same angle to the last bit, a check of the bookkeeping; the ladder "
          "is tested by the speeds after it.")
print()

print("The ladder's stages:\n")
print("| stage | rpm | from (s) | to (s) | length (s) | ended | angle (deg) | regime |")
print("|---|---|---|---|---|---|---|---|")
for st in stages:
    a, e = angle(st)
    print(f"| {st['stage']} | {rpm_name(st['rpm'])} | {st['start_s']:.2f} | {st['end_s']:.2f} | {st['end_s'] - st['start_s']:.2f} "
          f"| {how_ended(st, st['end_s'], st['start_s'])} | {a:.2f} +- {e:.2f} | {st.get('regime') or '-'} |")

# ---- the campaign's cost from these wall times (one thread per job, two jobs side by side)
lad_wall = wall_s("ladder")
sep_wall = {s: wall_s(f"rpm{rpm_name(s)}") for s in speeds}
print(f"""
**Cost of the thesis's campaign** ({SETS} parameter sets x {len(ladder)} speeds = {SETS * len(ladder)} runs, two jobs of
one thread side by side on this 2-core machine), from the wall times above, each measured
beside the other job: fill {bed_wall:.0f} s per job;
the ladder {lad_wall / 60:.1f} min ({lad['simulated_s']:.2f} s simulated, {lad['particle_steps_per_s'] / 1e6:.1f} M particle-steps/s);
separate runs {', '.join(f'{rpm_name(s)} rpm {sep_wall[s] / 60:.1f} min ({sep[s]["simulated_s"]:.2f} s)' for s in speeds)}.
""")
per_set_ladder = bed_wall + lad_wall
line = f"- with the ladder: {SETS} x ({bed_wall:.0f} s + {lad_wall:.0f} s) / 2 = **{SETS * per_set_ladder / 2 / 3600:.1f} h**"
print(line)
if speeds:
    # the separate runs at the ladder's other speeds, interpolated linearly in rpm between measured ones
    xs = sorted(speeds)

    def sep_at(v):
        if v in sep_wall:
            return sep_wall[v], False
        lo = max([x for x in xs if x < v], default=xs[0])
        hi = min([x for x in xs if x > v], default=xs[-1])
        if lo == hi:
            return sep_wall[lo], True
        return sep_wall[lo] + (sep_wall[hi] - sep_wall[lo]) * (v - lo) / (hi - lo), True

    per_set = sum(bed_wall + sep_at(v)[0] for v in ladder)
    guessed = [rpm_name(v) for v in ladder if sep_at(v)[1]]
    note = f" ({', '.join(guessed)} rpm interpolated between the measured speeds)" if guessed else ""
    print(f"- without it, each speed its own run with the early stop: {SETS} x {per_set:.0f} s / 2 = "
          f"**{SETS * per_set / 2 / 3600:.1f} h**{note}")
print()


def plot():
    """Angle against time since each stage's (or run's) start, per compared speed, and the whole ladder."""
    series = angle_rows(os.path.join(runs_dir, "ladder", "angle.csv"))
    data = os.path.join(out, "plot")
    os.makedirs(data, exist_ok=True)
    files = []
    for s in speeds:
        st = next(x for x in stages if abs(x["rpm"] - s) < 1e-9)
        lf = os.path.join(data, f"ladder_{rpm_name(s)}.dat")
        with open(lf, "w") as f:
            for t, a in series:
                if st["start_s"] - 1e-9 <= t <= st["end_s"] + 1e-9 and not math.isnan(a):
                    f.write(f"{t - st['start_s']} {a}\n")
        sf = os.path.join(data, f"separate_{rpm_name(s)}.dat")
        with open(sf, "w") as f:
            for t, a in angle_rows(os.path.join(runs_dir, f"rpm{rpm_name(s)}", "angle.csv")):
                if not math.isnan(a):
                    f.write(f"{t} {a}\n")
        files.append((s, lf, sf))
    whole = os.path.join(data, "ladder.dat")
    with open(whole, "w") as f:
        for t, a in series:
            if not math.isnan(a):
                f.write(f"{t} {a}\n")
    lines = ['set terminal pngcairo size 1100,420 font ",10"', f'set output "{png}"', "set multiplot layout 1,2",
             "set key bottom right font ',8'", "set ylabel 'line-fit angle (deg)'",
             "set xlabel 'time since the run or stage start (s)'", "set title 'separate runs (dashed) and ladder stages'"]
    parts = []
    for k, (s, lf, sf) in enumerate(files):
        parts.append(f'"{lf}" using 1:2 with lines lc {k + 1} lw 1.5 title "ladder, {rpm_name(s)} rpm"')
        parts.append(f'"{sf}" using 1:2 with lines lc {k + 1} dt 2 title "separate, {rpm_name(s)} rpm"')
    lines.append("plot " + ", ".join(parts))
    lines += ["set xlabel 'time (s)'", "set title 'the ladder: stages start at the grey lines'"]
    for st in stages[1:]:
        lines.append(f"set arrow from {st['start_s']}, graph 0 to {st['start_s']}, graph 1 nohead lc rgb 'gray'")
    lines.append(f'plot "{whole}" using 1:2 with lines lc rgb "black" title "ladder"')
    lines.append("unset multiplot")
    subprocess.run(["gnuplot"], input="\n".join(lines) + "\n", text=True, check=True)


plot()
print(f"![the ladder against separate runs](validation/{section}.png)")
