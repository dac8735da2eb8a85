#!/usr/bin/python3
"""The stress along the ligament of the notched specimen (decks/notched/notched.deck) at the end of
a run: von Mises and sigma_yy = S_yy - p of the particle row nearest y = L/2, from the last particle
file; the peak at the notch roots and the net-section stress from the history.

usage: notched_profile.py OUTPUT_DIR [--csv FILE]
"""
import argparse
import csv
import glob
import os

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

W, L, R_NOTCH, OFFSET = 10e-3, 13.4e-3, 1.5e-3, 0.2e-3
LIGAMENT = W - 2 * (R_NOTCH - OFFSET)  # 7.4 mm


def last_particles(directory):
    files = sorted(glob.glob(os.path.join(directory, "particles_*.vtp")))
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(files[-1])
    reader.Update()
    out = reader.GetOutput()
    data = {"position": vtk_to_numpy(out.GetPoints().GetData())}
    pd = out.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        data[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    return data


def net_stress(directory):
    with open(os.path.join(directory, "history.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return abs(float(rows[-1]["Conditions/fixed_grip/force_y"])) / LIGAMENT


def ligament_profile(directory):
    d = last_particles(directory)
    y = d["position"][:, 1]
    spacing = (d["mass"] / d["density"]) ** 0.5
    row = abs(y - L / 2) < 0.5 * spacing
    x = d["position"][row, 0]
    vm = d["von_mises"][row]
    sigma_yy = None
    if "stress" in d:
        s = d["stress"][row]
        # 2D tensors are written as 9 components (row-major 3x3) or 4 (2x2)
        syy = s[:, 4] if s.shape[1] == 9 else s[:, 3]
        sigma_yy = syy - d["pressure"][row]
    order = x.argsort()
    return x[order], vm[order], (sigma_yy[order] if sigma_yy is not None else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output")
    ap.add_argument("--csv")
    a = ap.parse_args()
    x, vm, syy = ligament_profile(a.output)
    s_net = net_stress(a.output)
    print(f"net-section stress {s_net / 1e6:.1f} MPa; ligament row: {len(x)} particles")
    print(f"peak von Mises {vm.max() / 1e6:.1f} MPa ({vm.max() / s_net:.3f} sigma_net)")
    if syy is not None:
        print(f"peak sigma_yy {syy.max() / 1e6:.1f} MPa (Kt = {syy.max() / s_net:.3f})")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["x_mm", "von_mises_MPa", "sigma_yy_MPa"])
            for i in range(len(x)):
                w.writerow([x[i] * 1e3, vm[i] / 1e6, "" if syy is None else syy[i] / 1e6])


if __name__ == "__main__":
    main()
