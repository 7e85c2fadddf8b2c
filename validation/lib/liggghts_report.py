#!/usr/bin/env python3
"""The docs/VALIDATION.md section of validation/liggghts-drum (standard library only).

  liggghts_report.py OUT ROTATION_S MACHINE  > section.md

Reads OUT/{liggghts,grancal}-analyze.json and -series.csv (grancal analyze of both runs),
the LIGGGHTS thermo log (drum torque f_cad[5]) and the grancal series.csv (drive torque),
the speed runs under OUT/speed, and plots the angle and torque series with gnuplot.
"""
import csv
import json
import math
import os
import subprocess
import sys

from runs import fmt, loop_rate, mean_after, read_thermo, walls_of, window_stats as batch_window

out, rot, machine = sys.argv[1], float(sys.argv[2]), sys.argv[3]
docs = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "validation")
lig_dir, gc_dir = os.path.join(out, "liggghts"), os.path.join(out, "grancal")


def load(name):
    return json.load(open(os.path.join(out, name)))


lig_all, gc_all = load("liggghts-analyze.json"), load("grancal-analyze.json")  # whole series
lig, gc = load("liggghts-window.json"), load("grancal-window.json")  # the common window
window = float(open(os.path.join(out, "window_from_s")).read())
gc_summary = json.load(open(os.path.join(gc_dir, "summary.json")))

# drum torque: LIGGGHTS -f_cad[5] (the bed's torque on the turning mesh, about +y through
# the origin), grancal drive_torque_N_m (drive_torque_nm before schema 2); both averaged over each run's steady part
blocks = read_thermo(os.path.join(lig_dir, "post", "log.rotate"))
head, rows = blocks[-1]
ci = head.index("cad[5]") if "cad[5]" in head else head.index("f_cad[5]")
lig_torque = [(r[0] * 1e-6, -r[ci]) for r in rows]
gc_torque = [(float(r["time_s"]), float(r.get("drive_torque_N_m", r.get("drive_torque_nm")))) for r in csv.DictReader(open(os.path.join(gc_dir, "series.csv")))]


lt, gt = mean_after(lig_torque, window), mean_after(gc_torque, window)

# angles: means over every sample of the common window, standard errors from 5 batch means
# (the same rule for both; `analyze` itself would average only the part it finds steady,
# which can differ between the runs, so its figures are shown separately)
la, ga = lig["angle_deg"], gc["angle_deg"]
BATCHES = 5


def window_stats(series_csv):
    return batch_window(series_csv, window, BATCHES)


lw, gw = window_stats(os.path.join(out, "liggghts-series.csv")), window_stats(os.path.join(out, "grancal-series.csv"))
diff = gw[0] - lw[0]
uc = math.hypot(lw[1], gw[1])
ratio = abs(diff) / uc if uc > 0 else float("inf")

# speed
speed = []
for n in (1, 2):
    lr = loop_rate(os.path.join(out, "speed", f"liggghts-{n}.log"))
    s = json.load(open(os.path.join(out, "speed", f"grancal-{n}", "summary.json")))
    speed.append((n, lr, s["particle_steps_per_s"]))

# plots
lig_series = os.path.join(out, "liggghts-series.csv")
gc_series = os.path.join(out, "grancal-series.csv")
lig_series_rows = [(float(r["time_s"]), float(r["angle_deg"])) for r in csv.DictReader(open(lig_series))]
gc_series_rows = [(float(r["time_s"]), float(r["angle_deg"])) for r in csv.DictReader(open(gc_series))]


def peak(rows, t):
    """The angle of the sample at time t (the start of the first avalanche)."""
    if t is None:
        return "n/a"
    return f"{min(rows, key=lambda r: abs(r[0] - t))[1]:.2f}"


lig_tq = os.path.join(out, "liggghts-torque.dat")
with open(lig_tq, "w") as f:
    for t, y in lig_torque:
        f.write(f"{t},{y}\n")
plot = f"""
set terminal pngcairo size 900,420 font ",10"
set datafile separator ","
set output "{docs}/liggghts-drum-angle.png"
set xlabel "time since the drum started (s)"
set ylabel "angle of repose (deg)"
set key bottom right
set grid
set arrow from {window},graph 0 to {window},graph 1 nohead dashtype 2
set label "averaged from here" at {window},graph 0.05 offset 0.5,0
plot "{lig_series}" skip 1 using 1:2 with linespoints pt 7 ps 0.4 title "LIGGGHTS 3.8", \\
     "{gc_series}" skip 1 using 1:2 with linespoints pt 5 ps 0.4 title "grancal"
set output "{docs}/liggghts-drum-torque.png"
set ylabel "drive torque (N m)"
plot "{gc_dir}/series.csv" skip 1 using 1:5 with lines title "grancal", \\
     "{lig_tq}" using 1:2 with lines title "LIGGGHTS 3.8 (-f_cad[5])"
"""
subprocess.run(["gnuplot"], input=plot, text=True, check=True)

