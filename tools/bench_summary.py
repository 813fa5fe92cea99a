#!/usr/bin/env python3
"""Prints the figures of one or more rendertool-bench JSON-lines files as a table: per bench and case,
our value, the baseline measured in the same run and the ratio (ours / baseline; above 1 is faster for
a throughput). With several files (e.g. one per device or per commit), each file is a column group,
so sorted vs unsorted, builder vs builder or device vs device sit side by side.

With --spread the files are repeats of one configuration (tools/bench_all.sh --repeat N): each figure
gets one row with the number of runs and the median, minimum and maximum of its value and of its ratio,
which is how far a figure can be trusted on a machine whose speed drifts between runs.

Usage: tools/bench_summary.py RESULTS.jsonl [MORE.jsonl ...] [--spread] [--csv OUT.csv]
"""
import csv
import json
import statistics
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


def spread_table(runs, rows):
    """One row per figure over repeated runs: runs, then median/min/max of the value and of the ratio."""
    header = ["bench", "case", "n", "metric", "baseline", "runs", "value median", "value min", "value max",
              "ratio median", "ratio min", "ratio max"]
    table = [header]
    for k in rows:
        found = [figs[k] for _, figs in runs if k in figs]
        row = list(k) + [str(len(found))]
        for field in ("value", "ratio"):
            values = [f[field] for f in found if field in f]
            if values:
                fmt = "{:.4g}" if field == "value" else "{:.3f}"
                row += [fmt.format(statistics.median(values)), fmt.format(min(values)), fmt.format(max(values))]
            else:
                row += ["", "", ""]
        table.append(row)
    return table


def side_by_side_table(runs, rows):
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
    return table


def main(argv):
    csv_path = None
    if "--csv" in argv:
        i = argv.index("--csv")
        csv_path = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    spread = "--spread" in argv
    argv = [a for a in argv if a != "--spread"]
    if not argv:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    runs = [(path, {key(f): f for f in load(path)}) for path in argv]
    rows = OrderedDict()
    for _, figs in runs:
        for k in figs:
            rows.setdefault(k, None)
    table = spread_table(runs, rows) if spread else side_by_side_table(runs, rows)
    widths = [max(len(str(r[c])) for r in table) for c in range(len(table[0]))]
    for r in table:
        print("  ".join(str(v).ljust(w) for v, w in zip(r, widths)))
    if csv_path:
        with open(csv_path, "w", newline="") as f:
            csv.writer(f).writerows(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
