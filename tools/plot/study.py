#!/usr/bin/python3
"""The plots of an `adaptsph study` (docs/study.md), from its study.csv and references.csv.

usage: study.py STUDY_DIR        writes STUDY_DIR/plots/<quantity>-cost.png and -convergence.png

<quantity>-cost.png: the error against wall time and against particle-steps (log-log), the uniform
sweep as a line, the adaptive cases as points, the Pareto front (no other case is both cheaper and
more accurate) circled. <quantity>-convergence.png: the quantity against the spacing, with the
reference and its uncertainty.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        v = float(text)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pareto(points):
    """The points no other point beats in both cost and error (cost, error, label)."""
    front = []
    for p in sorted(points):
        if not front or p[1] < front[-1][1]:
            front.append(p)
    return front


def cost_plot(name, unit, relative, cases, out):
    rows = [c for c in cases if number(c[name + " error"]) is not None]
    if not rows:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    label = f"{name} error" + (" (relative)" if relative else f" [{unit}]")
    for ax, cost, xlabel in ((axes[0], "wall_s", "wall time [s]"), (axes[1], "particle_steps", "particle-steps")):
        every = []
        uniform = sorted((number(c[cost]), number(c[name + " error"]), c["case"]) for c in rows if c["kind"] == "uniform")
        uniform = [u for u in uniform if u[0] and u[1] is not None]
        if uniform:
            ax.plot([u[0] for u in uniform], [u[1] for u in uniform], "o-", color="tab:blue", label="uniform")
            every += uniform
        adaptive = [(number(c[cost]), number(c[name + " error"]), c["case"]) for c in rows if c["kind"] != "uniform"]
        adaptive = [a for a in adaptive if a[0] and a[1] is not None]
        if adaptive:
            ax.plot([a[0] for a in adaptive], [a[1] for a in adaptive], "s", color="tab:red", label="adaptive")
            every += adaptive
        for x, y, text in every:
            ax.annotate(text.split("/", 1)[-1], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
        front = pareto([p for p in every if p[1] > 0])
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], "o", ms=13, mfc="none", color="black",
                    label="Pareto front")
        ax.set_xscale("log")
        if all(p[1] > 0 for p in every):
            ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{name}: error against cost")
    fig.tight_layout()
    path = os.path.join(out, f"{name}-cost.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def convergence_plot(name, unit, ref, cases, out):
    column = f"{name} [{unit}]"
    rows = [c for c in cases if number(c.get(column)) is not None and number(c["spacing_m"])]
    if not rows:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.2))
    uniform = sorted((number(c["spacing_m"]) * 1e3, number(c[column])) for c in rows if c["kind"] == "uniform")
    if uniform:
        ax.plot([u[0] for u in uniform], [u[1] for u in uniform], "o-", color="tab:blue", label="uniform")
    adaptive = [(number(c["spacing_m"]) * 1e3, number(c[column]), c["case"]) for c in rows if c["kind"] != "uniform"]
    if adaptive:
        ax.plot([a[0] for a in adaptive], [a[1] for a in adaptive], "s", color="tab:red",
                label="adaptive (at its base spacing)")
    value, uncertainty = number(ref.get("reference")), number(ref.get("uncertainty"))
    if value is not None:
        ax.axhline(value, color="black", lw=1, label=f"reference ({ref['source']})")
        if uncertainty:
            ax.axhspan(value - uncertainty, value + uncertainty, color="grey", alpha=0.2, label="its uncertainty")
    ax.set_xscale("log")
    ax.set_xlabel("spacing [mm]")
    ax.set_ylabel(column)
    order = number(ref.get("order"))
    ax.set_title(f"{name}: convergence" + (f" (observed order {order:.2f})" if order else ""))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, f"{name}-convergence.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    directory = sys.argv[1]
    cases = read(os.path.join(directory, "study.csv"))
    references = read(os.path.join(directory, "references.csv"))
    out = os.path.join(directory, "plots")
    os.makedirs(out, exist_ok=True)
    written = []
    for ref in references:
        name, unit = ref["quantity"], ref["unit"]
        written.append(cost_plot(name, unit, ref["error"] == "relative", cases, out))
        written.append(convergence_plot(name, unit, ref, cases, out))
    for path in written:
        if path:
            print("wrote", path)


if __name__ == "__main__":
    main()
