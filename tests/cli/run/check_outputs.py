"""Checks a `grancal run` folder: summary.json keys, series.csv, angle.csv, run.pvd + vtk/*.vtp
read by VTK's own XML reader (python3-vtk9) with the arrays ParaView needs, walls at every
frame, snapshot.png and angle.png. Usage: python3 check_outputs.py RUN_DIR [binary|ascii]"""
import csv, json, math, os, sys
import xml.etree.ElementTree as ET

run = sys.argv[1]
def fail(msg):
    print("FAIL:", msg); sys.exit(1)

s = json.load(open(os.path.join(run, "summary.json")))
required = ["particles", "lost_particles", "fill_fraction", "dt_s", "dt_over_rayleigh", "steps_per_contact",
            "simulated_s", "wall_s", "particle_steps_per_s", "rpm", "froude", "critical_rpm", "angle_deg",
            "steady_from_s", "regime", "schema_version", "window", "samples_total", "mean_drive_torque_N_m"]
missing = [k for k in required if k not in s]
if missing: fail(f"summary.json lacks {missing}")
for k in ["mean", "std", "stderr", "upper", "lower", "upper_lower_mean", "samples"]:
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

# Every VTK file through VTK's own reader (Debian python3-vtk9): what ParaView will see.
try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    fail("python3-vtk9 is needed to check the VTK files (Debian package python3-vtk9, in scripts/deps.sh)")
pvd = ET.parse(os.path.join(run, "run.pvd")).getroot()
datasets = pvd.findall("./Collection/DataSet")
particles = [d for d in datasets if d.get("group") == "particles"]
walls = [d for d in datasets if d.get("group") == "walls"]
if len(particles) < 2 or not walls: fail("run.pvd lacks particle or wall entries")
# the walls are written at every frame, at the frame's time
if sorted({d.get("timestep") for d in walls}) != sorted({d.get("timestep") for d in particles}):
    fail("run.pvd: wall entries are not at the particle frames' times")
expect_format = sys.argv[2] if len(sys.argv) > 2 else "binary"
checked = 0
for d in datasets:
    path = os.path.join(run, d.get("file"))
    if not os.path.exists(path): fail(f"run.pvd names a missing file {d.get('file')}")
    head = open(path, "rb").read(400)
    if (b'format="appended"' in head or b"compressor=" in head) != (expect_format == "binary"):
        fail(f"{path}: not {expect_format}")
    errors = []
    reader = vtkXMLPolyDataReader()
    reader.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    if errors or poly is None: fail(f"{path}: VTK could not read it")
    n = poly.GetNumberOfPoints()
    if d.get("group") == "particles":
        if n != s["particles"]: fail(f"{path}: {n} points, {s['particles']} particles")
        if poly.GetNumberOfVerts() != n: fail(f"{path}: {poly.GetNumberOfVerts()} vertex cells for {n} points")
        pd = poly.GetPointData()
        for name, comps in (("id", 1), ("type", 1), ("radius", 1), ("velocity", 3)):
            a = pd.GetArray(name)
            if a is None or a.GetNumberOfTuples() != n or a.GetNumberOfComponents() != comps:
                fail(f"{path}: array {name} missing or not {n} x {comps}")
        radius = pd.GetArray("radius")
        if not all(0 < radius.GetValue(i) < 0.01 for i in range(n)): fail(f"{path}: a radius outside (0, 1 cm)")
        ids = pd.GetArray("id")
        if len({int(ids.GetValue(i)) for i in range(n)}) != n: fail(f"{path}: particle ids not unique")
        if any(not math.isfinite(poly.GetPoint(i)[k]) for i in range(n) for k in range(3)): fail(f"{path}: non-finite point")
    else:
        if poly.GetNumberOfPolys() == 0 or n == 0: fail(f"{path}: a wall without triangles")
    checked += 1
for image in ("snapshot.png", "angle.png"):
    if open(os.path.join(run, image), "rb").read(8) != b"\x89PNG\r\n\x1a\n": fail(f"{image} is not a PNG")
angle_rows = list(csv.DictReader(open(os.path.join(run, "angle.csv"))))
if len(angle_rows) != s["samples_total"]: fail(f"angle.csv has {len(angle_rows)} rows, summary samples_total {s['samples_total']}")
print(f"outputs ok: {s['particles']} particles, {len(rows) - 1} series rows, {checked} VTK files, angle {s['angle_deg']['mean']:.2f} deg")
