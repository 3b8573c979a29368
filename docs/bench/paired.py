#!/usr/bin/env python3
"""Markdown table of two strategies of one protocol CSV, instance by instance: per noise and m, the
median and geometric mean of the per-instance time ratio A/B, its range, the node ratio, and how
many searches a limit stopped.

    /usr/bin/python3 docs/bench/paired.py docs/bench/order.csv keep-order default
"""
import csv
import math
import statistics
import sys
from collections import defaultdict


def main(path, a, b):
    by = defaultdict(dict)  # (noise, m) -> run -> strategy -> row
    for r in csv.DictReader(open(path, newline="")):
        by[(r["noise"], int(r["m"]))].setdefault(int(r["run"]), {})[r["strategy"]] = r
    print(f"| data | m | instances | time {a}/{b}: median | geometric mean | range | nodes {a}/{b}: median "
          f"| stopped: {a} | {b} |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (noise, m), runs in sorted(by.items()):
        pairs = [(s[a], s[b]) for s in runs.values() if a in s and b in s]
        times = [float(x["seconds"]) / float(y["seconds"]) for x, y in pairs]
        nodes = [int(x["nodes"]) / int(y["nodes"]) for x, y in pairs]
        geo = math.exp(sum(math.log(t) for t in times) / len(times))
        stopped = [sum(r["status"] == "INCOMPLETE" for r in side) for side in zip(*pairs)]
        print(f"| {noise} | {m} | {len(pairs)} | {statistics.median(times):.2f} | {geo:.2f} | "
              f"{min(times):.2f} to {max(times):.2f} | {statistics.median(nodes):.2f} | {stopped[0]} | {stopped[1]} |")


if __name__ == "__main__":
    main(*sys.argv[1:4])
