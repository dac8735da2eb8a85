#!/usr/bin/python3
"""The notched specimen's runs against the finite-element reference (decks/notched/fe-reference).

usage: notched_compare.py STUDY_DIR [--fe DIR]

For every case of an `adaptsph study decks/notched/notched.study` (STUDY_DIR/study.csv gives the
cases, their wall time and particles): sigma_yy and von Mises along the ligament row, over the
net-section stress sigma_net = F / 7.4 mm, against the elastic FE solution at the same positions
(the FE ligament interpolated at each particle's x; the field is linear in the load, so the ratios
do not depend on it). Writes STUDY_DIR/notched-compare.csv and notched-compare.png:
  root_x_mm       where the ligament row's first particle sits (the root is at 1.3 mm)
  Kt_root         sigma_yy / sigma_net at that particle; Kt_fe_there the FE value at the same x
  root_error      |Kt_root - Kt_fe_there| / Kt_fe_there
  ligament_error  RMS over the row of (sigma_yy / sigma_net - FE) / Kt_fe (the FE root value)
  vm_ligament_error  the same for von Mises
  sigma_net_error  the net-section stress against FE's at the same grip displacement (stiffness)
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import notched_profile  # noqa: E402

FE_DEFAULT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "decks", "notched",
                          "fe-reference", "elastic")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fe_reference(directory):
    rows = read_csv(os.path.join(directory, "ligament.csv"))
    summary = {r["key"]: r["value"] for r in read_csv(os.path.join(directory, "summary.csv"))}
    s_net = float(summary["sigma_net"])
    x = [float(r["x_mm"]) for r in rows]
    syy = [float(r["sigma_yy_MPa"]) / s_net for r in rows]
    vm = [float(r["von_mises_MPa"]) / s_net for r in rows]
    # per unit grip displacement, to compare stiffness (MPa per mm)
    net_per_delta = s_net / float(summary["delta"])
    return x, syy, vm, float(summary["Kt"]), net_per_delta


def interpolate(xs, ys, x):
    """Linear in x; the FE ligament runs from the root (1.3 mm) to the centre line (5 mm), and the
    field is symmetric about the centre line, so x beyond 5 mm is mirrored."""
    if x > 5.0:
        x = 10.0 - x
    x = min(max(x, xs[0]), xs[-1])
    for i in range(1, len(xs)):
        if xs[i] >= x:
            w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]) if xs[i] > xs[i - 1] else 0.0
            return (1 - w) * ys[i - 1] + w * ys[i]
    return ys[-1]


def compare(case_output, fe, stretch_mm):
    fx, fsyy, fvm, kt_fe, net_per_delta = fe
    x, vm, syy = notched_profile.ligament_profile(case_output)
    s_net = notched_profile.net_stress(case_output)
    x_mm = x * 1e3
    e_syy = [syy[i] / s_net - interpolate(fx, fsyy, x_mm[i]) for i in range(len(x))]
    e_vm = [vm[i] / s_net - interpolate(fx, fvm, x_mm[i]) for i in range(len(x))]
    kt_root = syy[0] / s_net
    kt_there = interpolate(fx, fsyy, x_mm[0])
    return {
        "root_x_mm": x_mm[0],
        "Kt_root": kt_root,
        "Kt_fe_there": kt_there,
        "root_error": abs(kt_root - kt_there) / kt_there,
        "ligament_error": math.sqrt(sum(e * e for e in e_syy) / len(e_syy)) / kt_fe,
        "vm_ligament_error": math.sqrt(sum(e * e for e in e_vm) / len(e_vm)) / kt_fe,
        "sigma_net_error": abs(s_net / 1e6 - net_per_delta * stretch_mm) / (net_per_delta * stretch_mm),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--fe", default=FE_DEFAULT)
    ap.add_argument("--stretch-mm", type=float, default=0.01, help="the grip displacement of the runs")
    a = ap.parse_args()
    fe = fe_reference(a.fe)
    cases = read_csv(os.path.join(a.study, "study.csv"))
    out = []
    for c in cases:
        directory = os.path.join(a.study, "cases", c["case"].replace("/", "."), "output")
        if c["status"] != "finished" or not os.path.isdir(directory):
            continue
        r = compare(directory, fe, a.stretch_mm)
        r.update({"case": c["case"], "kind": c["kind"], "particles": c["particles_final"], "wall_s": c["wall_s"],
                  "particle_steps": c["particle_steps"]})
        out.append(r)
    keys = ["case", "kind", "particles", "wall_s", "particle_steps", "root_x_mm", "Kt_root", "Kt_fe_there",
            "root_error", "ligament_error", "vm_ligament_error", "sigma_net_error"]
    path = os.path.join(a.study, "notched-compare.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in out:
            w.writerow({k: (f"{r[k]:.5g}" if isinstance(r[k], float) else r[k]) for k in keys})
    print(f"FE: Kt = {fe[3]:.4f}")
    for r in out:
        print(f"{r['case']:28s} {r['particles']:>6s} particles {float(r['wall_s']):7.1f} s  root at "
              f"{r['root_x_mm']:.3f} mm: Kt {r['Kt_root']:.3f} (FE there {r['Kt_fe_there']:.3f}, "
              f"{100 * r['root_error']:.1f} %), ligament {100 * r['ligament_error']:.2f} %, "
              f"von Mises {100 * r['vm_ligament_error']:.2f} %, sigma_net {100 * r['sigma_net_error']:.2f} %")
    print("wrote", path)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no picture: matplotlib is missing")
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, cost, label in ((axes[0], "wall_s", "wall time [s]"), (axes[1], "particles", "particles")):
        uni = sorted((float(r[cost]), r["ligament_error"]) for r in out if r["kind"] == "uniform")
        ax.plot([u[0] for u in uni], [u[1] for u in uni], "o-", label="uniform")
        for r in out:
            if r["kind"] != "uniform":
                ax.plot(float(r[cost]), r["ligament_error"], "s", label=r["case"])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("sigma_yy error along the ligament (RMS / Kt_FE)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("notched specimen: error against the CalculiX reference")
    fig.tight_layout()
    png = os.path.join(a.study, "notched-compare.png")
    fig.savefig(png, dpi=110)
    print("wrote", png)


if __name__ == "__main__":
    main()
