#!/usr/bin/env python3
"""validation/thesis-calibration's helper (Python standard library only).

  thesis_calibration_report.py status DIR
      prints the campaign's runs so far (DIR/campaign.sqlite, read only): per parameter set
      its coefficients and, per speed, the angle +- its standard error, the regime, the
      simulated and wall seconds (a run in flight: how far its log says it has got); then the
      sets and runs done and the run-hours spent.
  thesis_calibration_report.py section DIR COMMIT MACHINE COMMAND
      prints docs/VALIDATION.md's section from the finished campaign (DIR/calibration.json,
      DIR/credibility-*.json, DIR/wall_s, DIR/console.log).
  thesis_calibration_report.py plot CALIBRATION_JSON DB PNG TITLE
      draws the posterior of a calibration.json document (or `--answer-so-far --json`'s) over
      the friction plane with the runs of DB and the thesis's best fits (gnuplot).
"""
import json
import math
import os
import re
import signal
import sqlite3
import sys
import tomllib
from pathlib import Path

import runs

# The thesis's Table 7 (DATA.md): per speed the measured angle and the factorial run closest
# to it (rolling, static friction, simulated angle). Reference data, not results of ours.
TABLE7 = {10: (39.83, 1.0, 0.75, 39.47), 20: (40.50, 1.0, 0.5, 40.34), 30: (41.87, 1.0, 0.5, 41.20),
          40: (42.46, 1.0, 0.75, 40.06), 50: (43.36, 1.0, 0.75, 40.70)}
THESIS_FITS = (("rolling=1.0,static=0.5", "1.0, 0.5"), ("rolling=1.0,static=0.75", "1.0, 0.75"))
CAMPAIGN = Path(__file__).resolve().parents[2] / "examples" / "sugar-calibration.toml"


def fail(msg):
    print(f"thesis_calibration_report.py: {msg}", file=sys.stderr)
    sys.exit(1)


def read_json(path):
    return runs.read_json(path, "thesis_calibration_report.py")


def number(x, digits=2):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def store_runs(db):
    if not Path(db).exists():
        fail(f"{db} not found")
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        rows = con.execute(
            "SELECT run, point, condition_rpm, parameters, status, angle_mean, angle_stderr, regime, simulated_s, "
            "wall_s, message FROM runs ORDER BY point, condition_rpm").fetchall()
    finally:
        con.close()
    return rows


def handed_sets(db):
    """[(set, parameters JSON)] of every set handed out (the store's `sets` table, 2026-12-22 on;
    none in an older store)."""
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        if not con.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'sets'").fetchone():
            return []
        return con.execute("SELECT point, parameters FROM sets").fetchall()
    finally:
        con.close()


