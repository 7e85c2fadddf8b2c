#!/usr/bin/env python3
"""Writes a grancal run folder's VTK frames as LIGGGHTS `dump custom` text files, so that the
README tour can try `--from-bed` and `analyze` on LIGGGHTS-format input without LIGGGHTS:

    python3 examples/liggghts/dumps_from_run.py RUN_DIR OUT_DIR [--dt 1e-6]

OUT_DIR/dump.settled holds the first frame (the bed as the rotation starts) and
OUT_DIR/main.dump.<step> every frame, with step = round(time / dt): the layout of the
thesis's LIGGGHTS scripts (validation/liggghts/). Reads the frames with VTK's own reader
(Debian python3-vtk9), binary or ASCII."""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

try:
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
except ImportError:
    sys.exit("dumps_from_run.py: needs python3-vtk9 (Debian package)")


def frames(run):
    pvd = os.path.join(run, "run.pvd")
    if not os.path.exists(pvd):
        sys.exit(f"dumps_from_run.py: {run} has no run.pvd (run the case with output.vtk_interval_s > 0)")
    for d in ET.parse(pvd).getroot().iter("DataSet"):
        if d.get("group") == "particles":
            yield float(d.get("timestep")), os.path.join(run, d.get("file"))


def write_dump(path, step, poly):
    n = poly.GetNumberOfPoints()
    pd = poly.GetPointData()
    ids, types, radius, vel = (pd.GetArray(k) for k in ("id", "type", "radius", "velocity"))
    omega = pd.GetArray("angular_velocity")
    lo = [min(poly.GetPoint(i)[k] for i in range(n)) for k in range(3)]
    hi = [max(poly.GetPoint(i)[k] for i in range(n)) for k in range(3)]
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS ff ff ff\n")
        for k in range(3):
            f.write(f"{lo[k]:.9g} {hi[k]:.9g}\n")
        f.write("ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n")
        for i in range(n):
            x, v = poly.GetPoint(i), vel.GetTuple3(i)
            w = omega.GetTuple3(i) if omega is not None else (0.0, 0.0, 0.0)
            # grancal ids and types count from 0, LIGGGHTS ones from 1
            f.write(f"{int(ids.GetValue(i)) + 1} {int(types.GetValue(i)) + 1} {x[0]:.9g} {x[1]:.9g} {x[2]:.9g} "
                    f"{v[0]:.9g} {v[1]:.9g} {v[2]:.9g} {w[0]:.9g} {w[1]:.9g} {w[2]:.9g} {radius.GetValue(i):.9g}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--dt", type=float, default=1e-6, help="timestep the dump steps count (s)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    count = 0
    for k, (t, path) in enumerate(frames(a.run)):
        r = vtkXMLPolyDataReader()
        r.SetFileName(path)
        r.Update()
        poly = r.GetOutput()
        if poly.GetNumberOfPoints() == 0:
            sys.exit(f"dumps_from_run.py: VTK read no particle from {path}")
        step = round(t / a.dt)
        if k == 0:
            write_dump(os.path.join(a.out, "dump.settled"), step, poly)
        write_dump(os.path.join(a.out, f"main.dump.{step}"), step, poly)
        count += 1
    if count == 0:
        sys.exit(f"dumps_from_run.py: {a.run}/run.pvd lists no particle frame")
    print(f"wrote {a.out}/dump.settled and {count} main.dump.* files (dt {a.dt:g} s)")


main()
