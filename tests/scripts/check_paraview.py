"""Opens a run's particles.xdmf with ParaView's XDMF3 reader (run under `xvfb-run -a pvbatch`) and
checks the time values against the snapshot schedule, the number of points of every step against
particles.h5 and of the last against summary.json, and the arrays.

Usage: xvfb-run -a pvbatch tests/scripts/check_paraview.py OUTPUT_DIR SNAPSHOT_INTERVAL
Prints "paraview check passed" and exits 0, or names what differs and exits 1.
"""
import json
import os
import sys

import h5py
from paraview import servermanager
from paraview.simple import OpenDataFile, UpdatePipeline

out, interval = sys.argv[1], float(sys.argv[2])
summary = json.load(open(os.path.join(out, "summary.json")))
reader = OpenDataFile(os.path.join(out, "particles.xdmf"))
if reader.GetXMLName() != "Xdmf3ReaderS":
    sys.exit(f"reader is {reader.GetXMLName()}, not Xdmf3ReaderS")
times = list(reader.TimestepValues)
# a snapshot every round(interval / dt) steps, from step 0 to the last step
dt = summary["time_step_s"]
every = max(1, round(interval / dt))
expected = [k * every * dt for k in range(summary["steps"] // every + 1)]
if len(times) != len(expected) or any(abs(a - b) > 1e-12 * max(1.0, b) for a, b in zip(times, expected)):
    sys.exit(f"time values {times} are not the schedule {expected}")
with h5py.File(os.path.join(out, "particles.h5"), "r") as f:
    counts = [f[g]["id"].shape[0] for g in sorted(f)]
for t, count in zip(times, counts):
    UpdatePipeline(time=t, proxy=reader)
    data = servermanager.Fetch(reader)
    if data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    if data.GetNumberOfPoints() != count:
        sys.exit(f"t = {t}: {data.GetNumberOfPoints()} points, particles.h5 has {count}")
    if count and data.GetNumberOfCells() != count:
        sys.exit(f"t = {t}: {data.GetNumberOfCells()} cells (Polyvertex), expected {count}")
    names = {data.GetPointData().GetArrayName(k) for k in range(data.GetPointData().GetNumberOfArrays())}
    missing = {"velocity", "angular_velocity", "radius", "id", "size_class", "material"} - names
    if count and missing:
        sys.exit(f"t = {t}: arrays {sorted(missing)} missing, found {sorted(names)}")
if counts[-1] != summary["particles_final"]:
    sys.exit(f"the last step has {counts[-1]} points, summary.json {summary['particles_final']}")
print(f"paraview check passed: {len(times)} steps, {counts[-1]} points at t = {times[-1]}")
