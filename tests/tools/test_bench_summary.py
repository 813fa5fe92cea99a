#!/usr/bin/env python3
"""tools/bench_summary.py: the side-by-side table and the --spread summary of repeated runs.

Usage: test_bench_summary.py PATH/TO/bench_summary.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SUMMARY = None


def figure(case, value, **extra):
    record = {"bench": "bvh", "case": case, "n": 1000, "device": "dev", "metric": "x", "value": value}
    record.update(extra)
    return record


def write_run(directory, name, figures):
    path = os.path.join(directory, name)
    with open(path, "w") as f:
        f.write('{"bench": "bvh", "device": "dev", "header": true}\n')  # a header line: no metric
        f.write("a line that is not JSON\n")
        for fig in figures:
            f.write(json.dumps(fig) + "\n")
    return path


def run(*args):
    result = subprocess.run([sys.executable, SUMMARY, *args], capture_output=True, text=True)
    return result.returncode, result.stdout


def rows(stdout):
    lines = stdout.strip().splitlines()
    return [line.split() for line in lines[1:]]


class BenchSummaryTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        d = self.dir.name
        self.runs = [
            write_run(d, "r1.jsonl", [figure("paired", 0.8),
                                      figure("sah", 110.0, baseline="embree-low", baseline_value=100.0, ratio=1.1)]),
            write_run(d, "r2.jsonl", [figure("paired", 1.02),
                                      figure("sah", 90.0, baseline="embree-low", baseline_value=100.0, ratio=0.9)]),
            write_run(d, "r3.jsonl", [figure("paired", 0.95)]),
        ]

    def tearDown(self):
        self.dir.cleanup()

    def test_spread_gives_runs_median_min_and_max_per_figure(self):
        code, out = run("--spread", *self.runs)
        self.assertEqual(code, 0)
        table = {r[1]: r for r in rows(out)}
        paired = table["paired"]
        # bench case n metric runs value-median value-min value-max (no baseline, no ratio)
        self.assertEqual(paired[4:8], ["3", "0.95", "0.8", "1.02"])
        sah = table["sah"]
        # bench case n metric baseline runs value median/min/max, ratio median/min/max
        self.assertEqual(sah[4:12], ["embree-low", "2", "100", "90", "110", "1.000", "0.900", "1.100"])

    def test_side_by_side_has_a_column_group_per_file(self):
        code, out = run(*self.runs[:2])
        self.assertEqual(code, 0)
        header = out.splitlines()[0]
        self.assertEqual(header.count("value [dev]"), 2)
        table = {r[1]: r for r in rows(out)}
        self.assertEqual(table["sah"][5:], ["110", "100", "1.100", "90", "100", "0.900"])

    def test_csv_has_the_printed_rows(self):
        csv_path = os.path.join(self.dir.name, "out.csv")
        code, _ = run("--spread", "--csv", csv_path, *self.runs)
        self.assertEqual(code, 0)
        with open(csv_path) as f:
            lines = f.read().strip().splitlines()
        self.assertEqual(len(lines), 3)  # header, paired, sah
        self.assertTrue(lines[0].startswith("bench,case,n,metric,baseline,runs"))

    def test_no_file_is_a_usage_error(self):
        code, _ = run("--spread")
        self.assertEqual(code, 2)


if __name__ == "__main__":
    SUMMARY = sys.argv.pop(1)
    unittest.main()
