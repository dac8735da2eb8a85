#!/usr/bin/python3
"""The notched specimen's runs against the finite-element reference (decks/notched/fe-reference).

usage: notched_compare.py STUDY_DIR [--fe DIR] [--check]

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
  Kt              the peak sigma_yy / sigma_net along the row (the net-section stress
                  concentration factor); Kt_error against FE's Kt (its root value)
  Kvm             the peak von Mises / sigma_net along the row; Kvm_error against FE's
  sigma_net_error  the net-section stress against FE's at the same grip displacement (stiffness)

--check: exit 1 unless every adaptive case is within the tolerances below of FE and at least as
close to FE as the uniform case on its parent lattice (the same spacing): Kt and Kvm within
TOLERANCE_PEAK, the ligament error under TOLERANCE_LIGAMENT.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import notched_profile  # noqa: E402

# Tolerances of --check. They are set from the measured errors of the uniform 0.233 mm lattice
# (Kt 2.4 %, Kvm 2.4 %, ligament 7.1 %), after seeing them: an adaptive run on that lattice must not
# be worse than it, and these bounds leave room for the tie. The FE reference's own error is 0.06 %
# for Kt and 0.1 % for Kvm (decks/notched/fe-reference/README.md).
TOLERANCE_PEAK = 0.05
TOLERANCE_LIGAMENT = 0.08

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
    return x, syy, vm, float(summary["Kt"]), net_per_delta, float(summary["Kvm"])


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
    fx, fsyy, fvm, kt_fe, net_per_delta, kvm_fe = fe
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
        "Kt": max(syy) / s_net,
        "Kt_error": abs(max(syy) / s_net - kt_fe) / kt_fe,
        "Kvm": max(vm) / s_net,
        "Kvm_error": abs(max(vm) / s_net - kvm_fe) / kvm_fe,
        "sigma_net_error": abs(s_net / 1e6 - net_per_delta * stretch_mm) / (net_per_delta * stretch_mm),
    }


def check(results):
    """The failures of --check, printed; 0 when there are none."""
    failures = []
    adaptive = [r for r in results if r["kind"] == "adaptive"]
    if not adaptive:
        failures.append("no adaptive case to check")
    for r in adaptive:
        parents = [u for u in results if u["kind"] == "uniform" and abs(u["spacing_m"] - r["spacing_m"]) < 1e-12]
        if not parents:
            failures.append(f"{r['case']}: no uniform case with its spacing {r['spacing_m']:.4g} m to compare with")
        for key, tolerance in (("Kt_error", TOLERANCE_PEAK), ("Kvm_error", TOLERANCE_PEAK),
                               ("ligament_error", TOLERANCE_LIGAMENT)):
            if not r[key] <= tolerance:
                failures.append(f"{r['case']}: {key} {100 * r[key]:.2f} % is above {100 * tolerance:.0f} %")
            for u in parents:
                if not r[key] <= u[key]:
                    failures.append(f"{r['case']}: {key} {100 * r[key]:.2f} % is worse than the uniform "
                                    f"{u['case']}'s {100 * u[key]:.2f} %")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print(f"check passed: {len(adaptive)} adaptive case(s) within Kt/Kvm {100 * TOLERANCE_PEAK:.0f} % and "
              f"ligament {100 * TOLERANCE_LIGAMENT:.0f} % of FE, and no worse than their uniform lattice")
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--fe", default=FE_DEFAULT)
    ap.add_argument("--stretch-mm", type=float, default=0.01, help="the grip displacement of the runs")
    ap.add_argument("--check", action="store_true", help="exit 1 unless the adaptive cases pass (see above)")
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
                  "particle_steps": c["particle_steps"], "spacing_m": float(c["spacing_m"])})
        out.append(r)
    keys = ["case", "kind", "particles", "wall_s", "particle_steps", "root_x_mm", "Kt_root", "Kt_fe_there",
            "root_error", "ligament_error", "vm_ligament_error", "Kt", "Kt_error", "Kvm", "Kvm_error",
            "sigma_net_error"]
    path = os.path.join(a.study, "notched-compare.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in out:
            w.writerow({k: (f"{r[k]:.5g}" if isinstance(r[k], float) else r[k]) for k in keys})
    print(f"FE: Kt = {fe[3]:.4f}, Kvm = {fe[5]:.4f}")
    for r in out:
        print(f"{r['case']:28s} {r['particles']:>6s} particles {float(r['wall_s']):7.1f} s  Kt {r['Kt']:.3f} "
              f"({100 * r['Kt_error']:.1f} %), Kvm {r['Kvm']:.3f} ({100 * r['Kvm_error']:.1f} %); first particle at "
              f"{r['root_x_mm']:.3f} mm: {r['Kt_root']:.3f} (FE there {r['Kt_fe_there']:.3f}, "
              f"{100 * r['root_error']:.1f} %); ligament {100 * r['ligament_error']:.2f} %, "
              f"von Mises {100 * r['vm_ligament_error']:.2f} %, sigma_net {100 * r['sigma_net_error']:.2f} %")
    print("wrote", path)
    if a.check:
        sys.exit(check(out))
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
