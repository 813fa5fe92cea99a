#!/usr/bin/python3
"""tools/batch/report.py: the report from raw results only, on results written here with known figures:
the sorting break-even per bounce, the builders' total time and where a slower build pays, the image
checks (SSIM and rendertool-compare's errors when the build's app folder is given), bench tables, and
"not measured" with the reason wherever data is absent. Nothing is rendered.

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
from batch import compare, exr, runner  # noqa: E402

COMMIT = "abc123"
BASE = {"scene": "scenes/cornell_box.gltf", "bvh": "karras", "sort": "off", "sort_origin_bits": None,
        "resolution": "8x8", "spp": "1", "max_depth": "1", "device": "default"}


def stage(ms, rays=None):
    entry = {"total_ms": ms, "count": 1, "source": "gpu", "depth": 1}
    if rays is not None:
        entry["rays"] = rays
    return entry


def rep(key, cell, groups, stages, image_hash, commit=COMMIT, triangles=32.0, rep_index=0):
    return {"type": "rep", "key": key, "attempt": key + "a", "kind": "render", "cell": cell, "groups": groups,
            "host": "testhost", "cpu_model": "Test CPU", "rep": rep_index, "time": "2025-01-01T00:00:00+00:00",
            "commit": commit, "device": {"name": "testdevice", "driver_info": "Test 1"}, "options": {},
            "process_wall_ms": 100.0, "wall_ms": 90.0, "gpu_total_ms": 20.0, "stages": stages,
            "counters": {"scene/triangles": triangles, "pt/rays": 1000.0}, "image_sha256": image_hash}


def frame(build_ms, bounce_extend, sort_ms=None, total_rays=1000, traversal_ms=10.0):
    stages = {"bvh": stage(build_ms), "pt": stage(15.0), "pt/total/extend": stage(traversal_ms, total_rays)}
    for b, ms in enumerate(bounce_extend):
        stages[f"pt/bounce{b}/extend"] = stage(ms, 500)
        if sort_ms is not None:
            stages[f"pt/bounce{b}/sort"] = stage(sort_ms[b])
    return stages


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
        add_cell(store, "karras", [rep("karras", BASE, ["builders", "sorting"], frame(1.0, [2.0, 1.0]), "h1")], flat)
        ploc = dict(BASE, bvh="ploc")
        add_cell(store, "ploc", [rep("ploc", ploc, ["builders"], frame(11.0, [1.0, 1.0], traversal_ms=5.0), "h1")])
        # Sorting: bounce 0 saves 1 ms for 0.5 ms of sorting (pays), bounce 1 saves 0.1 ms for 0.5 (does not).
        morton = dict(BASE, sort="morton", sort_origin_bits="12")
        add_cell(store, "morton", [rep("morton", morton, ["sorting"], frame(1.0, [1.0, 0.9], [0.5, 0.5]), "h1")])
        # A sort mode whose pixels differ: reported with its errors, never as identical.
        gl = dict(BASE, sort="gl")
        add_cell(store, "gl", [rep("gl", gl, ["sorting"], frame(1.0, [2.0, 1.0], [0.1, 0.1]), "h2"),
                               rep("gl", gl, ["sorting"], frame(1.0, [2.0, 1.0], [0.1, 0.1]), "h3", rep_index=1)],
                 ramp)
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
                             "metric": "x", "value": 0.45}]}]}, "bench", COMMIT)
        store.log_run({"event": "start", "commit": COMMIT, "skipped": [
            {"key": "r", "cell": {"bench": "render"}, "reason": "the matrix's bench.render was skipped for the test"}]})
        store.log_run({"event": "end", "time": "2025-01-01T00:10:00+00:00", "commit": COMMIT, "backend": "serial",
                       "wall_s": 600.0, "ran": 6, "failed": 0})
        cls.report = d / "docs" / "comparison.md"
        command = [sys.executable, str(REPO / "tools" / "comparison.py"), "report", str(d / "results"),
                   "--out", str(cls.report), "--compare", str(APP / "rendertool-compare") if APP else "/nonexistent"]
        cls.result = subprocess.run(command, capture_output=True, text=True)
        cls.text = cls.report.read_text() if cls.report.exists() else ""

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def section(self, title):
        start = self.text.index(f"## {title}")
        end = self.text.find("\n## ", start + 1)
        return self.text[start:end if end > 0 else None]

    def row(self, section, *cells):
        """The first table row of SECTION whose leading cells are CELLS."""
        for line in self.section(section).splitlines():
            row = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("|") and row[:len(cells)] == list(cells):
                return row
        self.fail(f"no row with {cells} in section {section}:\n{self.section(section)}")

    def test_the_report_is_written_with_its_plots(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for name in ("stages", "sorting_break_even", "builders_total_time"):
            self.assertIn(f"](comparison/{name}.png)", self.text)
            self.assertEqual((self.report.parent / "comparison" / f"{name}.png").read_bytes()[:4], b"\x89PNG")

    def test_sorting_cost_against_saving_per_bounce(self):
        bounce0 = self.row("Sorting", "cornell_box karras sort=morton sort_origin_bits=12", "0")
        # cell, bounce, rays, sort ms, traversal unsorted, sorted, saved, saved / cost, pays
        self.assertEqual(bounce0[3:], ["0.500", "2", "1", "1", "2", "yes"])
        bounce1 = self.row("Sorting", "cornell_box karras sort=morton sort_origin_bits=12", "1")
        self.assertEqual(bounce1[6:], ["0.100", "0.200", "no"])

    def test_builders_total_time_and_where_the_slower_build_pays(self):
        ploc = self.row("Builders", "cornell_box", "8x8", "ploc")
        # scene, image, builder, triangles, build, SAH, height, Mrays/s, render, build + render, pays after
        self.assertEqual(ploc[4:8], ["11", "80.5", "–", "0.200"])
        self.assertEqual(ploc[10], "0.00200 M rays")
        karras = self.row("Builders", "cornell_box", "8x8", "karras")
        self.assertEqual((karras[5], karras[6], karras[10]), ("97.2", "9", "fastest build"))

    def test_images_identical_and_different_across_sort_modes(self):
        self.assertEqual(self.row("Image equality", "cornell_box", "sort=morton")[2], "yes")
        different = self.row("Image equality", "cornell_box", "sort=gl")
        self.assertEqual(different[2], "no")
        if APP and (APP / "rendertool-compare").exists():
            expected = compare.compare(self.dir.name + "/ramp.exr", self.dir.name + "/flat.exr",
                                       APP / "rendertool-compare")
            self.assertEqual(different[6], f"{expected['ssim']:.5f}")
            self.assertLess(expected["ssim"], 0.99)
        else:
            self.assertEqual(different[3], "images or rendertool-compare missing")
        self.assertIn("3 of 4 cells gave identical pixels in every repetition", self.text)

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