def campaign():
    """The campaign's conditions [(rpm, measured angle)] and its screening (rpm, deg) or None."""
    c = tomllib.loads(CAMPAIGN.read_text())
    conditions = [(x["rpm"], x["angle_deg"]) for x in c["condition"]]
    design = c.get("design", {})
    if "screen_deg" not in design:
        return conditions, None
    rpms = sorted(r for r, _ in conditions)
    return conditions, (design.get("screen_rpm", rpms[len(rpms) // 2]), design["screen_deg"])


def screened_out(runs, conditions, screen):
    """Whether a set's screening run missed the measured angle there by more than the screen
    (runs as (rpm, status, mean, ...)): the set is then complete with that one speed."""
    if not screen:
        return False
    r = {x[0]: x for x in runs}.get(screen[0])
    return r is not None and r[1] == "ok" and abs(r[2] - dict(conditions)[screen[0]]) > screen[1]


def missing_cell(d, point, rpm, by_rpm):
    """What a speed without a record shows: '(screened out)' when the set's screening run missed
    (docs/CALIBRATION.md, "Screening"), else how far the run's log says it has got, where its
    folder exists (run number (set - 1) x conditions + the condition's place + 1, as
    CampaignDriver::run_number), else None."""
    conditions, screen = campaign()
    if screened_out(list(by_rpm.values()), conditions, screen):
        return "(screened out)"
    run = (point - 1) * len(conditions) + [c[0] for c in conditions].index(rpm) + 1
    try:
        log = (d / "runs" / f"run_{run:04d}" / "run.log").read_text()
    except OSError:
        return None
    ticks = re.findall(r"\[(\w+)\] t = ([0-9.]+) / ([0-9.]+) s", log)
    if not ticks:
        return "(starting)"
    phase, t, end = ticks[-1]
    return f"(in flight, {'rotating' if phase == 'rotate' else phase}: t = {float(t):.2f} of {float(end):.2f} s)"


def status(d):
    print("\n".join(runs_table(d)))
    # the sequential design's state: its last report of a set entering the posterior, and why it stopped
    design = [line for line in read_lines(Path(d) / "console.log")
              if re.match(r"sequential design: (set \d+ done \(|the 95 % credible region|budget of)", line)]
    if design:
        print(f"\nDesign, last reported (console.log): {design[-1].removeprefix('sequential design: ')}")


def runs_table(d):
    """The campaign's runs so far as lines: a summary line, then a Markdown table with a row
    per parameter set handed out and a column per speed."""
    rows = store_runs(Path(d) / "campaign.sqlite")
    sets = {}
    for run, point, rpm, params, st, mean, se, regime, sim, wall, msg in rows:
        sets.setdefault(point, (json.loads(params), []))[1].append((rpm, st, mean, se, regime, sim, wall, msg))
    speeds = sorted({r[2] for r in rows})
    if not rows:
        return ["no run has finished yet"]
    conditions, screen = campaign()
    full = sum(1 for p in sets.values() if len(p[1]) == len(conditions))
    screened = sum(1 for p in sets.values() if len(p[1]) < len(conditions) and screened_out(p[1], conditions, screen))
    out = [f"{len(rows)} runs finished in {len(sets)} parameter sets ({full} complete with every speed"
          + (f", {screened} complete at {screen[0]:g} rpm alone, screened out" if screen else "")
          + f"), {sum(r[9] or 0 for r in rows) / 3600:.1f} run-hours",
           "| set | rolling, static | " + " | ".join(f"{s:g} rpm" for s in speeds) + " |",
           "|---|---|" + "---|" * len(speeds)]
    # sets handed out whose runs have not finished
    for point, params in handed_sets(Path(d) / "campaign.sqlite"):
        sets.setdefault(point, (json.loads(params), []))
    for point, (params, runs) in sorted(sets.items()):
        by_rpm = {r[0]: r for r in runs}
        cells = []
        for s in speeds:
            r = by_rpm.get(s)
            if r is None:
                cells.append(missing_cell(Path(d), point, s, by_rpm) or ("-" if runs else "(in flight)"))
            elif r[1] != "ok":
                cells.append(f"failed: {r[7]}")
            else:
                cells.append(f"{number(r[2])} +- {number(r[3])} ({r[4] or '-'}; {number(r[5])} s, {number(r[6] / 60, 0)} min)")
        out.append(f"| {point} | {params.get('rolling', float('nan')):.3f}, {params.get('static', float('nan')):.3f} | "
              + " | ".join(cells) + " |")
    return out


def read_lines(path):
    try:
        return Path(path).read_text().splitlines()
    except OSError:
        return []


def stop_reason(log):
    reason = "-"
    try:
        for line in Path(log).read_text().splitlines():
            m = re.match(r"sequential design: (the 95 % credible region stopped moving.*|budget of .*)", line)
            if m:
                reason = m.group(1).strip()
    except OSError:
        pass
    return reason


def section(d, commit, machine, command):
    d = Path(d)
    cal = read_json(d / "calibration.json")
    analysis = cal.get("analysis", {})
    post = analysis.get("posterior")
    if not post:
        fail(f"{d}/calibration.json has no posterior")
    rows = store_runs(d / "campaign.sqlite")
    sets = len({r[1] for r in rows})
    failed = sum(1 for r in rows if r[4] != "ok")
    run_h = sum(r[9] or 0 for r in rows) / 3600
    wall_h = float((d / "wall_s").read_text()) / 3600
    mp = post["map"]["params"]
    marg = post["marginals"]
    corr = post["correlation"]["matrix"][0][1]
    out = [
        f"Command: `{command}` ({machine}), grancal.bin from commit {(d / 'commit').read_text().strip() if (d / 'commit').exists() else '-'},",
        f"report at {commit}. examples/sugar-calibration.toml: the sugar drum of examples/sugar-drum.toml",
        "(12,000 spheres, tilted start, early stop) at the five speeds of the thesis's Table 7, rolling",
        "friction (particles) and sliding friction (particles and walls) in [0, 1], uniform prior, each",
        "measured angle +- 0.5 deg; sequential design from a 6-set Latin hypercube, two 1-thread runs at once.",
        "",
        f"- **{sets} parameter sets, {len(rows)} runs** ({failed} failed), {run_h:.1f} run-hours, "
        f"{wall_h:.1f} h of wall time over all invocations; design: {stop_reason(d / 'console.log')}.",
        f"- MAP: rolling {number(mp['rolling'], 3)}, static {number(mp['static'], 3)}; correlation {corr:+.2f}; "
        f"95 % region {100 * post['region_95']['share_of_box']:.1f} % of the box.",
    ]
    for p in ("rolling", "static"):
        m = marg[p]
        out.append(f"- {p}: 68 % {number(m['interval_68'][0], 3)}-{number(m['interval_68'][1], 3)}, "
                   f"95 % {number(m['interval_95'][0], 3)}-{number(m['interval_95'][1], 3)}")
    words = analysis.get("identifiability", {})
    png = Path(__file__).resolve().parents[2] / "docs" / "validation" / "thesis-calibration.png"
    plot(d / "calibration.json", d / "campaign.sqlite", png, f"The thesis calibration: posterior of {len(rows)} runs in {sets} sets")
    out += ["", "![the posterior over the friction plane, with the runs and the thesis's best fits](validation/thesis-calibration.png)"]
    out += ["", "**The answer in words** (calibration.json, `identifiability`):", ""]
    out += [f"- {line}" for line in words.get("lines", [])]  # the further measurements included
    out += ["", "**The thesis's best fits asked** (`grancal calibrate --credibility`; inside the 95 % region below 0.95):", ""]
    for fit, label in THESIS_FITS:
        c = read_json(d / f"credibility-{re.sub('[=,]', '_', fit)}.json")["credibility"]
        out.append(f"- rolling, static = {label}: credibility **{c:.4f}**")
    out += ["", "**Per speed, beside Table 7** (the run closest to each measured angle):", "",
            "| rpm | measured | thesis: rolling, static -> simulated | grancal: rolling, static -> simulated (set) |",
            "|---|---|---|---|"]
    for b in analysis.get("per_condition_best", []):
        rpm = int(round(b["condition"]))
        t = TABLE7.get(rpm)
        thesis = f"{t[1]:g}, {t[2]:g} -> {t[3]:.2f}" if t else "-"
        out.append(f"| {rpm} | {b['measured']:.2f} | {thesis} | {number(b['params']['rolling'], 3)}, "
                   f"{number(b['params']['static'], 3)} -> {b['simulated']:.2f} ({b['run']}) |")
    best = analysis.get("best_overall")
    if best:
        out += ["", f"**The best single set over all speeds** (the surrogate's minimiser of the misfit to all five "
                f"angles): rolling {number(best['params']['rolling'], 3)}, static {number(best['params']['static'], 3)}.", "",
                "| rpm | measured | predicted +- sd | within the measurement's uncertainty |", "|---|---|---|---|"]
        for c in best.get("per_condition", []):
            out.append(f"| {c['condition']:g} | {c['measured']:.2f} | {c['predicted']:.2f} +- {c['predicted_sd']:.2f} | "
                       f"{'yes' if c['within_uncertainty'] else 'no'} |")
    out += ["", "**Every run** (angle +- standard error in deg, the regime, simulated and wall time; "
            "`validation/thesis-calibration --status`):", ""] + runs_table(d)
    print("\n".join(out))


def plot(cal_json, db, png, title):
    """The posterior over the friction plane (gnuplot): its density (normalised to its peak),
    the 68 and 95 % credible regions' boundaries, the most probable point, the runs (a set
    run at every speed, one screened out at one speed, one handed out with no run finished yet)
    and the thesis's two best fits."""
    import shutil
    import subprocess
    import tempfile
    doc = read_json(cal_json)
    post = doc.get("analysis", doc).get("posterior")
    if not post:
        fail(f"{cal_json} has no posterior")
    g = post["grid"]
    if g.get("parameters") != ["rolling", "static"] or g.get("order") != "first parameter slowest":
        fail(f"{cal_json}: expected a grid over rolling, static (first parameter slowest)")
    xs, ys = g["axes"]["rolling"], g["axes"]["static"]
    peak = max(g["log_density"])
    conditions, screen = campaign()
    sets = {}
    for run, point, rpm, params, st, mean, se, regime, sim, wall, msg in store_runs(db):
        sets.setdefault(point, (json.loads(params), []))[1].append((rpm, st, mean))
    handed = handed_sets(db)
    with tempfile.TemporaryDirectory() as t:
        t = Path(t)
        with open(t / "grid.dat", "w") as f:
            for i, x in enumerate(xs):
                for j, y in enumerate(ys):
                    k = i * len(ys) + j
                    f.write(f"{x} {y} {math.exp(g['log_density'][k] - peak):.6g} {g['credibility'][k]:.6g}\n")
                f.write("\n")
        groups = {"full": [], "screened": [], "waiting": []}
        for point, (params, rs) in sets.items():
            kind = "full" if len(rs) == len(conditions) else ("screened" if screened_out(rs, conditions, screen) else "waiting")
            groups[kind].append((params["rolling"], params["static"], point))
        for point, params in handed:
            if point not in sets:
                p = json.loads(params)
                groups["waiting"].append((p["rolling"], p["static"], point))
        for kind, pts in groups.items():
            # an empty group: one point outside the plot (its key entry stays); gnuplot 5.4
            # crashes (SIGSEGV) on labels read from a file whose only point is nan
            (t / f"{kind}.dat").write_text("".join(f"{a} {b} {n}\n" for a, b, n in pts) or "-1 -1 0\n")
        mp = post["map"]["params"]
        (t / "map.dat").write_text(f"{mp['rolling']} {mp['static']}\n")
        (t / "thesis.dat").write_text("1.0 0.5\n1.0 0.75\n")
        gp = f"""
unset surface
set contour base
set table "{t / 'c68.dat'}"
set cntrparam levels discrete 0.68
splot "{t / 'grid.dat'}" using 1:2:4 with lines
unset table
set table "{t / 'c95.dat'}"
set cntrparam levels discrete 0.95
splot "{t / 'grid.dat'}" using 1:2:4 with lines
unset table
reset
set terminal pngcairo size 900,760 font ",11"
set output "{t / 'plot.png'}"
set title "{title}"
set xlabel "rolling friction (particles)"
set ylabel "sliding friction (particles and walls)"
set xrange [0:1]; set yrange [0:1]; set size square
set cblabel "posterior density / its peak"
set palette defined (0 "white", 0.25 "#c6dbef", 0.6 "#4292c6", 1 "#08306b")
set key outside bottom center horizontal maxrows 3
plot "{t / 'grid.dat'}" using 1:2:3 with image notitle, \
     "{t / 'c68.dat'}" using 1:2 with lines lw 2.5 lc rgb "#d94801" title "68 % credible region", \
     "{t / 'c95.dat'}" using 1:2 with lines lw 1.5 dt 2 lc rgb "#d94801" title "95 % credible region", \
     "{t / 'full.dat'}" using 1:2 with points pt 7 ps 1.4 lc rgb "black" title "set run at every speed", \
     "{t / 'full.dat'}" using 1:2:3 with labels offset 1.2,0.6 notitle, \
     "{t / 'screened.dat'}" using 1:2 with points pt 4 ps 1.4 lc rgb "black" title "set screened out at {screen[0] if screen else 30:g} rpm", \
     "{t / 'screened.dat'}" using 1:2:3 with labels offset 1.2,0.6 notitle, \
     "{t / 'waiting.dat'}" using 1:2 with points pt 8 ps 1.4 lc rgb "#555555" title "set in flight", \
     "{t / 'waiting.dat'}" using 1:2:3 with labels offset 1.2,0.6 notitle, \
     "{t / 'map.dat'}" using 1:2 with points pt 2 ps 2 lw 2 lc rgb "#d94801" title "most probable point", \
     "{t / 'thesis.dat'}" using 1:2 with points pt 3 ps 2 lw 2 lc rgb "#a50f15" title "thesis's best fits (Table 7)"
"""
        subprocess.run(["gnuplot"], input=gp, text=True, check=True)
        # only a complete figure reaches png: copied beside it, then renamed over it
        shutil.copyfile(t / "plot.png", f"{png}.tmp")
        os.replace(f"{png}.tmp", png)


def main(argv):
    # `--status | head` closes the pipe early: stop quietly, as a shell tool does
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    if len(argv) == 3 and argv[1] == "status":
        status(argv[2])
    elif len(argv) == 6 and argv[1] == "section":
        section(*argv[2:])
    elif len(argv) == 6 and argv[1] == "plot":
        plot(*argv[2:])
    else:
        fail("usage: status DIR | section DIR COMMIT MACHINE COMMAND | plot CALIBRATION_JSON DB PNG TITLE")


if __name__ == "__main__":
    main(sys.argv)
