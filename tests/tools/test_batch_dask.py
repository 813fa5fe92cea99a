#!/usr/bin/python3
"""tools/batch on Dask distributed: a real scheduler and two worker processes (dask-scheduler and
dask-worker, as on several machines, on 127.0.0.1), cells pinned by the device resource.

- The kill test uses tests/tools/fake_rendertool.py (each render sleeps 0.2 s; the third one waits until
  the test has killed its worker with SIGKILL): every cell must still finish once, the killed worker's
  cell again on the other worker, and each cell's counters and pixels must equal a serial run's.
- With a build's app folder as second argument, two tiny real rendertool cells (16x16, 1 spp, depth 2)
  also run on the default local cluster and must give the serial run's rays per bounce and pixels.

Usage: test_batch_dask.py REPO_ROOT [APP_BUILD_DIR]
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
import unittest
import warnings

REPO = pathlib.Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
APP = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
sys.path.insert(0, str(REPO / "tools"))

from batch import runner  # noqa: E402

FAKE = REPO / "tests" / "tools" / "fake_rendertool.py"
COMPARISON = REPO / "tools" / "comparison.py"
DASK_BIN = pathlib.Path("/usr/bin")  # Debian's python3-distributed puts dask-scheduler and dask-worker here


def deterministic(store_dir):
    """{key: (rays per bounce, pixel hash, repetitions)} of a results folder."""
    done, failed = runner.Store(store_dir).load()
    out = {}
    for key, records in done.items():
        counters = records[0]["counters"]
        rays = tuple(counters[k] for k in sorted(counters) if k.endswith("extension_rays"))
        out[key] = (rays, records[0]["image_sha256"], len(records))
    return out, failed


class Cluster:
    """dask-scheduler plus N dask-worker processes without nannies (a killed worker stays dead)."""

    def __init__(self, directory, workers, resources, env):
        self.dir = pathlib.Path(directory)
        self.processes = []
        scheduler_file = self.dir / "scheduler.json"
        self.scheduler = self.spawn([DASK_BIN / "dask-scheduler", "--host", "127.0.0.1", "--port", "0",
                                     "--no-dashboard", "--scheduler-file", scheduler_file], env, "scheduler")
        deadline = time.monotonic() + 30
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        self.address = json.loads(scheduler_file.read_text())["address"]
        self.workers = [self.spawn([DASK_BIN / "dask-worker", self.address, "--nthreads", "1", "--no-nanny",
                                    "--no-dashboard", "--resources", resources,
                                    "--local-directory", self.dir / f"worker{i}"], env, f"worker{i}")
                        for i in range(workers)]
        from distributed import Client
        warnings.simplefilter("ignore", DeprecationWarning)  # tornado's, inside distributed's client
        with Client(self.address, timeout="30s") as client:
            client.wait_for_workers(workers, timeout=60)

    def spawn(self, command, env, name):
        log = open(self.dir / f"{name}.log", "w")
        process = subprocess.Popen([str(c) for c in command], env=env, stdout=log, stderr=subprocess.STDOUT)
        self.processes.append((process, log))
        return process

    def close(self):
        for process, log in reversed(self.processes):
            if process.poll() is None:
                process.terminate()
                try:
                    process.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
            log.close()


class DaskTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.path = pathlib.Path(self.dir.name)
        self.env = {k: v for k, v in os.environ.items() if not k.startswith("FAKE_RENDERTOOL_")}
        # The workers import tools/batch from this checkout, as a remote worker would from its own.
        self.env.update({"PYTHONPATH": str(REPO / "tools"), "TMPDIR": str(self.path)})

    def tearDown(self):
        self.dir.cleanup()

    def comparison(self, *args, env):
        return subprocess.run([sys.executable, str(COMPARISON), "run", *map(str, args)], capture_output=True,
                              text=True, env=env, timeout=120)

    def test_a_killed_worker_loses_no_cell_and_results_match_a_serial_run(self):
        log = self.path / "calls.log"
        release = self.path / "release"
        env = dict(self.env, FAKE_RENDERTOOL_SLEEP="0.2", FAKE_RENDERTOOL_LOG=str(log),
                   FAKE_RENDERTOOL_HOLD=f"3:{release}")
        matrix = ["--scene", "scenes/cornell_box.gltf", "--bvh", "karras,ploc", "--spp", "1,2,3,4",
                  "--resolution", "8x6", "--max-depth", "2", "--device", "fakedevice", "--repetitions", "1",
                  "--warmup", "0", "--rendertool", FAKE]
        cluster = Cluster(self.path, 2, "device-fakedevice=1", env)
        try:
            run = subprocess.Popen([sys.executable, str(COMPARISON), "run", *map(str, matrix), "--scheduler",
                                    cluster.address, "--out", str(self.path / "dask")], env=env,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            # Kill the worker of the third render, which waits for the release file.
            deadline, victim = time.monotonic() + 60, None
            while victim is None and time.monotonic() < deadline and run.poll() is None:
                calls = log.read_text().splitlines() if log.exists() else []
                if len(calls) >= 3:
                    parent = int(calls[2].split()[1])
                    victim = next(w for w in cluster.workers if w.pid == parent)
                    victim.send_signal(signal.SIGKILL)
                    victim.wait()
                    release.touch()  # the orphaned render may end now
                time.sleep(0.02)
            stdout, stderr = run.communicate(timeout=120)
            self.assertIsNotNone(victim, "no third render started")
            self.assertEqual(run.returncode, 0, stderr)
        finally:
            cluster.close()
        self.assertEqual(victim.returncode, -signal.SIGKILL)
        # A render's options, without its pids and the per-run temporary output paths.
        options = [" ".join(w for w in c.split()[2:] if "rt-cell-" not in w) for c in log.read_text().splitlines()]
        self.assertGreaterEqual(options.count(options[2]), 2, "the killed worker's cell was not run again")
        dask_results, failed = deterministic(self.path / "dask")
        self.assertEqual((len(dask_results), failed), (8, {}))

        serial = self.comparison(*matrix, "--serial", "--out", self.path / "serial",
                                 env=dict(self.env, FAKE_RENDERTOOL_SLEEP="0"))
        self.assertEqual(serial.returncode, 0, serial.stderr)
        serial_results, _ = deterministic(self.path / "serial")
        self.assertEqual(dask_results, serial_results)

    @unittest.skipUnless(APP and (APP / "rendertool").exists(), "needs the build's app folder")
    def test_tiny_rendertool_cells_on_the_local_cluster_match_a_serial_run(self):
        matrix = ["--scene", "scenes/cornell_box.gltf", "--bvh", "karras,ploc", "--resolution", "16x16",
                  "--spp", "1", "--max-depth", "2", "--repetitions", "1", "--warmup", "0",
                  "--rendertool", APP / "rendertool"]
        local = self.comparison(*matrix, "--out", self.path / "local", env=self.env)  # default: local cluster
        self.assertEqual(local.returncode, 0, local.stderr)
        serial = self.comparison(*matrix, "--serial", "--out", self.path / "serial", env=self.env)
        self.assertEqual(serial.returncode, 0, serial.stderr)
        local_results, _ = deterministic(self.path / "local")
        self.assertEqual(len(local_results), 2)
        self.assertTrue(all(rays for rays, _, _ in local_results.values()))
        self.assertEqual(local_results, deterministic(self.path / "serial")[0])


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=1)
