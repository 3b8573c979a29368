#!/usr/bin/env python3
"""Markdown table of docs/bench/protocol.csv: per noise, m and strategy, the median time and
nodes, the median per-instance paper/default time ratio, runs over 1 s, runs stopped by the limit,
statuses and enclosures.

    /usr/bin/python3 docs/bench/summary.py docs/bench/protocol.csv
"""
import csv
import statistics
import sys
from collections import defaultdict


def main(path):
    rows = list(csv.DictReader(open(path, newline="")))
    by = defaultdict(dict)  # (noise, m) -> strategy -> list of rows, in run order
    for r in rows:
        by[(r["noise"], int(r["m"]))].setdefault(r["strategy"], []).append(r)
    print("| data | m | runs | default: median time | median nodes | over 1 s | stopped | UNIQUE / AMBIGUOUS "
          "| paper: median time | median nodes | stopped | paper/default (median per instance) | enclosed |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (noise, m), strategies in sorted(by.items()):
        d, p = strategies.get("default", []), strategies.get("paper", [])
        seconds = [float(r["seconds"]) for r in d]
        status = defaultdict(int)
        for r in d:
            status[r["status"]] += 1
        ratios = [float(b["seconds"]) / float(a["seconds"]) for a, b in zip(d, p) if a["run"] == b["run"]]
        enclosed = sum(int(r["enclosed"]) for r in d + p)

        def ms(values):
            v = statistics.median(values)
            return f"{v * 1000:.0f} ms" if v < 1 else f"{v:.2f} s"

        print(f"| {noise} | {m} | {len(d)} | {ms(seconds)} | {int(statistics.median(int(r['nodes']) for r in d)):,} "
              f"| {sum(s > 1 for s in seconds)} | {status['INCOMPLETE']} | {status['UNIQUE']} / {status['AMBIGUOUS']} "
              f"| {ms([float(r['seconds']) for r in p]) if p else '-'} "
              f"| {int(statistics.median(int(r['nodes']) for r in p)):,} " if p else "| - ", end="")
        if p:
            print(f"| {sum(r['status'] == 'INCOMPLETE' for r in p)} | {statistics.median(ratios):.2f} "
                  f"| {enclosed} of {len(d) + len(p)} |")
        else:
            print(f"| - | - | {enclosed} of {len(d)} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/bench/protocol.csv")
