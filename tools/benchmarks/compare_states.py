#!/usr/bin/python3
"""Compares the final states of two runs of one deck (two builds, or two thread counts).

    /usr/bin/python3 tools/benchmarks/compare_states.py RUN_A RUN_B [--spacing M]

Each RUN is an output directory with history.csv and a vtk.pvd series. Prints, for the last frame
of each, the largest position difference (in units of the spacing, if given), the largest velocity
and density differences relative to their largest magnitude, and the relative differences of the
history's last row. Particles are matched by id.
"""
import argparse
import csv
import pathlib
import re
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def last_frame(run):
    text = (run / "vtk.pvd").read_text()
    files = re.findall(r'file="([^"]+)"', text)
    if not files:
        sys.exit(f"{run}/vtk.pvd lists no frame")
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(run / files[-1]))
    reader.Update()
    data = reader.GetOutput()
    points = vtk_to_numpy(data.GetPoints().GetData())
    arrays = {data.GetPointData().GetArrayName(k): vtk_to_numpy(data.GetPointData().GetArray(k))
              for k in range(data.GetPointData().GetNumberOfArrays())}
    order = np.argsort(arrays["id"])
    return points[order], {name: values[order] for name, values in arrays.items()}


def last_row(run):
    with open(run / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return rows[-1]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("a", type=pathlib.Path)
    parser.add_argument("b", type=pathlib.Path)
    parser.add_argument("--spacing", type=float, help="the lattice spacing (m), to give positions in its units")
    args = parser.parse_args()
    xa, fa = last_frame(args.a)
    xb, fb = last_frame(args.b)
    if len(xa) != len(xb) or not np.array_equal(fa["id"], fb["id"]):
        sys.exit(f"the runs end with different particles: {len(xa)} and {len(xb)}")
    dx = np.max(np.linalg.norm(xa - xb, axis=1))
    unit = f" = {dx / args.spacing:.3g} spacings" if args.spacing else ""
    print(f"particles: {len(xa)}; largest position difference {dx:.3g} m{unit}")
    for name in ("velocity", "density", "von_mises", "internal_energy"):
        if name in fa and name in fb:
            a, b = fa[name].reshape(len(xa), -1), fb[name].reshape(len(xb), -1)
            scale = np.max(np.abs(a))
            diff = np.max(np.abs(a - b))
            print(f"{name}: largest difference {diff:.3g}, {diff / scale if scale else 0:.3g} of its largest magnitude")
    ra, rb = last_row(args.a), last_row(args.b)
    for key in ra:
        if key in ("time", "step", "particles"):
            continue
        a, b = float(ra[key]), float(rb[key])
        scale = max(abs(a), abs(b))
        print(f"history {key}: {a:.10g} and {b:.10g}, relative difference {abs(a - b) / scale if scale else 0:.3g}")


if __name__ == "__main__":
    main()
