# Opens .pvd collections in ParaView as a user would and says, per collection, whether every time
# step loads whole: PVDReader, UpdatePipeline at each time step, the fetched data's point count and
# arrays against what the step's .vtp header states. Prints "OK PVD" or "BAD PVD: why" per file.
#
#   pvbatch --force-offscreen-rendering open_in_paraview.py A.pvd B.pvd ...
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from paraview import servermanager
from paraview.simple import Delete, PVDReader


def header(vtp):
    """The point count and point-data array names the .vtp's header states (it precedes the data)."""
    with open(vtp, "rb") as f:
        head = f.read(1 << 16).decode("latin-1")
    points = re.search(r'NumberOfPoints="(\d+)"', head)
    return (int(points.group(1)) if points else -1), re.findall(r'<DataArray[^>]*Name="([^"]+)"', head.split("<Points>")[0])


def problem(pvd):
    steps = [(float(s.get("timestep")), s.get("file")) for s in ET.parse(pvd).getroot().iter("DataSet")]
    reader = PVDReader(FileName=str(pvd))
    try:
        values = reader.TimestepValues
        times = list(values) if hasattr(values, "__len__") else [values]
        if len(times) != len(steps):
            return "ParaView sees %d time steps, the collection lists %d" % (len(times), len(steps))
        for t, (listed, name) in zip(times, steps):
            points, arrays = header(pvd.parent / name)
            reader.UpdatePipeline(t)
            data = servermanager.Fetch(reader)
            if data.IsA("vtkMultiBlockDataSet"):
                data = data.GetBlock(0)
            if data is None or points <= 0 or data.GetNumberOfPoints() != points:
                got = data.GetNumberOfPoints() if data is not None else 0
                return "t = %g (%s): %d points loaded, the file states %d" % (t, name, got, points)
            for a in arrays:
                arr = data.GetPointData().GetArray(a)
                if arr is None or arr.GetNumberOfTuples() != points:
                    return "t = %g (%s): array %s not loaded whole" % (t, name, a)
        return ""
    finally:
        Delete(reader)


for arg in sys.argv[1:]:
    pvd = Path(arg)
    try:
        why = problem(pvd)
    except Exception as e:  # a collection ParaView cannot open at all
        why = "%s: %s" % (type(e).__name__, e)
    print(("BAD %s: %s" % (arg, why)) if why else ("OK %s" % arg), flush=True)
