#!/usr/bin/env python3
"""Plots of docs/bench/*.csv, as the paper's Figs. 2-4 (python3-matplotlib from Debian).

    /usr/bin/python3 docs/bench/plot.py docs/bench   (Debian's python3 with python3-matplotlib)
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


def main(folder):
    protocol = rows(f"{folder}/protocol.csv")
    # Fig. 2: cumulative distribution of nodes per m (exact data).
    for noise in ("exact", "jitter"):
        fig, ax = plt.subplots(figsize=(8, 4.5))
        by = defaultdict(list)
        for r in protocol:
            if r["noise"] == noise:
                by[(r["strategy"], int(r["m"]))].append(int(r["nodes"]))
        for (strategy, m), nodes in sorted(by.items()):
            nodes.sort()
            ax.step(nodes, [(k + 1) / len(nodes) for k in range(len(nodes))],
                    label=f"{strategy} m={m}", linestyle="-" if strategy == "default" else "--")
        ax.set_xscale("log")
        ax.set_xlabel("nodes")
        ax.set_ylabel("fraction of runs")
        ax.set_title(f"Cumulative distribution of nodes ({noise})")
        ax.legend(fontsize=7, ncol=2, bbox_to_anchor=(1.02, 1), loc="upper left")
        fig.tight_layout()
        fig.savefig(f"{folder}/nodes_cdf_{noise}.png", dpi=120)
    # Fig. 3: nodes against the minimal receiver distance.
    fig, ax = plt.subplots(figsize=(6, 4))
    for strategy, marker in (("default", "o"), ("paper", "x")):
        pts = [(float(r["min_receiver_distance"]), int(r["nodes"])) for r in protocol
               if r["strategy"] == strategy and r["noise"] == "exact"]
        if pts:
            ax.scatter(*zip(*pts), marker=marker, label=strategy, s=12)
    ax.set_yscale("log")
    ax.set_xlabel("minimal receiver distance")
    ax.set_ylabel("nodes")
    ax.set_title("Nodes against minimal receiver distance (exact)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/nodes_vs_distance.png", dpi=120)
    # Fig. 4: time against precision.
    try:
        precision = rows(f"{folder}/precision.csv")
    except FileNotFoundError:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for strategy in ("default", "bisect", "paper"):
        pts = [(int(r["depth"]), float(r["seconds"])) for r in precision
               if r["strategy"] == strategy and r["status"] != "INCOMPLETE"]
        if pts:
            ax.plot(*zip(*pts), marker="o", label=strategy)
    ax.set_yscale("log")
    ax.set_xlabel("recursion level delta (width = 2^(1/2 - delta))")
    ax.set_ylabel("seconds")
    ax.set_title("Time against precision (4 receivers, 20 signals)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/time_vs_precision.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/bench")
