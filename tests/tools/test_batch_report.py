#!/usr/bin/python3
"""tools/batch/report.py: the report from raw results only, on results written here with known figures:
the sorting break-even per bounce (paired with the unsorted run of each repetition, or against the `off`
cell for a cell without one), the builders' total time and where a slower build pays, the image
checks (SSIM and rendertool-compare's errors when the build's app folder is given), bench tables (among
them rendertool-bench sort's seed experiments, queues, goal and frame figures, in its JSON format), the
conclusions drawn from them, and "not measured" with the reason wherever data is absent. Nothing is rendered.

Usage: test_batch_report.py REPO_ROOT [APP_BUILD_DIR]
"""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

REPO = pathlib.Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
APP = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
sys.path.insert(0, str(REPO / "tools"))
sys.path.insert(0, str(REPO / "tests" / "tools"))

import fake_rendertool  # noqa: E402
from batch import compare, exr, report, runner  # noqa: E402

COMMIT = "abc123"
BASE = {"scene": "scenes/cornell_box.gltf", "bvh": "karras", "sort": "off", "sort_origin_bits": None,
        "resolution": "8x8", "spp": "1", "max_depth": "1", "device": "default"}


def stage(ms, rays=None):
    entry = {"total_ms": ms, "count": 1, "source": "gpu", "depth": 1}
    if rays is not None:
        entry["rays"] = rays
    return entry


def rep(key, cell, groups, stages, image_hash, commit=COMMIT, triangles=32.0, rep_index=0, baseline=None,
        baseline_hash=None):
    """One repetition's record; BASELINE: the stages of the unsorted run paired with it (runner: baseline_flags)."""
    record = {"type": "rep", "key": key, "attempt": key + "a", "kind": "render", "cell": cell, "groups": groups,
              "host": "testhost", "cpu_model": "Test CPU", "rep": rep_index, "time": "2025-01-01T00:00:00+00:00",
              "commit": commit, "device": {"name": "testdevice", "driver_info": "Test 1"}, "options": {},
              "process_wall_ms": 100.0, "wall_ms": 90.0, "gpu_total_ms": 20.0, "stages": stages,
              "counters": {"scene/triangles": triangles, "pt/rays": 1000.0}, "image_sha256": image_hash}
    if baseline is not None:
        record.update(baseline_stages=baseline, baseline_gpu_total_ms=20.0,
                      baseline_image_sha256=image_hash if baseline_hash is None else baseline_hash)
    return record


def frame(build_ms, bounce_extend, sort_ms=None, total_rays=1000, traversal_ms=10.0, pt_ms=15.0):
    stages = {"bvh": stage(build_ms), "pt": stage(pt_ms), "pt/total/extend": stage(traversal_ms, total_rays)}
    for b, ms in enumerate(bounce_extend):
        stages[f"pt/bounce{b}/extend"] = stage(ms, 500)
        if sort_ms is not None and sort_ms[b] is not None:  # None: no sort stage in that bounce
            stages[f"pt/bounce{b}/sort"] = stage(sort_ms[b])
    return stages


def sort_figure(case, metric, value, n=1000, baseline=None, baseline_value=None, note=None):
    """One line of `rendertool-bench sort --json`, as app/bench/bench_common.cpp's Reporter writes it."""
    figure = {"bench": "sort", "case": case, "n": n, "device": "testdevice", "driver": "Test 1", "metric": metric,
              "value": value}
    if baseline:
        figure.update(baseline=baseline, baseline_value=baseline_value, ratio=round(value / baseline_value, 4))
    if note:
        figure["note"] = note
    return figure


