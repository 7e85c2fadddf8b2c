"""Checks a `grancal run` folder: summary.json keys, series.csv, run.pvd + vtk/*.vtp as valid
XML whose arrays hold NumberOfPoints (x components) values, snapshot.png.
Usage: python3 check_outputs.py RUN_DIR"""
import csv, json, math, os, sys
import xml.etree.ElementTree as ET

run = sys.argv[1]
def fail(msg):
    print("FAIL:", msg); sys.exit(1)

s = json.load(open(os.path.join(run, "summary.json")))
required = ["particles", "lost_particles", "fill_fraction", "dt_s", "dt_over_rayleigh", "steps_per_contact",
            "simulated_s", "wall_s", "particle_steps_per_s", "rpm", "froude", "critical_rpm", "angle_deg",
            "steady_from_s", "regime"]
missing = [k for k in required if k not in s]
if missing: fail(f"summary.json lacks {missing}")
for k in ["mean", "std", "stderr", "upper", "lower", "samples"]:
    if not isinstance(s["angle_deg"], dict) or k not in s["angle_deg"]: fail(f"summary.json angle_deg lacks {k}")
for k in ["particles", "dt_s", "dt_over_rayleigh", "steps_per_contact", "simulated_s", "wall_s",
          "particle_steps_per_s", "rpm", "froude", "critical_rpm"]:
    if not (isinstance(s[k], (int, float)) and math.isfinite(s[k]) and s[k] > 0): fail(f"summary.json {k} = {s[k]} (expected > 0)")
if s["lost_particles"] != 0: fail(f"{s['lost_particles']} particles lost")
if not 0.0 < s["fill_fraction"] < 1.0: fail(f"fill_fraction {s['fill_fraction']}")
if not isinstance(s["regime"], str) or not s["regime"]: fail("regime is not a name")

rows = list(csv.reader(open(os.path.join(run, "series.csv"))))
header = rows[0]
if header[0] != "time_s" or "angle_deg" not in header: fail(f"series.csv header {header}")
if len(rows) < 5: fail(f"series.csv has only {len(rows) - 1} rows")
if any(len(r) != len(header) for r in rows[1:]): fail("series.csv rows of unequal length")
times = [float(r[0]) for r in rows[1:]]
if times != sorted(times): fail("series.csv times not increasing")

pvd = ET.parse(os.path.join(run, "run.pvd")).getroot()
datasets = pvd.findall("./Collection/DataSet")
particles = [d for d in datasets if d.get("group") == "particles"]
if len(particles) < 2 or not any(d.get("group") == "walls" for d in datasets): fail("run.pvd lacks particle or wall entries")
checked = 0
for d in datasets:
    path = os.path.join(run, d.get("file"))
    if not os.path.exists(path): fail(f"run.pvd names a missing file {d.get('file')}")
    root = ET.parse(path).getroot()  # raises on invalid XML
    piece = root.find("./PolyData/Piece")
    if root.get("type") != "PolyData" or piece is None: fail(f"{path}: not a PolyData file")
    n = int(piece.get("NumberOfPoints"))
    for a in piece.iter("DataArray"):
        parent_tags = [e.tag for e in piece if a in list(e.iter("DataArray"))]
        comps = int(a.get("NumberOfComponents", "1"))
        values = len((a.text or "").split())
        where = parent_tags[0] if parent_tags else "?"
        if where in ("Points", "PointData") and values != n * comps:
            fail(f"{path}: {where} array {a.get('Name')} holds {values} values, NumberOfPoints {n} x {comps} components")
        if where == "Verts" and a.get("Name") == "connectivity" and values != int(piece.get("NumberOfVerts")):
            fail(f"{path}: {values} vertex cells, NumberOfVerts {piece.get('NumberOfVerts')}")
        if where == "Polys" and a.get("Name") == "connectivity" and values != 3 * int(piece.get("NumberOfPolys")):
            fail(f"{path}: {values} polygon indices, NumberOfPolys {piece.get('NumberOfPolys')} triangles")
    if d.get("group") == "particles" and n != s["particles"] : fail(f"{path}: {n} points, {s['particles']} particles")
    checked += 1
png = open(os.path.join(run, "snapshot.png"), "rb").read(8)
if png != b"\x89PNG\r\n\x1a\n": fail("snapshot.png is not a PNG")
print(f"outputs ok: {s['particles']} particles, {len(rows) - 1} series rows, {checked} VTK files, angle {s['angle_deg']['mean']:.2f} deg")
