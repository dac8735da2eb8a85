#!/usr/bin/python3
"""The stability suite's maps (docs/stability.md) from the rows tests/extremes writes:

    ADAPTSPH_EXTREMES=long ADAPTSPH_EXTREMES_CSV=extremes.csv build/tests/extremes/extremes_tests
    /usr/bin/python3 tools/plot/stability_map.py extremes.csv docs/images

stability-map-free-block.png: the free block's largest energy error over (h/dx, CFL factor), one
panel per kernel, each cell marked with its outcome; stability-map-strip.png: the outcome of the
tensile strip to 30 % on the same grid.
"""
import csv
import math
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KERNELS = ["cubic_spline", "wendland_c2", "wendland_c4", "gaussian"]
MARK = {"stable": "", "refused": "R", "stopped": "S", "wrong": "X"}


def cells(rows, prefix):
    """(kernel, h, cfl) -> row for the map rows whose case starts with prefix."""
    out = {}
    for r in rows:
        if r["axis"] != "map":
            continue
        m = re.fullmatch(prefix + r"(\w+) h/dx=([\d.]+) cfl=([\d.]+)", r["case"])
        if m:
            out[(m.group(1), float(m.group(2)), float(m.group(3)))] = r
    return out


def draw(grid, title, path, value, colour=True):
    hs = sorted({k[1] for k in grid})
    cfls = sorted({k[2] for k in grid})
    fig, axes = plt.subplots(1, len(KERNELS), figsize=(4 * len(KERNELS), 3.6), sharey=True)
    image = None
    for ax, kernel in zip(axes, KERNELS):
        z = [[math.nan] * len(hs) for _ in cfls]
        for i, c in enumerate(cfls):
            for j, h in enumerate(hs):
                r = grid.get((kernel, h, c))
                if r is None:
                    continue
                z[i][j] = value(r)
                ax.text(j, i, MARK.get(r["outcome"], "?"), ha="center", va="center", fontsize=12, weight="bold")
        image = ax.imshow(z, origin="lower", cmap="viridis", vmin=-6, vmax=0, aspect="auto")
        ax.set_xticks(range(len(hs)), [f"{h:g}" for h in hs])
        ax.set_yticks(range(len(cfls)), [f"{c:g}" for c in cfls])
        ax.set_xlabel("h / dx")
        ax.set_title(kernel)
    axes[0].set_ylabel("CFL factor")
    if colour:
        fig.colorbar(image, ax=axes, label="log10 largest |E / E0 - 1|")
    fig.suptitle(title + "\n(S stopped, R refused, X wrong; unmarked: stable)", y=1.04)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    print("wrote", path)


def log_error(r):
    try:
        e = float(r["energy_error"])
    except ValueError:
        return math.nan
    return math.log10(max(e, 1e-12)) if math.isfinite(e) else math.nan


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    out = sys.argv[2]
    draw(cells(rows, ""), "free block, 3 wave transits: energy error", f"{out}/stability-map-free-block.png", log_error)
    draw(cells(rows, "strip "), "tensile strip to 30 %: outcome (the grips do work: no energy measure)",
         f"{out}/stability-map-strip.png", lambda r: math.nan, colour=False)


if __name__ == "__main__":
    main()