def sort_bench_figures():
    """A sort bench on one scene: sorting pays for bounce 1's extension rays (gl 0.7, auto 0.75) and bounce 2's
    (gl 0.9), not for bounce 1's shadow rays (gl 1.3, auto 1.02); the goal is met by gl (0.78), missed by auto."""
    f = sort_figure
    paired = "median of per-run ratios"
    figures = [
        f("room/primary rays", "rays", 1000), f("room/primary chunks", "chunks", 250),
        f("room/primary compression", "rays/chunk", 4), f("room/primary sort/hash", "ms", 0.1),
        f("room/primary sort/compress", "ms", 0.2), f("room/primary sort/sort", "ms", 0.3),
        f("room/primary sort", "ms", 0.6), f("room/primary trace sorted", "ms", 2.0, baseline="unsorted",
                                             baseline_value=2.5),
        f("room/primary trace sorted/unsorted paired", "x", 0.8, note=paired),
        f("room/primary sort+sorted/unsorted paired", "x", 1.04, note="goal <= 0.8 missed"),
        f("room/primary nodes/ray sorted", "nodes", 30, baseline="unsorted", baseline_value=40),
        f("room/primary simd both loops sorted", "%active", 60, baseline="unsorted", baseline_value=45),
        f("room/primary equal-key neighbours", "%", 5, note="queue order; sorted: 70.000000"),
        f("room/soft-shadow x16 rays", "rays", 16000, n=16000),
        f("room/soft-shadow x16 sort", "ms", 1.5, n=16000),
        f("room/soft-shadow x16 sort+sorted/unsorted paired", "x", 0.7, n=16000, note="goal <= 0.8 met"),
    ]
    queues = {("1", "extension", "gl"): (2.5, None, 0.2, 1.2, 2.0, 0.6, 0.7),
              ("1", "extension", "auto"): (2.5, (1, "decided"), 0.2, 1.3, 2.0, 0.65, 0.75),
              ("1", "shadow", "gl"): (3.0, None, 0.3, 1.0, 1.0, 1.0, 1.3),
              ("1", "shadow", "auto"): (None, (0, "decided"), 0.0, 1.02, 1.0, 1.02, 1.02),
              ("2", "extension", "gl"): (2.0, None, 0.1, 0.8, 1.0, 0.8, 0.9),
              ("2", "extension", "auto"): (2.0, (0, "undecided"), 0.0, 0.95, 1.0, 0.95, 0.95)}
    for (bounce, queue, config), (chunk, decision, sort_ms, trace, off, ratio, total) in queues.items():
        case = f"room/bounce{bounce}/{queue} {config}"
        figures.append(f(case + " rays", "rays", 800, n=800))
        if chunk:
            figures.append(f(case + " compression", "rays/chunk", chunk, n=800))
        if decision:
            figures.append(f(case + " decision", "sort=1", decision[0], n=800, note=decision[1]))
        if sort_ms:
            figures.append(f(case + " sort/hash", "ms", sort_ms / 2, n=800))
        figures += [f(case + " sort", "ms", sort_ms, n=800),
                    f(case + " trace", "ms", trace, n=800, baseline="off", baseline_value=off),
                    f(case + " trace/unsorted paired", "x", ratio, n=800, note="median of per-round ratios"),
                    f(case + " sort+trace/unsorted paired", "x", total, n=800,
                      note="goal <= 0.8 met" if total <= 0.8 else "goal <= 0.8 missed")]
    figures += [
        f("room/bounces1-4/extension gl sort+trace/unsorted paired", "x", 0.78, n=3200, note="goal <= 0.8 met"),
        f("room/bounces1-4/extension auto sort+trace/unsorted paired", "x", 0.85, n=3200, note="goal <= 0.8 missed"),
        f("room/frame gl pt/unsorted paired", "x", 0.95, note="whole frame's GPU time against --sort off"),
        f("room/frame auto pt/unsorted paired", "x", 0.97, note="whole frame's GPU time against --sort off"),
        f("room/bounce1/extension queue compression", "rays/chunk", 2.5, n=800),
        f("room/bounce1/extension queue nodes/ray sorted", "nodes", 20, n=800, baseline="unsorted", baseline_value=25),
        f("room/bounce1/extension queue simd both loops sorted", "%active", 70, n=800, baseline="unsorted",
          baseline_value=50),
        f("room/bounce1/extension queue equal-key neighbours", "%", 3, n=800, note="queue order; sorted: 60.000000"),
        f("room/bounce1/extension queue mean key distance", "of range", 0.2, n=800,
          note="queue order; sorted: 0.002000"),
    ]
    return figures


