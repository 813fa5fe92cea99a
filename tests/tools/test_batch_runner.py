#!/usr/bin/python3
"""tools/batch: the matrix, the binary probe, the serial runner's raw store, resume and skips, and the EXR
reader. Renders come from tests/tools/fake_rendertool.py (milliseconds each); with a build's app folder
as second argument, the EXR reader is also checked on images the real rendertool writes (ZIP, half and
float) against rendertool-compare --mean.

Usage: test_batch_runner.py REPO_ROOT [APP_BUILD_DIR]
"""
import csv
import hashlib
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
import unittest

REPO = pathlib.Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
APP = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
sys.path.insert(0, str(REPO / "tools"))

from batch import binary, exr, matrix, runner  # noqa: E402

FAKE = REPO / "tests" / "tools" / "fake_rendertool.py"
COMPARISON = REPO / "tools" / "comparison.py"
CORNELL = "scenes/cornell_box.gltf"


def fake_env(**extra):
    env = dict(os.environ)
    for name in [n for n in env if n.startswith("FAKE_RENDERTOOL_")]:
        del env[name]
    env.update({k: str(v) for k, v in extra.items()})
    return env


def comparison(*args, env=None):
    return subprocess.run([sys.executable, str(COMPARISON), *map(str, args)], capture_output=True, text=True,
                          env=env or fake_env())


def write_matrix(directory, text):
    path = pathlib.Path(directory) / "m.toml"
    path.write_text(text)
    return path


MATRIX = f"""
name = "t"
repetitions = 2
warmup = 1
[[group]]
name = "builders"
scene = ["{CORNELL}"]
bvh = ["karras", "ploc"]
sort = ["off", "morton"]
sort_origin_bits = [8, 16]
resolution = ["8x6"]
spp = [1, 2]
max_depth = [2]
"""


