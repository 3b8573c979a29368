#!/usr/bin/env python3
"""Plots of docs/minimal/*.csv (Ask, Kuang & Astrom, section 6.1 and Fig. 2).

    /usr/bin/python3 docs/minimal/plot.py docs/minimal   (Debian's python3-matplotlib)
"""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(folder):
    by = defaultdict(list)
    for r in rows(f"{folder}/stability.csv"):
        e = float(r["error"])
        by[r["case"]].append(math.log10(e) if math.isfinite(e) and e > 0 else 1.0)
    fig, ax = plt.subplots(figsize=(7, 4))
    bins = [x / 4 for x in range(-64, 5)]
    for name, values in sorted(by.items()):
        ax.hist(values, bins=bins, histtype="step", label=name.replace("tdoa_", ""))
    ax.set_xlabel("log10 RMS position error (no noise; 1 = no solution)")
    ax.set_ylabel("instances of 1000")
    ax.set_title("Numerical stability of the minimal solvers")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{folder}/stability.png", dpi=120)

    noise = defaultdict(list)
    for r in rows(f"{folder}/noise.csv"):
        noise[r["case"]].append(r)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for ax, column, title in ((axes[0], "mean_error", "mean (as the paper's Fig. 2)"),
                              (axes[1], "median_error", "median")):
        for name, rs in sorted(noise.items()):
            pts = [(float(r["sigma"]), float(r[column])) for r in rs if r[column] not in ("nan", "")]
            pts = [(s, e) for s, e in pts if math.isfinite(e) and e > 0]
            if pts:
                ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name.replace("tdoa_", ""))
        ax.set_xlabel("Gaussian noise sigma on f (sensors in the unit cube)")
        ax.set_title(f"{title} error, 200 instances per point")
    axes[0].set_ylabel("RMS position error (solved instances)")
    axes[1].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(f"{folder}/noise.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/minimal")
