#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/liggghts-beads (standard library only).

  beads_report.py OUT ROTATION_S MACHINE RPM...  > section.md

Reads, for each speed, OUT/rpmN/{liggghts,grancal}-{analyze,window}.json and -series.csv
(`grancal analyze` of both runs), the LIGGGHTS thermo log (torque on the turning mesh) and
grancal's series.csv (drive torque), and plots both angle series with gnuplot.
"""
import csv
import json
import math
import os
import subprocess
import sys

from runs import angle_at, angle_rows, fmt, loop_rate, mean_after, read_thermo, window_stats

out, rot, machine = sys.argv[1], float(sys.argv[2]), sys.argv[3]
speeds = sys.argv[4:]
docs = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "validation")
lig_dir = os.path.join(out, "liggghts")
EXPERIMENT = {"20": 35, "40": 42, "60": 49}  # Xu et al. (2010) via DATA.md
THESIS = {"20": 36, "40": 42, "60": 50}       # the thesis's LIGGGHTS runs, read from images
REGIME = {"20": "rolling", "40": "cascading", "60": "cataracting", "80": "cataracting to centrifuging"}
BATCHES = 5


def measure(rpm):
    d = os.path.join(out, f"rpm{rpm}")
    load = lambda name: json.load(open(os.path.join(d, name)))
    start = float(open(os.path.join(d, "window_from_s")).read())
    r = {"start": start, "dir": d}
    for code in ("liggghts", "grancal"):
        series = os.path.join(d, f"{code}-series.csv")
        whole, window = load(f"{code}-analyze.json"), load(f"{code}-window.json")
        t0 = whole["first_avalanche_s"]
        r[code] = {
            "stats": window_stats(series, start, BATCHES),
            "whole": whole, "window": window,
            "peak": None if t0 is None else angle_at(angle_rows(series), t0),
        }
    # torque about +y through the origin: LIGGGHTS -(f_cad[5] + f_cad2[5]) (the bed on both
    # turning meshes), grancal drive_torque_N_m (drive_torque_nm before schema 2) (what the drive supplies to all turning walls)
    head, rows = read_thermo(os.path.join(d, "log.rotate"))[-1]
    col = lambda name: head.index("f_" + name) if "f_" + name in head else head.index(name)
    c1, c2 = col("cad[5]"), col("cad2[5]")
    r["liggghts"]["torque"] = mean_after([(row[0] * 1e-6, -(row[c1] + row[c2])) for row in rows], start)
    gc_rows = csv.DictReader(open(os.path.join(d, "grancal", "series.csv")))
    r["grancal"]["torque"] = mean_after([(float(x["time_s"]), float(x.get("drive_torque_N_m", x.get("drive_torque_nm")))) for x in gc_rows], start)
    r["liggghts"]["rate"] = loop_rate(os.path.join(d, "log.rotate"))
    r["liggghts"]["wall_s"] = float(open(os.path.join(d, "liggghts_wall_s")).read())
    s = json.load(open(os.path.join(d, "grancal", "summary.json")))
    r["grancal"]["rate"], r["grancal"]["wall_s"] = s["particle_steps_per_s"], s["wall_s"]
    return r


runs = {rpm: measure(rpm) for rpm in speeds}

# plot: both angle series of every speed
plot = [f'set terminal pngcairo size 900,{300 * len(speeds) + 60} font ",10"', 'set datafile separator ","',
        f'set output "{docs}/liggghts-beads-angle.png"', f"set multiplot layout {len(speeds)},1",
        'set ylabel "angle (deg)"', "set grid", "set key bottom right"]
for k, rpm in enumerate(speeds):
    r = runs[rpm]
    if k == len(speeds) - 1:
        plot.append('set xlabel "time since the drum started (s)"')
    plot += ["unset arrow", f"set arrow from {r['start']},graph 0 to {r['start']},graph 1 nohead dashtype 2",
             f'set title "{rpm} rpm"',
             f'plot "{r["dir"]}/liggghts-series.csv" skip 1 using 1:2 with linespoints pt 7 ps 0.3 title "LIGGGHTS 3.8", '
             f'"{r["dir"]}/grancal-series.csv" skip 1 using 1:2 with linespoints pt 5 ps 0.3 title "grancal"']
plot.append("unset multiplot")
subprocess.run(["gnuplot"], input="\n".join(plot) + "\n", text=True, check=True)

fill_s = float(open(os.path.join(lig_dir, "fill_wall_s")).read())
notes_file = os.path.join(lig_dir, "notes")
notes = open(notes_file).read().strip() if os.path.exists(notes_file) else ""
commits = sorted({open(os.path.join(runs[rpm]["dir"], "commit")).read().strip() for rpm in speeds})
print(f"""## LIGGGHTS 3.8 side by side on the glass-bead drum of Xu et al.

`validation/liggghts-beads --speeds "{' '.join(speeds)}" --rotation-s {rot:g}`; fill at commit
{open(os.path.join(lig_dir, "commit")).read().strip()}, runs at commit {', '.join(commits)}; machine: {machine}.