class HelpAndMatrixTest(unittest.TestCase):
    def test_help_gives_options_choices_and_ranges(self):
        text = subprocess.run([str(FAKE), "--help"], capture_output=True, text=True,
                              env=fake_env(FAKE_RENDERTOOL_SORT=1)).stdout
        options = binary.parse_help(text)
        self.assertEqual(options["--bvh"].choices, {"karras", "ploc"})
        self.assertEqual((options["--width"].low, options["--width"].high), (1, 16384))
        self.assertIn("--output", options)
        self.assertIsNone(options["--bvh"].refuses("ploc"))
        self.assertIn("not one of", options["--bvh"].refuses("lbvh"))
        self.assertIn("outside", options["--sort-origin-bits"].refuses("40"))
        self.assertEqual(binary.parse_commit("rendertool 0.1.0 (commit 0a2d9885dd11-dirty)"), "0a2d9885dd11-dirty")

    def test_sort_off_drops_the_sorting_parameters_and_merges_duplicates(self):
        with tempfile.TemporaryDirectory() as d:
            m = matrix.load(write_matrix(d, MATRIX))
        cells = m.cells()
        # 2 builders x 2 spp x (off + morton x 2 origin bits) = 12, not 16
        self.assertEqual(len(cells), 12)
        off = [c for c in cells if c.options["sort"] == "off"]
        self.assertTrue(all(c.options["sort_origin_bits"] is None for c in off))
        keys = {c.key("abc") for c in cells}
        self.assertEqual(len(keys), 12)
        self.assertNotEqual(cells[0].key("abc"), cells[0].key("abd"))  # a new commit is a new cell

    def test_presets_load_and_bad_matrices_say_why(self):
        for preset in ("quick", "full"):
            self.assertGreater(len(matrix.load(preset).cells()), 10)
        # Both presets run rendertool-bench sort (quick with --quick); quick sweeps the packet size.
        for preset, quick in (("quick", "on"), ("full", "off")):
            benches = {c.options["bench"]: c for c in matrix.load(preset).cells() if c.kind == "bench"}
            self.assertEqual(set(benches), {"bvh", "trace", "render", "sort"})
            self.assertEqual((benches["sort"].options["quick"], benches["sort"].options["scenes"]), (quick, None))
        quick = matrix.load("quick").cells()
        packets = [c for c in quick if "packet-size" in c.groups]
        self.assertEqual(sorted(c.options["packet_size"] for c in packets), ["0", "16", "64"])
        self.assertTrue(all(c.options["sort"] == "gl" for c in packets))
        self.assertLessEqual(len([c for c in quick if c.kind == "render"]), 21 + 19)
        # The groups that sort take at least 8 batches per frame (auto's minimum for trials), and their
        # sorted cells are paired with unsorted runs that keep --batch-paths.
        for preset, groups, paths in (("quick", {"sorting", "sort-parameters", "packet-size"}, 160 * 120 * 4),
                                      ("full", {"sorting", "sort-parameters"}, 512 * 384 * 16)):
            cells = [c for c in matrix.load(preset).cells() if groups & set(c.groups)]
            self.assertTrue(cells)
            self.assertTrue(all(paths // int(c.options["batch_paths"]) >= 8 for c in cells), preset)
            self.assertEqual({c.paired for c in cells}, {True, False})
            self.assertTrue(all(c.paired == (c.options["sort"] != "off") for c in cells))
        self.assertEqual(160 * 120 * 4 // int(next(c for c in quick if "sorting" in c.groups).options["batch_paths"]), 8)
        self.assertEqual(matrix.Cell("render", {"scene": CORNELL, "sort": "gl", "batch_paths": "19200"}).baseline_flags(
            ["--sort", "gl", "--sort-queues", "extension", "--sort-from-bounce", "1", "--sort-dir-bits", "0",
             "--batch-paths", "19200"]), ["--batch-paths", "19200"])
        # packet_size is passed as --packet-size, within the range the binary's --help gives.
        probe = binary.Binary.__new__(binary.Binary)
        probe.commit, probe.options = "abc", binary.parse_help(
            "  --sort TEXT:{off,gl,auto}=off  Ray sorting\n"
            "  --packet-size UINT:UINT in [0 - 64]=0\n                                    Rays per packet\n")
        flags, reason = matrix.Cell("render", {"scene": CORNELL, "sort": "gl", "packet_size": "16"}).render_flags(probe)
        self.assertEqual((flags, reason), (["--sort", "gl", "--packet-size", "16"], None))
        too_large = matrix.Cell("render", {"scene": CORNELL, "sort": "gl", "packet_size": "65"})
        self.assertIn("--packet-size 65 is outside [0, 64]", too_large.render_flags(probe)[1])
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaisesRegex(matrix.MatrixError, "resolution '8by6'"):
                matrix.load(write_matrix(d, '[[group]]\nscene = ["a"]\nresolution = ["8by6"]\n'))
            with self.assertRaisesRegex(matrix.MatrixError, "unknown key"):
                matrix.load(write_matrix(d, 'colour = 1\n[[group]]\nscene = ["a"]\n'))
            with self.assertRaisesRegex(matrix.MatrixError, "no scene axis"):
                matrix.load(write_matrix(d, '[[group]]\nbvh = ["karras"]\n'))
            with self.assertRaisesRegex(matrix.MatrixError, "bench.sorting is not one of bvh, trace, render, sort"):
                matrix.load(write_matrix(d, '[bench.sorting]\n'))


class SerialRunTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.dir.name)
        self.matrix = write_matrix(self.path, MATRIX)
        self.out = self.path / "results"
        self.log = self.path / "calls.log"

    def tearDown(self):
        self.dir.cleanup()

    def run_matrix(self, **env):
        return comparison("run", "--matrix", self.matrix, "--rendertool", FAKE, "--serial", "--out", self.out,
                          env=fake_env(FAKE_RENDERTOOL_LOG=self.log, **env))

    def calls(self):
        return self.log.read_text().splitlines() if self.log.exists() else []

    def test_a_binary_without_sort_runs_the_unsorted_cells_and_warns_once(self):
        result = self.run_matrix()
        self.assertEqual(result.returncode, 0, result.stderr)
        warnings = [line for line in result.stderr.splitlines() if "warning" in line]
        self.assertEqual(len(warnings), 1, result.stderr)
        self.assertIn("has no --sort option: 8 cells skipped", warnings[0])
        done, failed = runner.Store(self.out).load()
        self.assertEqual((len(done), len(failed)), (4, 0))
        self.assertEqual(len(self.calls()), 4 * 3)  # one warm-up and two timed runs per cell
        self.assertTrue(all("--sort" not in call for call in self.calls()))  # 'off' is what it does anyway
        for records in done.values():
            self.assertEqual([r["rep"] for r in records], [0, 1])
            self.assertEqual(records[0]["commit"], "fake0001")
            self.assertEqual(records[0]["image_sha256"], records[1]["image_sha256"])
            self.assertIn("pt/bounce1/extend", records[0]["stages"])
            self.assertTrue((self.out / "images" / f"{records[0]['key']}.exr").is_file())
        with open(self.out / "summary.csv") as f:
            rows = list(csv.DictReader(f))
        bvh = [r for r in rows if r["stage"] == "bvh" and r["bvh"] == "ploc"]
        self.assertEqual(len(bvh), 2)
        self.assertEqual([bvh[0][k] for k in ("reps", "median_ms", "min_ms", "max_ms")], ["2", "5", "5", "5"])

    def test_the_sorted_cells_run_once_the_binary_has_sort(self):
        self.assertEqual(self.run_matrix().returncode, 0)
        result = self.run_matrix(FAKE_RENDERTOOL_SORT=1, FAKE_RENDERTOOL_COMMIT="fake0002")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn("warning", result.stderr)
        done, _ = runner.Store(self.out).load()
        self.assertEqual(len(done), 4 + 12)  # the new commit's cells are new cells
        sorted_calls = [c for c in self.calls() if "--sort morton" in c]
        self.assertEqual(len(sorted_calls), 2 * 2 * 2 * 3)
        self.assertTrue(all("--sort-origin-bits" in c for c in sorted_calls))
        # Each sorted run (warm-up included) comes after an unsorted one without any --sort flag (the off cells
        # pass --sort off to a binary that has it).
        self.assertEqual(len([c for c in self.calls()[12:] if "--sort" not in c]), 24)

    def test_a_sorted_cell_alternates_with_unsorted_runs_of_the_same_command(self):
        paired = write_matrix(self.path, f"""
name = "paired"
repetitions = 2
warmup = 1
[[group]]
name = "sorting"
scene = ["{CORNELL}"]
sort = ["off", "morton"]
sort_origin_bits = [8]
packet_size = [16]
resolution = ["8x6"]
spp = [1]
max_depth = [2]
batch_paths = [12]
""")
        result = comparison("run", "--matrix", paired, "--rendertool", FAKE, "--serial", "--out", self.out,
                            env=fake_env(FAKE_RENDERTOOL_LOG=self.log, FAKE_RENDERTOOL_SORT=1))
        self.assertEqual(result.returncode, 0, result.stderr)
        # The off cell's 3 runs, then the sorted cell's: warm-up unsorted, warm-up sorted, and per repetition
        # the unsorted run, then the sorted one; the unsorted runs keep every flag but the sorting ones.
        calls = [call.split()[2:] for call in self.calls()]
        self.assertEqual(len(calls), 3 + 2 * 3)
        self.assertEqual(["--sort" in c for c in calls[3:]], [False, True] * 3)
        for unsorted, sorted_run in zip(calls[3::2], calls[4::2]):
            self.assertEqual(sorted_run[sorted_run.index("--no-scene-stats") + 1:],
                             ["--sort", "morton", "--sort-origin-bits", "8", "--packet-size", "16", "--width", "8",
                              "--height", "6", "--spp", "1", "--max-depth", "2", "--batch-paths", "12"])
            self.assertEqual(unsorted[unsorted.index("--no-scene-stats") + 1:],
                             ["--width", "8", "--height", "6", "--spp", "1", "--max-depth", "2", "--batch-paths", "12"])
        done, failed = runner.Store(self.out).load()
        self.assertEqual((len(done), failed), (2, {}))
        by_sort = {records[0]["cell"]["sort"]: records for records in done.values()}
        for record in by_sort["off"]:
            self.assertFalse([k for k in record if k.startswith("baseline")])
        for record in by_sort["morton"]:
            self.assertIn("--sort morton", record["options"]["argv"])  # the record's own run sorted
            self.assertIn("pt/bounce1/sort", record["stages"])
            self.assertEqual(set(record["baseline_stages"]), {n for n in record["stages"] if not n.endswith("/sort")})
            self.assertAlmostEqual(record["stages"]["pt/bounce1/extend"]["total_ms"],
                                   0.7 * record["baseline_stages"]["pt/bounce1/extend"]["total_ms"])
            self.assertEqual(record["baseline_gpu_total_ms"], 12.0)
            self.assertEqual(record["baseline_image_sha256"], record["image_sha256"])
            self.assertNotIn("--sort", record["baseline_command"])
        self.assertEqual([r["rep"] for r in by_sort["morton"]], [0, 1])
        # The paired cell's key is not the one the runner gave it before pairing: old results are not mixed in.
        cell = next(c for c in matrix.load(paired).cells() if c.options["sort"] == "morton")
        unpaired = json.dumps({"cell": cell.identity(), "commit": "fake0001", "device": "default"}, sort_keys=True)
        self.assertNotEqual(cell.key("fake0001"), hashlib.sha256(unpaired.encode()).hexdigest()[:16])
        self.assertIn(cell.key("fake0001"), done)
        off = next(c for c in matrix.load(paired).cells() if c.options["sort"] == "off")
        self.assertIsNone(off.baseline_flags(["--batch-paths", "12"]))

    def test_an_interrupted_run_resumes_without_redoing_finished_cells(self):
        process = subprocess.Popen([sys.executable, str(COMPARISON), "run", "--matrix", str(self.matrix),
                                    "--rendertool", str(FAKE), "--serial", "--out", str(self.out)],
                                   env=fake_env(FAKE_RENDERTOOL_LOG=self.log, FAKE_RENDERTOOL_SLEEP=0.15),
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 30
        while len(runner.Store(self.out).load()[0]) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=30)
        self.assertEqual(process.returncode, 130, stderr)
        finished = set(runner.Store(self.out).load()[0])
        self.assertGreaterEqual(len(finished), 2)
        self.assertLess(len(finished), 4)
        # A half-written line, as a power cut would leave it, is ignored.
        with open(self.out / "results.jsonl", "a") as f:
            f.write('{"type": "rep", "key": "tor')
        before = len(self.calls())
        result = self.run_matrix()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(f"({len(finished)} already done)", result.stderr)
        self.assertEqual(len(self.calls()) - before, (4 - len(finished)) * 3)
        done, _ = runner.Store(self.out).load()
        self.assertEqual(len(done), 4)
        self.assertTrue(finished <= set(done))

    def test_a_failing_cell_is_reported_and_retried_next_time(self):
        scene = self.path / "broken.gltf"
        scene.write_text("{}")
        result = comparison("run", "--scene", f"{CORNELL},{scene}", "--resolution", "4x4", "--spp", "1",
                            "--repetitions", "1", "--rendertool", FAKE, "--serial", "--out", self.out,
                            env=fake_env(FAKE_RENDERTOOL_FAIL="broken"))
        self.assertEqual(result.returncode, 1)
        self.assertIn("failed: rendertool exited with status 1", result.stderr)
        done, failed = runner.Store(self.out).load()
        self.assertEqual((len(done), len(failed)), (1, 1))
        result = comparison("run", "--scene", f"{CORNELL},{scene}", "--resolution", "4x4", "--spp", "1",
                            "--repetitions", "1", "--rendertool", FAKE, "--serial", "--out", self.out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(len(runner.Store(self.out).load()[0]), 2)

    def test_a_binary_rebuilt_to_another_commit_is_refused(self):
        self.assertEqual(self.run_matrix().returncode, 0)
        task = {"key": "k", "attempt": "a", "kind": "render", "options": {"scene": CORNELL}, "groups": [],
                "flags": [], "commit": "fake0001", "rendertool": str(FAKE), "warmup": 0, "repetitions": 1}
        os.environ["FAKE_RENDERTOOL_COMMIT"] = "fake0009"
        try:
            result = runner.run_cell(task)
        finally:
            del os.environ["FAKE_RENDERTOOL_COMMIT"]
        self.assertEqual(result["status"], "failed")
        self.assertIn("is commit fake0009, the run is for commit fake0001", result["error"])


class ExrTest(unittest.TestCase):
    def test_uncompressed_images_read_back(self):
        sys.path.insert(0, str(FAKE.parent))
        import fake_rendertool
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "a.exr")
            fake_rendertool.write_exr(path, 3, 2, {"R": [0, 1, 2, 3, 4, 5], "G": [1] * 6, "B": [2] * 6, "A": [1] * 6})
            image = exr.read(path)
            self.assertEqual((image.width, image.height), (3, 2))
            self.assertEqual(image.rgb()[1, 2].tolist(), [5.0, 1.0, 2.0])
            pathlib.Path(path).write_bytes(b"not an exr at all")
            with self.assertRaisesRegex(exr.ExrError, "not an OpenEXR file"):
                exr.read(path)

    @unittest.skipUnless(APP and (APP / "rendertool").exists(), "needs the build's app folder")
    def test_rendertool_images_read_as_rendertool_compare_reads_them(self):
        with tempfile.TemporaryDirectory() as d:
            images = {}
            for name, extra in (("float", []), ("half", ["--half"]), ("seed2", ["--seed", "2"]),
                                ("again", [])):
                path = os.path.join(d, f"{name}.exr")
                subprocess.run([str(APP / "rendertool"), "-o", path, "--width", "24", "--height", "17", "--spp",
                                "1", "--max-depth", "2", "-q", "--no-scene-stats", *extra], check=True,
                               capture_output=True)
                images[name] = exr.read(path)
                mean = json.loads(subprocess.run([str(APP / "rendertool-compare"), "--mean", path, "--json"],
                                                 check=True, capture_output=True, text=True).stdout)["mean"]
                ours = images[name].rgb().reshape(-1, 3).mean(axis=0)
                for channel in range(3):
                    self.assertAlmostEqual(float(ours[channel]), mean[channel], places=5)
            self.assertEqual(images["float"].string_attribute("rendertool/device")[:3],
                             images["half"].string_attribute("rendertool/device")[:3])
            self.assertEqual(exr.pixel_hash(images["float"]), exr.pixel_hash(images["again"]))
            self.assertNotEqual(exr.pixel_hash(images["float"]), exr.pixel_hash(images["seed2"]))


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