wall_lig = float(open(os.path.join(lig_dir, "wall_s")).read())
fill_lig = float(open(os.path.join(lig_dir, "fill_wall_s")).read())
notes_file = os.path.join(lig_dir, "notes")
notes = open(notes_file).read().strip() if os.path.exists(notes_file) else ""
ranks = open(os.path.join(lig_dir, "ranks")).read().strip()
print(f"""## LIGGGHTS 3.8 side by side on the thesis's sugar drum

`validation/liggghts-drum --rotation-s {rot:g}`; LIGGGHTS run at commit {open(os.path.join(lig_dir, "commit")).read().strip()},
grancal run at commit {open(gc_dir + ".commit").read().strip()}; machine: {machine}.

Case: `validation/liggghts/in.sugar_drum` (the shared deck, plus torque output) and its mirror
`validation/cases/sugar-drum-liggghts.toml`: 12,000 spheres of 0.53 mm, 48 mm x 25 mm drum at
30 rpm, static front plate, Hertz-Mindlin with history, EPSD2 rolling friction between
particles and none at the walls, mu 0.5, mu_r 1.0, e 0.16, dt 1e-6 s. Walls: LIGGGHTS on
make_meshes.py's Drum.stl (72 segments, turning) and Glass.stl (static), grancal on
{walls_of(gc_dir)}. LIGGGHTS fills and
settles the bed (insert/pack, 0.08 s); **both codes rotate that same bed** (grancal
`--from-bed post/dump.settled`, which starts without LIGGGHTS's contact histories) for
{rot:g} s. Both angle series are measured by the same `grancal analyze` (LIGGGHTS from its
dumps every 0.01 s, grancal from its VTK frames every 0.01 s). Averages are taken over one
common window, from t = {window:.2f} s (0.1 s after the later of the two first avalanches: before
it the bed turns as a solid body and its angle only rises) to the end; within it `analyze`
looks for a steady state (MSER) and uses all of the window when it finds none, so the headline
comparison below averages every sample of the window for both codes. Wall times of the long runs:
LIGGGHTS {fill_lig/60:.1f} min to fill and settle, {wall_lig/60:.1f} min to rotate on {ranks} rank(s); grancal
{gc_summary["wall_s"]/60:.1f} min to rotate on {gc_summary["threads"]} thread(s) ({gc_summary["particle_steps_per_s"]/1e6:.2f} M particle-steps/s).
{notes}

| quantity | LIGGGHTS 3.8 | grancal | difference |
|---|---|---|---|
| **angle of repose (deg)**, all {lw[2]} / {gw[2]} samples from t = {window:.2f} s, mean +- s.e. ({BATCHES} batch means) | **{lw[0]:.2f} +- {lw[1]:.2f}** | **{gw[0]:.2f} +- {gw[1]:.2f}** | {diff:+.2f} = {ratio:.2f} combined s.e. ({uc:.2f} deg) |
| angle as `analyze --from-time {window:.2f}` averages it (its steady part, block s.e.) | {fmt(la["mean"])} +- {fmt(la["stderr"])} ({la["samples"]} samples, {"steady from " + fmt(lig["steady_from_s"], 2) + " s" if lig["steady_from_s"] is not None else "no steady part found"}) | {fmt(ga["mean"])} +- {fmt(ga["stderr"])} ({ga["samples"]} samples, {"steady from " + fmt(gc["steady_from_s"], 2) + " s" if gc["steady_from_s"] is not None else "no steady part found"}) | |
| whole series, all samples (deg) | {fmt(lig_all["angle_deg"]["mean"])} +- {fmt(lig_all["angle_deg"]["stderr"])} | {fmt(gc_all["angle_deg"]["mean"])} +- {fmt(gc_all["angle_deg"]["stderr"])} | includes the rise |
| upper / lower angle (deg), analyze's steady part | {fmt(la["upper"])} / {fmt(la["lower"])} | {fmt(ga["upper"])} / {fmt(ga["lower"])} | |
| first avalanche (s after start) | {fmt(lig_all["first_avalanche_s"], 2)} | {fmt(gc_all["first_avalanche_s"], 2)} | |
| angle at the first avalanche (deg) | {peak(lig_series_rows, lig_all["first_avalanche_s"])} | {peak(gc_series_rows, gc_all["first_avalanche_s"])} | |
| mean particle speed (m/s), window | {fmt(lig["mean_particle_speed_m_s"], 4)} | {fmt(gc["mean_particle_speed_m_s"], 4)} | {100 * (gc["mean_particle_speed_m_s"] / lig["mean_particle_speed_m_s"] - 1):+.1f} % |
| drive torque (mN m), window | {1e3 * lt:.3f} | {1e3 * gt:.3f} | {100 * (gt / lt - 1):+.1f} % |
| regime | {lig["regime"]} | {gc["regime"]} | |

The angles agree within their combined standard uncertainty if the difference is at most 1
combined standard error (about 68 % coverage), within its 95 % interval at 2. The block
standard errors are rough: the window holds about two avalanche cycles.

![angle series](validation/liggghts-drum-angle.png)
![drive torque](validation/liggghts-drum-torque.png)

Last frames: ![LIGGGHTS](validation/liggghts-drum-liggghts.png) ![grancal](validation/liggghts-drum-grancal.png)

Speed, 0.02 s of rotation from the settled bed (20,000 steps of 12,000 spheres), measured one
after the other in the same script run on the otherwise idle machine; both with a 0.1 mm skin
(for LIGGGHTS the fastest of 0.1, 0.2 and 0.5 mm here, docs/PERFORMANCE.md); LIGGGHTS's rate
from its "Loop time", grancal's over its rotation phase (summary.json); particle-steps per second:

| cores | LIGGGHTS 3.8 (MPI ranks) | grancal (OpenMP threads) | grancal / LIGGGHTS |
|---|---|---|---|""")
for n, lr, gr in speed:
    print(f"| {n} | {lr / 1e6:.2f} M | {gr / 1e6:.2f} M | {gr / lr:.2f}x |")
