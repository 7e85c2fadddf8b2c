"""Readers shared by the validation reports (standard library only): LIGGGHTS logs, the
angle series that `grancal analyze --series` writes, and grancal's JSON outputs."""
import csv
import json
import math
import re
import sys


def read_json(path, who):
    """The JSON file at path; exits 1 with "who: path: why" when it cannot be read."""
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"{who}: {path}: {e}", file=sys.stderr)
        sys.exit(1)


def read_thermo(log):
    """Thermo blocks of a LIGGGHTS log: list of (header, rows)."""
    blocks, header = [], None
    for line in open(log):
        f = line.split()
        if f and f[0] == "Step":
            header, rows = f, []
            blocks.append((header, rows))
        elif header and f and re.fullmatch(r"-?\d+", f[0]) and len(f) == len(header):
            try:
                rows.append([float(x) for x in f])
            except ValueError:
                header = None
        elif f[:2] == ["Loop", "time"]:
            header = None
    return blocks


def loop_rate(log):
    """Particle-steps per second of the last 'Loop time' line of a LIGGGHTS log."""
    m = None
    for line in open(log):
        r = re.match(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        if r:
            m = r
    t, steps, atoms = float(m[1]), int(m[3]), int(m[4])
    return atoms * steps / t


def angle_rows(series_csv):
    """(time_s, angle_deg) of every sample of an analyze --series CSV."""
    return [(float(r["time_s"]), float(r["angle_deg"])) for r in csv.DictReader(open(series_csv))]


def window_stats(series_csv, start, batches=5):
    """Mean angle of every sample from `start` (s) on, the standard error of `batches` batch
    means, and the number of samples; None when fewer than 2 samples per batch remain."""
    x = [a for t, a in angle_rows(series_csv) if t >= start - 1e-9]
    b = len(x) // batches
    if b < 2:
        return None
    means = [sum(x[k * b:(k + 1) * b]) / b for k in range(batches)]
    m = sum(means) / batches
    se = math.sqrt(sum((v - m) ** 2 for v in means) / (batches - 1) / batches)
    return sum(x) / len(x), se, len(x)


def angle_at(rows, t):
    """The angle of the sample nearest time t (e.g. the start of the first avalanche)."""
    return min(rows, key=lambda r: abs(r[0] - t))[1]


def fmt(v, d=2):
    """v with d decimals; "n/a" for None or NaN."""
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{d}f}"


def mean_after(series, t0):
    """Mean of y over the (t, y) pairs with t >= t0 (1 ns tolerance); NaN if none."""
    v = [y for t, y in series if t >= t0 - 1e-9]
    return sum(v) / len(v) if v else float("nan")


def walls_of(run_dir):
    """How the drum walls of a grancal run were represented, from the case.toml the run
    wrote and its summary.json: "the analytic (smooth) cylinder and end discs" or the mesh
    files, turning or static, with the side's facet angle (summary.json's wall_facet_deg)."""
    import json
    import os
    import tomllib
    with open(os.path.join(run_dir, "case.toml"), "rb") as f:
        drum = tomllib.load(f)["drum"]
    if drum.get("walls", "analytic") == "analytic":
        return "the analytic (smooth) cylinder and end discs"
    meshes = ", ".join(f"{os.path.basename(m['file'])} ({'turning' if m['rotates_with_drum'] else 'static'})"
                       for m in drum.get("mesh", []))
    facet = json.load(open(os.path.join(run_dir, "summary.json"))).get("wall_facet_deg")
    side = f"; side facets meet at {facet:.3g} deg, {360 / facet:.0f} segments" if facet else ""
    return f"meshes {meshes}{side}"