Why: grancal's glass-bead angles miss the experiment (sections xu2010 and "Glass beads: the
end walls decide"). This asks the reference code the same question with the same physics,
in the most dynamic flow of the validation: beads thrown across a cataracting drum. Case: `validation/liggghts/in.glass_beads`
and its mirror `validation/cases/glass-beads-liggghts.toml`: 1,200 glass beads of 10.14 mm in the
0.241 m x 0.064 m drum, faceted STL walls from `grancal mesh drum` (72 segments; side, back
disc and front plate all turn: a closed drum, as the thesis's), Hertz-Mindlin with history, mu 0.57 (beads and walls),
e 0.67, EPSD2 rolling friction 0.05 between beads and none at the walls, dt 1e-6 s. LIGGGHTS
fills and settles the bed (insert/pack, 0.6 s at rest, {fill_s / 60:.1f} min); **both codes
rotate that same bed** (grancal `--from-bed post/dump.settled`), {rot:g} s per speed, LIGGGHTS on
1 MPI rank and grancal on 1 thread at the same time, snapshots every 0.01 s, both measured by
the same `grancal analyze`. Averages: every sample from the later of the two steady starts
that `analyze` finds, +- the standard error of {BATCHES} batch means (the first avalanche
collapses the whole bed here, and the angle takes another ~0.4 s to rise to its steady level;
see the plot). Drum torque: LIGGGHTS -(f_cad[5] + f_cad2[5]), both turning meshes.{(" " + notes) if notes else ""}
""")
for rpm in speeds:
    r = runs[rpm]
    L, G = r["liggghts"], r["grancal"]
    ls, gs = L["stats"], G["stats"]
    diff = gs[0] - ls[0]
    uc = math.hypot(ls[1], gs[1])
    row = lambda name, a, b, c="": print(f"| {name} | {a} | {b} | {c} |")
    print(f"**{rpm} rpm** (Froude {fmt(G['whole']['froude'], 3)}; experiment {EXPERIMENT.get(rpm, '-')} deg, "
          f"{REGIME.get(rpm, '?')}; the thesis's LIGGGHTS {THESIS.get(rpm, '-')} deg):\n")
    print("| | LIGGGHTS 3.8 | grancal | |\n|---|---|---|---|")
    row(f"angle from {r['start']:.2f} s (deg)", f"**{ls[0]:.2f} +- {ls[1]:.2f}** ({ls[2]} samples)",
        f"**{gs[0]:.2f} +- {gs[1]:.2f}** ({gs[2]} samples)",
        f"grancal - LIGGGHTS {diff:+.2f} = {abs(diff) / uc:.1f} combined s.e." if uc > 0 else "")
    row("upper / lower angle (deg), analyze's steady part of the window", f"{fmt(L['window']['angle_deg']['upper'])} / {fmt(L['window']['angle_deg']['lower'])}",
        f"{fmt(G['window']['angle_deg']['upper'])} / {fmt(G['window']['angle_deg']['lower'])}")
    row("first avalanche (s), angle before it (deg)", f"{fmt(L['whole']['first_avalanche_s'])}, {fmt(L['peak'], 1)}",
        f"{fmt(G['whole']['first_avalanche_s'])}, {fmt(G['peak'], 1)}")
    row("mean particle speed (m/s), same window", fmt(L["window"]["mean_particle_speed_m_s"], 4),
        fmt(G["window"]["mean_particle_speed_m_s"], 4))
    row("wall slip, same window", fmt(L["window"]["features"]["wall_slip"], 3), fmt(G["window"]["features"]["wall_slip"], 3))
    row("regime, same window", L["window"]["regime"], G["window"]["regime"])
    row("drum torque about the axis (N m), same window", fmt(L["torque"], 4), fmt(G["torque"], 4))
    row("wall time of the rotation, side by side on a shared machine (min)", f"{L['wall_s'] / 60:.1f}", f"{G['wall_s'] / 60:.1f}")
    print()
speed_dir = os.path.join(out, "speed")
speed_rpm = open(os.path.join(speed_dir, "rpm")).read().strip()
lig_rate = loop_rate(os.path.join(speed_dir, "liggghts.log"))
gc_rate = json.load(open(os.path.join(speed_dir, "grancal", "summary.json")))["particle_steps_per_s"]
print(f"**Speed**, 0.05 s of rotation at {speed_rpm} rpm from the settled bed, each code alone on 1 core: "
      f"LIGGGHTS {lig_rate / 1e6:.2f} M, grancal {gc_rate / 1e6:.2f} M particle-steps/s "
      f"(grancal / LIGGGHTS {gc_rate / lig_rate:.1f}).\n")
print("![Angle of both codes against time, per speed](validation/liggghts-beads-angle.png)\n")
print("Last snapshots: " + ", ".join(
    f"[{rpm} rpm LIGGGHTS](validation/liggghts-beads-{rpm}rpm-liggghts.png), "
    f"[{rpm} rpm grancal](validation/liggghts-beads-{rpm}rpm-grancal.png)" for rpm in speeds) + ".")