def add_cell(store, key, records, image=None, commit=COMMIT):
    store.add({"key": key, "attempt": key + "a", "status": "done", "error": None, "records": records,
               "image": image, "host": "testhost", "seconds": 1.0}, key, commit)


def exr_bytes(directory, name, values):
    path = os.path.join(directory, name)
    fake_rendertool.write_exr(path, 8, 8, {"R": values, "G": values, "B": values, "A": [1.0] * 64})
    return pathlib.Path(path).read_bytes()


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = pathlib.Path(cls.dir.name)
        store = runner.Store(d / "results")
        flat = exr_bytes(d, "flat.exr", [0.5] * 64)
        ramp = exr_bytes(d, "ramp.exr", [i / 64 for i in range(64)])
        # Builders: karras builds in 1 ms and traces 1000 rays in 10 ms; ploc builds in 11 ms and traces
        # them in 5 ms: ploc's total is lower after (11 - 1) / (10/1000 - 5/1000) = 2000 rays.
        add_cell(store, "karras", [rep("karras", BASE, ["builders", "sorting"], frame(1.0, [2.0, 1.0]), "h1",
                                       rep_index=r) for r in range(2)], flat)
        ploc = dict(BASE, bvh="ploc")
        add_cell(store, "ploc", [rep("ploc", ploc, ["builders"], frame(11.0, [1.0, 1.0], traversal_ms=5.0), "h1")])
        # Sorting: bounce 0 saves 1 ms for 0.5 ms of sorting (pays), bounce 1 saves 0.1 ms for 0.5 (does not).
        morton = dict(BASE, sort="morton", sort_origin_bits="12")
        add_cell(store, "morton", [rep("morton", morton, ["sorting"], frame(1.0, [1.0, 0.9], [0.5, 0.5]), "h1")])
        # The cells below are paired: each repetition carries the unsorted run made just before it.
        unsorted = frame(1.0, [2.0, 1.0])
        # A sort mode whose pixels differ, from the off cell and from its paired runs: never called identical.
        # Its bounce 0 takes (0.1 + 2.0) / 2 = 1.05 and (0.1 + 2.2) / 2 = 1.15 of the paired unsorted time, its
        # frame 16 / 15 and 16.5 / 15.
        gl = dict(BASE, sort="gl")
        add_cell(store, "gl", [rep("gl", gl, ["sorting"], frame(1.0, [2.0, 1.0], [0.1, 0.1], pt_ms=16.0), "h2",
                                   baseline=unsorted, baseline_hash="h1"),
                               rep("gl", gl, ["sorting"], frame(1.0, [2.2, 1.0], [0.1, 0.1], pt_ms=16.5), "h3",
                                   rep_index=1, baseline=unsorted, baseline_hash="h1")], ramp)
        # Sorting from bounce 1: bounce 0 has no sort stage, and its 0.9 (drift) is never counted as sorting that
        # paid; bounce 1 takes (0.1 + 0.5) and (0.1 + 0.6) of 1 ms: it pays, beyond the spread.
        late = dict(BASE, sort="gl", sort_from_bounce="1")
        add_cell(store, "late", [rep("late", late, ["sorting"], frame(1.0, [1.8, ms], [None, 0.1]), "h1", rep_index=r,
                                     baseline=unsorted) for r, ms in enumerate((0.5, 0.6))])
        # auto sorts bounce 0 (0.2 + 1.0) / 2 = 0.6, which would pay, and traces bounce 1 unsorted: neither is
        # counted as sorting that paid. Its frame over the paired runs' 15 ms, 0.987 to 1.04, holds 1 (within
        # the noise of off) and stays below gl's 1.067 to 1.10 (faster than gl beyond the noise).
        auto = dict(BASE, sort="auto")
        add_cell(store, "auto", [rep("auto", auto, ["sorting"], frame(1.0, [1.0, 0.9], [0.2, None], pt_ms=ms), "h1",
                                     rep_index=r, baseline=unsorted) for r, ms in enumerate((14.8, 15.6))])
        # A cell of an older binary stays in the raw file but out of the report.
        add_cell(store, "old", [rep("old", dict(BASE, spp="9"), ["builders"], frame(1.0, [1.0]), "h9", commit="old")],
                 commit="old")
        store.add({"key": "bench-bvh", "attempt": "b1", "status": "done", "error": None, "image": None,
                   "host": "testhost", "seconds": 1.0, "records": [{
                       "type": "bench", "key": "bench-bvh", "attempt": "b1", "kind": "bench", "cell": {},
                       "groups": ["bench"], "bench": "bvh", "time": "2025-01-01T00:00:00+00:00", "commit": COMMIT,
                       "figures": [{"case": "ploc30/cornell_box/sah", "metric": "SAH", "value": 80.5},
                                   {"case": "karras30/cornell_box/sah", "metric": "SAH", "value": 97.25},
                                   {"case": "karras30/cornell_box/height", "metric": "levels", "value": 9}]},
                       {"type": "bench", "key": "bench-bvh", "attempt": "b1", "kind": "bench", "cell": {},
                        "groups": ["bench"], "bench": "trace", "time": "2025-01-01T00:00:00+00:00",
                        "commit": COMMIT, "figures": [
                            {"case": "room/primary lbvh (100 tris)", "metric": "Mrays/s", "value": 1.5,
                             "baseline": "embree_rtcIntersect1_2t", "baseline_value": 3.0},
                            {"case": "room/primary lbvh (100 tris) speed-vs-embree_rtcIntersect1_2t-paired",
                             "metric": "x", "value": 0.45}]},
                       {"type": "bench", "key": "bench-bvh", "attempt": "b1", "kind": "bench", "cell": {},
                        "groups": ["bench"], "bench": "sort", "time": "2025-01-01T00:00:00+00:00",
                        "commit": COMMIT, "figures": sort_bench_figures()}]}, "bench", COMMIT)
        store.log_run({"event": "start", "commit": COMMIT, "skipped": [
            {"key": "r", "cell": {"bench": "render"}, "reason": "the matrix's bench.render was skipped for the test"}]})
        store.log_run({"event": "end", "time": "2025-01-01T00:10:00+00:00", "commit": COMMIT, "backend": "serial",
                       "wall_s": 600.0, "ran": 6, "failed": 0})
        cls.report = d / "docs" / "comparison.md"
        command = [sys.executable, str(REPO / "tools" / "comparison.py"), "report", str(d / "results"),
                   "--out", str(cls.report), "--compare", str(APP / "rendertool-compare") if APP else "/nonexistent"]
        cls.result = subprocess.run(command, capture_output=True, text=True)
        cls.text = cls.report.read_text() if cls.report.exists() else ""
        # Results without any sort bench nor sorted cell: the sections say so.
        bare = runner.Store(d / "bare")
        add_cell(bare, "karras", [rep("karras", BASE, ["builders"], frame(1.0, [2.0, 1.0]), "h1")])
        cls.bare = report.write(d / "bare.md", [d / "bare"]).read_text()
        # Results of the runner before pairing: off, gl and auto as separate cells, compared as such.
        unpaired = runner.Store(d / "unpaired")
        add_cell(unpaired, "karras", [rep("karras", BASE, ["sorting"], frame(1.0, [2.0, 1.0]), "h1", rep_index=r)
                                      for r in range(2)])
        add_cell(unpaired, "gl", [rep("gl", gl, ["sorting"], frame(1.0, [2.0, 1.0], [0.1, 0.1]), "h1", rep_index=r)
                                  for r in range(2)])
        add_cell(unpaired, "auto", [rep("auto", auto, ["sorting"], frame(1.0, [2.0, 1.0], [0.0, 0.0], pt_ms=ms), "h1",
                                        rep_index=r) for r, ms in enumerate((14.8, 15.6))])
        cls.unpaired = report.write(d / "unpaired.md", [d / "unpaired"]).read_text()
        # Only paired cells: the headers say so, and no column tells the two kinds apart.
        only_paired = runner.Store(d / "paired")
        add_cell(only_paired, "late", [rep("late", late, ["sorting"], frame(1.0, [1.8, 0.5], [None, 0.1]), "h1",
                                           baseline=unsorted)])
        cls.paired = report.write(d / "paired.md", [d / "paired"]).read_text()

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def section(self, title, text=None):
        text = self.text if text is None else text
        start = text.index(f"## {title}")
        end = text.find("\n## ", start + 1)
        return text[start:end if end > 0 else None]

    def row(self, section, *cells, text=None):
        """The first table row of SECTION (of TEXT, the main report by default) whose leading cells are CELLS."""
        for line in self.section(section, text).splitlines():
            row = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("|") and row[:len(cells)] == list(cells):
                return row
        self.fail(f"no row with {cells} in section {section}:\n{self.section(section, text)}")

    def test_the_report_is_written_with_its_plots(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for name in ("stages", "sorting_break_even", "builders_total_time", "sort_per_bounce"):
            self.assertIn(f"](comparison/{name}.png)", self.text)
            self.assertEqual((self.report.parent / "comparison" / f"{name}.png").read_bytes()[:4], b"\x89PNG")

    def test_sorting_cost_against_saving_per_bounce(self):
        bounce0 = self.row("Sorting", "cornell_box karras sort=morton sort_origin_bits=12", "0")
        # cell, bounce, rays, sort ms, traversal unsorted, sorted, saved, saved / cost, pays,
        # (sort + sorted) / unsorted, unsorted from (a column of its own while paired and unpaired cells mix)
        self.assertEqual(bounce0[3:], ["0.500", "2", "1", "1", "2", "yes", "0.750", "`off` cell"])
        bounce1 = self.row("Sorting", "cornell_box karras sort=morton sort_origin_bits=12", "1")
        self.assertEqual(bounce1[6:], ["0.100", "0.200", "no", "1.40", "`off` cell"])

    def test_paired_ratios_per_repetition(self):
        section = self.section("Sorting")
        self.assertIn("3 of 4 sorted cells are paired", section)
        self.assertIn("the median [min–max] of these paired ratios", section)
        self.assertIn("1 sorted cell has no paired runs and is compared with the cell that differs only by not "
                      "sorting (`off`)", section)
        # gl's bounce 0 over the unsorted run just before each repetition: 1.05 and 1.15, not its medians' ratio.
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=gl", "0")[9:], ["1.10 [1.05–1.15]", "paired runs"])
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=gl sort_from_bounce=1", "1")[3:10],
                         ["0.100", "1", "0.550", "0.450", "4.50", "yes", "0.650 [0.600–0.700]"])
        # A bounce without a sort stage neither pays nor fails to: its ratio is the pair's drift, so it has no
        # row in the break-even table and Conclusions lists it as not counted.
        sorting = self.section("Sorting", self.text)
        self.assertFalse([line for line in sorting.splitlines()
                          if line.startswith("| cornell_box karras sort=gl sort_from_bounce=1 | 0 |")])
        self.assertIn("cornell_box karras sort=gl sort_from_bounce=1 bounce 0 0.900 [0.900–0.900]",
                      self.section("Conclusions", self.text))
        # The whole frame: cell, unsorted, sorted, sorted / unsorted, unsorted from.
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=gl")[1:],
                         ["15", "16.2", "1.08 [1.07–1.10]", "paired runs, 2 repetitions"])
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=auto")[3], "1.01 [0.987–1.04]")
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=morton sort_origin_bits=12")[4],
                         "`off` cell (not paired)")
        # Results without paired runs keep the comparison with the off cell, and say so.
        unpaired = self.section("Sorting", self.unpaired)
        self.assertNotIn("paired runs,", unpaired)
        self.assertIn("2 sorted cells have no paired runs", unpaired)
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=gl", "0", text=self.unpaired)[9:],
                         ["1.05 [1.05–1.05]"])
        # All paired, one repetition: the headers say 'paired', the ratio has no range to show.
        self.assertIn("| sorted / unsorted, paired: median [min–max] | unsorted from |", self.paired)
        self.assertIn("| pays | (sort + sorted) / unsorted, paired: median [min–max] |\n", self.paired)
        self.assertEqual(self.row("Sorting", "cornell_box karras sort=gl sort_from_bounce=1", "1", text=self.paired)[8:],
                         ["yes", "0.600"])

    def test_sort_bench_tables(self):
        section = self.section("Ray sorting: the seed's experiments")
        self.assertIn("### On testdevice", section)
        # scene, set, rays, rays/chunk, sort (steps), unsorted, sorted, trace ratio, total ratio, nodes, SIMD
        self.assertEqual(self.row("Ray sorting", "room", "primary")[2:],
                         ["1,000", "4", "0.600 (hash 0.100, compress 0.200, sort 0.300)", "2.50", "2", "0.800", "1.04",
                          "40 → 30", "45 → 60"])
        self.assertEqual(self.row("Ray sorting", "room", "soft-shadow x16")[8], "0.700")
        # bounce, queue, configuration, rays, rays/chunk, sort, trace, off, trace / off, total / off, auto's choice
        self.assertEqual(self.row("Ray sorting", "1", "extension", "`gl`")[3:],
                         ["800", "2.50", "0.200", "1.20", "2", "0.600", "0.700", ""])
        self.assertEqual(self.row("Ray sorting", "1", "extension", "`auto`")[10], "sort")
        self.assertEqual(self.row("Ray sorting", "1", "shadow", "`auto`")[4:], ["–", "0", "1.02", "1", "1.02", "1.02",
                                                                              "no sort"])
        self.assertEqual(self.row("Ray sorting", "2", "extension", "`auto`")[10], "no sort (undecided)")
        # The captured queue: bounce, queue, rays, rays/chunk, nodes/ray, SIMD, equal keys, key distance
        self.assertEqual(self.row("Ray sorting", "1", "extension", "800")[3:],
                         ["2.50", "25 → 20", "50 → 70", "3 → 60", "0.200 → 0.00200"])
        self.assertEqual(self.row("Ray sorting", "room", "0.950")[2], "0.970")  # frames: gl, then auto

    def test_sort_goal_lines_and_absence(self):
        section = self.section("Ray sorting: the seed's experiments")
        self.assertIn("- room, `gl`: (sort + trace) / unsorted trace of the extension rays over bounces 1-4 = "
                      "0.780: goal (<= 0.8) met", section)
        self.assertIn("- room, `auto`: (sort + trace) / unsorted trace of the extension rays over bounces 1-4 = "
                      "0.850: goal (<= 0.8) missed", section)
        bare = self.section("Ray sorting: the seed's experiments", self.bare)
        self.assertIn("*Not measured: no rendertool-bench sort job in these results (the matrix has no "
                      "[bench.sort])*", bare)
        self.assertNotIn("sort_per_bounce", self.bare)
        self.assertIn("*Not measured: conclusions on sorting: no sorted render cell and no rendertool-bench sort",
                      self.section("Conclusions", self.bare))
        self.assertIn("Garanzha and Loop", self.section("Conclusions", self.bare))

    def test_conclusions_from_the_data(self):
        conclusions = self.section("Conclusions")
        lines = {line.split("**")[1]: line for line in conclusions.splitlines() if line.startswith("- **")}
        bench_paid = next(line for line in conclusions.splitlines()
                          if line.startswith("- **Sorting paid** for 2 of 3 queues (rendertool-bench sort"))
        self.assertIn("room bounce 1 extension (`gl` 0.700), room bounce 2 extension (`gl` 0.900)", bench_paid)
        self.assertIn("Best: 0.700, room bounce 1 extension with `gl`", bench_paid)
        self.assertNotIn("shadow", bench_paid)
        # auto is never the best of a queue: bounce 1's shadow rays did not pay, gl's 1.30, although auto's is 1.02.
        bench_unpaid = next(line for line in conclusions.splitlines()
                            if line.startswith("- **It did not pay** for 1 of 3 queues"))
        self.assertIn("room bounce 1 shadow (best `gl` 1.30)", bench_unpaid)
        self.assertIn("Queues where each configuration paid: `gl` 2 of 3.", conclusions)
        self.assertIn("room primary 1.04 (did not pay), room soft-shadow x16 0.700 (paid)", conclusions)
        self.assertIn("met by room `gl` (0.780); missed by room `auto` (0.850)", conclusions)
        self.assertIn("- Whole frames against `--sort off` (paired): room `gl` 0.950.", conclusions)
        self.assertIn("sorted 1 of 3 queues ((sort + trace) / unsorted trace, paired): room bounce 1 extension (sort, "
                      "0.750), room bounce 1 shadow (no sort, 1.02), room bounce 2 extension (no sort, undecided, "
                      "0.950); whole frame against `--sort off` (paired): room 0.970 (`gl` 0.950).", lines["`auto`"])

    def test_render_conclusions_count_only_bounces_that_sorted_and_never_auto(self):
        conclusions = self.section("Conclusions")
        render_paid = next(line for line in conclusions.splitlines()
                           if line.startswith("- **Sorting paid** for 2 of 5 bounces (the matrix's render cells but "
                                              "auto, 1 to 2 repetitions each, bounces where a sort ran"))
        self.assertIn("paired: median [min–max] of each repetition's ratio to the unsorted run just before it",
                      render_paid)
        self.assertIn("cornell_box karras sort=gl sort_from_bounce=1 bounce 1 0.650 [0.600–0.700], cornell_box karras "
                      "sort=morton sort_origin_bits=12 bounce 0 0.750.", render_paid)
        self.assertIn("Beyond the spread (the whole range below 1): 1 of them.", render_paid)
        # auto's bounce 0 (0.600) and the late cell's sort-less bounce 0 (0.900) would be below 1: not counted.
        self.assertNotIn("sort=auto", render_paid)
        self.assertNotIn("bounce 0 0.900", render_paid)
        render_unpaid = next(line for line in conclusions.splitlines()
                             if line.startswith("- **It did not pay** for 3 of 5 bounces of the render cells"))
        self.assertIn("cornell_box karras sort=gl bounce 0 1.10 [1.05–1.15]", render_unpaid)
        self.assertIn("cornell_box karras sort=morton sort_origin_bits=12 bounce 1 1.40", render_unpaid)
        self.assertNotIn("sort=auto", render_unpaid)
        self.assertIn("- Not counted: 1 bounce of these cells ran no sort stage (nothing sorted there), so its sorted "
                      "/ unsorted traversal, 0.900, is only the difference between two runs: cornell_box karras "
                      "sort=gl sort_from_bounce=1 bounce 0 0.900 [0.900–0.900].", conclusions)
        auto = next(line for line in conclusions.splitlines() if line.startswith("- **auto** (render cells"))
        self.assertIn("cornell_box karras 8x8: auto / off 1.01 [0.987–1.04], within the noise of off; gl / off 1.08 "
                      "[1.07–1.10], auto faster than gl beyond the noise; a sort stage ran in 1 of 2 bounces (bounce 0 "
                      "0.600 [0.600–0.600])", auto)
        # Without paired runs, auto against the better of the separate off and gl cells.
        unpaired = self.section("Conclusions", self.unpaired)
        self.assertIn("- **auto without paired runs against the better of off and gl**", unpaired)
        self.assertIn("cornell_box karras 8x8: auto 15.2 [14.8–15.6], off 15 [15–15]: within the noise", unpaired)
        self.assertIn("in 1 of 1 scene settings", unpaired)
        self.assertIn("- **Sorting paid for none** of 2 bounces", unpaired)
        literature = self.section("Conclusions").split("### Against the literature")[1]
        for quoted in ("10.1111/j.1467-8659.2009.01598.x", "10.1145/3384382.3384534", "3x faster", "1.3-2.0x",
                       "8 SIMD lanes", "per ray"):
            self.assertIn(quoted, literature)

    def test_builders_total_time_and_where_the_slower_build_pays(self):
        ploc = self.row("Builders", "cornell_box", "8x8", "ploc")
        # scene, image, builder, triangles, build, SAH, height, Mrays/s, render, build + render, pays after
        self.assertEqual(ploc[4:8], ["11", "80.5", "–", "0.200"])
        self.assertEqual(ploc[10], "0.00200 M rays")
        karras = self.row("Builders", "cornell_box", "8x8", "karras")
        self.assertEqual((karras[5], karras[6], karras[10]), ("97.2", "9", "fastest build"))

    def test_images_identical_and_different_across_sort_modes(self):
        # Identical cells are counted, only the others listed: morton's is identical, gl's is not.
        images = self.section("Image equality", self.text)
        self.assertIn("Across sort modes (each against the same cell unsorted): 3 of 4 cells identical; the others:", images)
        self.assertNotIn("| cornell_box | sort=morton sort_origin_bits=12 |", images)
        # Per sorted cell, its repetitions against their paired unsorted runs: gl's pixels changed.
        self.assertIn("2 of 3 sorted cells gave the unsorted pixels in every repetition; a sort must never change "
                      "pixels", self.text)
        self.assertEqual(self.row("Image equality", "cornell_box", "karras sort=gl")[2:], ["no", "0 of 2"])
        self.assertNotIn("| cornell_box | karras sort=auto |", images)  # identical in both repetitions
        different = self.row("Image equality", "cornell_box", "sort=gl")
        self.assertEqual(different[2], "no")
        if APP and (APP / "rendertool-compare").exists():
            expected = compare.compare(self.dir.name + "/ramp.exr", self.dir.name + "/flat.exr",
                                       APP / "rendertool-compare")
            self.assertEqual(different[6], f"{expected['ssim']:.5f}")
            self.assertLess(expected["ssim"], 0.99)
        else:
            self.assertEqual(different[3], "images or rendertool-compare missing")
        self.assertIn("5 of 6 cells gave identical pixels in every repetition", self.text)

    def test_bench_tables_and_reasons_for_what_is_absent(self):
        self.assertIn("*Not measured: the matrix's bench.render was skipped for the test (1 cell skipped)*",
                      self.section("rendertool against Mitsuba 3"))
        self.assertEqual(self.row("Our traversal", "room/primary lbvh (100 tris)")[1:], ["1.50", "–", "3", "–", "–",
                                                                                        "0.450", "–"])
        self.assertIn("*Not measured: no cell of a 'scaling' group finished*", self.text)
        self.assertIn("1 cells of older commits are in the raw results but not here", self.text)

    def test_tone_mapping_matches_the_preview_curve(self):
        import numpy as np
        # PBR Neutral leaves a colour below the compression start alone apart from the F90 offset, and
        # maps any very bright colour close to white; sRGB of 0.5 is 0.7354.
        below = compare.tone_map(np.array([[0.54, 0.54, 0.54]]))[0]
        self.assertAlmostEqual(float(below[0]), 1.055 * 0.5 ** (1 / 2.4) - 0.055, places=4)
        self.assertGreater(float(compare.tone_map(np.array([[1e6, 1e6, 1e6]]))[0][0]), 0.999)
        image = exr.read(self.dir.name + "/ramp.exr")
        self.assertEqual(compare.ssim(image, image), 1.0)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
