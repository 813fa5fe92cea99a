#!/usr/bin/env python3
"""Prints the figures of one or more rendertool-bench JSON-lines files as a table: per bench and case,
our value, the baseline measured in the same run and the ratio (ours / baseline; above 1 is faster for
a throughput). With several files (e.g. one per device or per commit), each file is a column group,
so sorted vs unsorted, builder vs builder or device vs device sit side by side.

Usage: tools/bench_summary.py RESULTS.jsonl [MORE.jsonl ...] [--csv OUT.csv]
"""
import csv
import json
import sys
from collections import OrderedDict


def load(path):
    figures = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line.startswith("{"):
                continue
            record = json.loads(line)
            if "metric" in record and "value" in record:
                figures.append(record)
    return figures


def key(fig):
    return (fig.get("bench", ""), fig.get("case", ""), str(fig.get("n", "")), fig.get("metric", ""),
            fig.get("baseline", ""))


def main(argv):
    csv_path = None
    if "--csv" in argv:
        i = argv.index("--csv")
        csv_path = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    if not argv:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    runs = [(path, {key(f): f for f in load(path)}) for path in argv]
    rows = OrderedDict()
    for _, figs in runs:
        for k in figs:
            rows.setdefault(k, None)
    header = ["bench", "case", "n", "metric", "baseline"]
    for path, figs in runs:
        device = next((f.get("device", "") for f in figs.values()), "")
        header += [f"value [{device}]", "baseline_value", "ratio"]
    table = [header]
    for k in rows:
        row = list(k)
        for _, figs in runs:
            f = figs.get(k)
            if f is None:
                row += ["", "", ""]
            else:
                row += [f"{f['value']:.4g}", f"{f['baseline_value']:.4g}" if "baseline_value" in f else "",
                        f"{f['ratio']:.3f}" if "ratio" in f else ""]
        table.append(row)
    widths = [max(len(str(r[c])) for r in table) for c in range(len(header))]
    for r in table:
        print("  ".join(str(v).ljust(w) for v, w in zip(r, widths)))
    if csv_path:
        with open(csv_path, "w", newline="") as f:
            csv.writer(f).writerows(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
