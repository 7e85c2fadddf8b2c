#!/usr/bin/env python3
"""Replays the run's early stop on a long run's angle series (validation/early-stop).

For each prefix of a run's angle.csv (every --every samples), `grancal analyze` measures the
headline angle as the run would have at that time; the early stop of docs/CASE_FILE.md is then
due where the window tests steady, holds at least MIN_CYCLES complete cycles (or its angle's
std is at most 0.01 deg: no swing), its standard error is at most TARGET, the bed has had its first avalanche and the rotation time is at least
MIN_ROTATION. Prints, per (target, min_cycles), where the run would have stopped, the angle and
error it would have reported, and how far that is from the long run's own headline.
Usage: early_stop_replay.py GRANCAL RUN_DIR [--targets 0.5,1.0] [--cycles 0,2,4,6] [--min-rotation 1.0] [--every 2] [--json OUT]
"""
import argparse, csv, json, os, shutil, subprocess, sys, tempfile

STILL_STD_DEG = 0.01  # analysis/headline.hpp: a window this still needs no cycles


def analyze(grancal, run_dir, rows, header, work):
    d = os.path.join(work, "prefix")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for f in ("case.toml", "run.pvd"):
        shutil.copy(os.path.join(run_dir, f), d)
    with open(os.path.join(d, "angle.csv"), "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(header)
        w.writerows(rows)
    r = subprocess.run([grancal, "analyze", d, "--json"], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    return json.loads(r.stdout)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("grancal")
    ap.add_argument("run_dir")
    ap.add_argument("--targets", default="0.5,1.0")
    ap.add_argument("--cycles", default="0,2,4,6")
    ap.add_argument("--min-rotation", type=float, default=1.0)
    ap.add_argument("--every", type=int, default=2)
    ap.add_argument("--json")
    a = ap.parse_args()
    with open(os.path.join(a.run_dir, "angle.csv")) as f:
        r = csv.reader(f)
        header = next(r)
        rows = list(r)
    times = [float(x[0]) for x in rows]
    work = tempfile.mkdtemp(prefix="grancal-replay-")
    try:
        full = analyze(a.grancal, a.run_dir, rows, header, work)
        prefixes = []
        for n in range(12, len(rows) + 1, a.every):
            if times[n - 1] < a.min_rotation - 1e-9:
                continue
            j = analyze(a.grancal, a.run_dir, rows[:n], header, work)
            if j is None:
                continue
            prefixes.append({"t": times[n - 1], "steady": j["steady"], "cycles": j["angle_deg"].get("cycles", 0),
                             "std": j["angle_deg"]["std"],
                             "mean": j["angle_deg"]["mean"], "stderr": j["angle_deg"]["stderr"],
                             "block_size": j["angle_deg"]["block_size"], "from_s": j["window"]["from_s"],
                             "avalanche": j["first_avalanche_s"] is not None})
    finally:
        shutil.rmtree(work, ignore_errors=True)
    fa, fm, fs = full["angle_deg"], full["angle_deg"]["mean"], full["angle_deg"]["stderr"]
    print(f"{a.run_dir}: {len(rows)} samples to {times[-1]:.2f} s; whole run's headline {fm:.2f} +- {fs:.2f} deg "
          f"({fa['samples']} samples from {full['window']['from_s']:.2f} s, {fa.get('cycles', 0)} cycles, "
          f"window rule {full['window']['rule']})")
    print("| target (deg) | min cycles | stops at (s) | angle (deg) | its s.e. | cycles | minus whole run (deg) | in s.e. of the difference |")
    print("|---|---|---|---|---|---|---|---|")
    out = {"run": a.run_dir, "whole": {"mean": fm, "stderr": fs, "samples": fa["samples"], "cycles": fa.get("cycles", 0),
                                        "to_s": times[-1]}, "stops": [], "prefixes": prefixes}
    for target in [float(x) for x in a.targets.split(",")]:
        for k in [int(x) for x in a.cycles.split(",")]:
            # the cycles, or an angle that does not swing (HeadlineSettings::still_std_deg)
            stop = next((p for p in prefixes if p["steady"] and p["avalanche"] and (p["cycles"] >= k or p["std"] <= STILL_STD_DEG)
                         and p["stderr"] <= target), None)
            if stop is None:
                print(f"| {target:g} | {k} | not within {times[-1]:.2f} s | | | | | |")
                out["stops"].append({"target": target, "min_cycles": k, "t": None})
                continue
            d = stop["mean"] - fm
            z = d / max(1e-12, (stop["stderr"] ** 2 + fs ** 2) ** 0.5)
            print(f"| {target:g} | {k} | {stop['t']:.2f} | {stop['mean']:.2f} | {stop['stderr']:.2f} | {stop['cycles']} | "
                  f"{d:+.2f} | {z:+.1f} |")
            out["stops"].append({"target": target, "min_cycles": k, **stop, "difference": d, "z": z})
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1)
        os.replace(a.json + ".tmp", a.json)


if __name__ == "__main__":
    sys.exit(main())
