#!/usr/bin/env python3
"""validation/twins' helper (Python standard library only).

  twins_report.py campaign EXAMPLE BASE_CASE TRUTH_DIR BUDGET INITIAL
      prints the example campaign (examples/quick-calibration.toml) with BASE_CASE as its
      base case, the design's budget and start, and each condition's angle replaced by the
      twin's target run at that speed (TRUTH_DIR/target-rpmS/summary.json).
  twins_report.py section COMMIT MACHINE COMMAND REVOLUTIONS TRUTH_DIR...
      prints docs/VALIDATION.md's twins section from the truths' folders.
"""
import math
import re
import sqlite3
import sys
from pathlib import Path

import runs


def fail(msg):
    print(f"twins_report.py: {msg}", file=sys.stderr)
    sys.exit(1)


def read_json(path):
    return runs.read_json(path, "twins_report.py")


def target(truth_dir, rpm):
    s = read_json(Path(truth_dir) / f"target-rpm{rpm}" / "summary.json")
    a = s.get("angle_deg")
    if not a or a.get("mean") is None:
        fail(f"{truth_dir}/target-rpm{rpm}: the target run measured no angle")
    return a, s


def speeds_of(text):
    return [m.group(1) for m in re.finditer(r"^rpm\s*=\s*([0-9.]+)", text, re.M)]


def campaign(example, base_case, truth_dir, budget, initial):
    text = Path(example).read_text()
    body = text[text.index("[campaign]"):]  # the example's header speaks of its own twin
    body = re.sub(r'^base_case\s*=.*$', f'base_case = "{base_case}"', body, count=1, flags=re.M)
    body = re.sub(r'^budget\s*=.*$', f"budget = {budget}", body, count=1, flags=re.M)
    body = re.sub(r'^initial_points\s*=.*$', f"initial_points = {initial}", body, count=1, flags=re.M)
    out, rpm = [], None
    for line in body.splitlines():
        m = re.match(r"^rpm\s*=\s*([0-9.]+)", line)
        if m:
            rpm = m.group(1)
        if re.match(r"^angle_deg\s*=", line):
            if rpm is None:
                fail(f"{example}: an angle_deg before its condition's rpm")
            a, _ = target(truth_dir, rpm)
            line = f"angle_deg = {a['mean']:.2f}   # twin target run: {a['mean']:.2f} +- {a['stderr']:.2f} deg"
        out.append(line)
    print(f"# validation/twins: {example} against the twin in {truth_dir}")
    print("\n".join(out))


def number(x, digits=3):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{digits}f}"


def stop_reason(log):
    """The design's last word in the calibration's log: why it stopped."""
    reason = "-"
    try:
        for line in Path(log).read_text().splitlines():
            m = re.match(r"sequential design: (.*)", line)
            if m:
                reason = m.group(1).strip()
    except OSError:
        pass
    return reason


def store_counts(db):
    con = sqlite3.connect(f"file:{db}?mode=ro", uri=True)
    try:
        sets = con.execute("SELECT COUNT(DISTINCT point) FROM runs").fetchone()[0]
        runs, ok = con.execute("SELECT COUNT(*), SUM(status = 'ok') FROM runs").fetchone()
        cpu = con.execute("SELECT COALESCE(SUM(wall_s), 0) FROM runs").fetchone()[0]
        slipping = con.execute("SELECT COUNT(*) FROM runs WHERE regime = 'slipping'").fetchone()[0]
    finally:
        con.close()
    return sets, runs, ok or 0, cpu, slipping


def section(commit, machine, command, revolutions, dirs):
    rows, truths_inside, lines = [], 0, []
    for d in map(Path, dirs):
        mu_r, mu = (float(v) for v in (d / "truth").read_text().split())
        cal = read_json(d / "cal" / "calibration.json")
        post = cal.get("analysis", {}).get("posterior")
        if not post:
            fail(f"{d}/cal/calibration.json has no posterior")
        cred = read_json(d / "credibility.json")["credibility"]
        truths_inside += cred < 0.95
        speeds = speeds_of((d / "campaign.toml").read_text())
        targets = []
        for s in speeds:
            a, summ = target(d, s)
            targets.append(f"{a['mean']:.2f} +- {a['stderr']:.2f} ({summ.get('regime') or '-'})")
        m95 = {p: post["marginals"][p]["interval_95"] for p in ("mu_r", "mu")}
        mp = post["map"]["params"]
        sets, runs, ok, run_s, slipping = store_counts(d / "cal" / "campaign.sqlite")
        wall = float((d / "cal.wall_s").read_text())
        words = "; ".join(cal["analysis"].get("identifiability", {}).get("lines", []))
        rows.append(
            f"| {mu_r:g}, {mu:g} | {' / '.join(targets)} | {sets} ({runs} runs, {slipping} slipping) | "
            f"**{cred:.3f}** | {number(mp['mu_r'], 2)}, {number(mp['mu'], 2)} | "
            f"{number(m95['mu_r'][0], 2)}-{number(m95['mu_r'][1], 2)} ({m95['mu_r'][1] - m95['mu_r'][0]:.2f}) | "
            f"{number(m95['mu'][0], 2)}-{number(m95['mu'][1], 2)} ({m95['mu'][1] - m95['mu'][0]:.2f}) | "
            f"{100 * post['region_95']['share_of_box']:.1f} % | {wall / 60:.1f} min ({run_s / 60:.0f} run-min) |")
        lines.append(f"- **{mu_r:g}, {mu:g}**: {words or '-'} (design: {stop_reason(d / 'cal.log')})")
    n = len(dirs)
    out = [
        f"Command: `{command}` ({machine}), commit {commit}. The quick drum (examples/quick-drum.toml,",
        f"2,000 spheres, {revolutions} revolution(s) per run) at the speeds of examples/quick-calibration.toml;",
        "per truth (rolling friction mu_r, sliding friction mu of particles and walls), one target run per",
        "speed at the truth with a fill seed of its own (1000 + the truth's number; the campaign's runs use",
        "the case's seed 7), then `grancal calibrate` of the example's sequential design against those",
        "angles (uncertainty 1 deg each) from nothing, two runs at once. Credibility: `grancal calibrate",
        "--credibility` of the truth (the truth is inside the 95 % credible region when it is below 0.95).",
        "",
        "| truth (mu_r, mu) | targets (deg, regime) | sets | credibility of the truth | MAP (mu_r, mu) | 95 % mu_r (width) | 95 % mu (width) | 95 % region | wall |",
        "|---|---|---|---|---|---|---|---|---|",
        *rows,
        "",
        f"**{truths_inside} of {n} truths inside their 95 % credible region.** The answers in words:",
        "",
        *lines,
    ]
    print("\n".join(out))


def main(argv):
    if len(argv) >= 2 and argv[1] == "campaign" and len(argv) == 7:
        campaign(*argv[2:])
    elif len(argv) >= 7 and argv[1] == "section":
        section(argv[2], argv[3], argv[4], argv[5], argv[6:])
    else:
        fail("usage: campaign EXAMPLE BASE_CASE TRUTH_DIR BUDGET INITIAL | section COMMIT MACHINE COMMAND REVOLUTIONS DIR...")


if __name__ == "__main__":
    main(sys.argv)
