#!/usr/bin/env python3
"""Plots of docs/far_field/*.csv, as Figs. 1-4 of Kuang, Ask, Burgess & Astrom.

    /usr/bin/python3 docs/far_field/plot.py docs/far_field   (Debian's python3-matplotlib)
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fig1(folder):
    data = [r for r in rows(f"{folder}/minimal.csv")]
    d = [float(r["distance"]) for r in data]
    failed = [100.0 * (int(r["trials"]) - int(r["solved"])) / int(r["trials"]) for r in data]
    error = [float(r["mean_error"]) for r in data]
    fig, ax = plt.subplots(figsize=(6.5, 4))
    ax.bar(range(len(d)), failed, color="lightgray", label="failure rate (B not positive definite)")
    ax.set_ylabel("failure rate (%)")
    ax.set_xticks(range(len(d)), [f"{x:g}" for x in d], rotation=45)
    ax.set_xlabel("relative distance (sphere radius / tetrahedron edge)")
    ax2 = ax.twinx()
    ax2.semilogy(range(len(d)), error, "o-", color="C0", label="mean position error")
    ax2.set_ylabel("mean position error")
    ax.set_title("Fig. 1: minimal solver (4 receivers, 6 senders)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{folder}/fig1_minimal.png", dpi=120)


def fig2(folder):
    data = rows(f"{folder}/sizes.csv") + [dict(r, reduction="first") for r in rows(f"{folder}/minimal.csv")]
    by = defaultdict(list)
    for r in data:
        by[(int(r["receivers"]), int(r["senders"]), r["reduction"])].append(r)
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(11, 4))
    for k, ((n, m, red), rs) in enumerate(sorted(by.items())):
        rs.sort(key=lambda r: float(r["distance"]))
        d = [float(r["distance"]) for r in rs]
        color = f"C{sorted({(a, b) for a, b, _ in by}).index((n, m))}"
        style = "-" if red == "first" else "--"
        ax.loglog(d, [float(r["mean_error"]) for r in rs], style, color=color,
                  label=f"r{n}-s{m}" + (" (centroid)" if red == "centroid" else ""))
        fail = [100.0 * (int(r["trials"]) - int(r["solved"])) / int(r["trials"]) for r in rs]
        if red == "first":
            axf.semilogx(d, fail, "o-", color=color, label=f"r{n}-s{m}")
    ax.set_xlabel("relative distance")
    ax.set_ylabel("mean position error")
    ax.set_title("Fig. 2: initializer, non-minimal sizes")
    ax.legend(fontsize=7, ncol=2)
    axf.set_xlabel("relative distance")
    axf.set_ylabel("B not positive definite (%)")
    axf.set_title("failure rate of the plain factorization")
    axf.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{folder}/fig2_sizes.png", dpi=120)


def fig3(folder):
    data = rows(f"{folder}/convergence.csv")
    by = defaultdict(list)
    for r in data:
        by[r["method"]].append(r)
    fig, (ax, axc) = plt.subplots(1, 2, figsize=(11, 4))
    for method, rs in sorted(by.items()):
        its = [int(r["iteration"]) for r in rs]
        ax.plot(its, [float(r["median_error"]) for r in rs], label=method)
        axc.semilogy(its, [max(float(r["median_cost_excess"]), 1e-16) for r in rs], label=method)
    ax.set_xlabel("iteration")
    ax.set_ylabel("median position error")
    ax.set_title("Fig. 3: m = k = 10, sigma = 0.1")
    ax.legend()
    axc.set_xlabel("iteration")
    axc.set_ylabel("median (cost - lowest) / lowest")
    axc.set_title("cost above the lowest any method reached")
    axc.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/fig3_convergence.png", dpi=120)


def fig4(folder):
    data = rows(f"{folder}/noise.csv")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, distance in zip(axes, ("1e+07", "100")):
        rs = [r for r in data if r["distance"] == distance and float(r["sigma"]) > 0]
        s = [float(r["sigma"]) for r in rs]
        for key, label in (("init_first_median", "initializer (paper's reduction)"),
                           ("init_centroid_median", "initializer (centroid)"), ("lm_median", "LM")):
            ax.loglog(s, [float(r[key]) for r in rs], "o-", label=label)
        axf = ax.twinx()
        axf.bar(range(0), [])
        axf.semilogx(s, [100.0 * int(r["init_failed"]) / int(r["trials"]) for r in rs], "k:", label="failure rate")
        axf.set_ylabel("B not positive definite (%)")
        ax.set_xlabel("noise sigma")
        ax.set_ylabel("median position error")
        ax.set_title(f"Fig. 4: 5 receivers, 10 senders, distance {float(distance):g}")
        ax.legend(fontsize=7, loc="upper left")
        axf.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(f"{folder}/fig4_noise.png", dpi=120)


def main(folder):
    fig1(folder)
    fig2(folder)
    fig3(folder)
    fig4(folder)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/far_field")
