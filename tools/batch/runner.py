"""Runs cells and keeps their raw results.

Worker side, `run_cell(task)`: a plain dict in, a plain dict out (so that Dask can ship both): `warmup`
untimed then `repetitions` timed runs of `rendertool SCENE --timings-json ...`, each run's figures as one
record, and the first timed run's EXR. A sorted cell's task has `baseline_flags` (matrix.Cell.baseline_flags:
its flags without the sorting ones): every run of it, warm-up included, comes right after a run of those
flags, and each record adds that unsorted run's `baseline_stages`, `baseline_gpu_total_ms`,
`baseline_image_sha256` and `baseline_process_wall_ms`, a pair timed seconds apart. A rendertool-bench job
runs once: the bench takes its own warm-up and median.

Client side, `Store`: the results folder (build/comparison/<matrix>/ by default)

    results.jsonl  every record as one JSON line, append-only: a cell's repetitions are written together,
                   followed by a {"type": "cell", "status": "done"} line naming the same attempt; a cell
                   whose attempt has no such line (the run was interrupted while writing it) is run again
    runs.jsonl     one line per invocation: the matrix, the binary, its commit, the cells skipped and why
    summary.csv    per cell and stage: repetitions, median, min and max milliseconds (rebuilt from raw)
    images/        KEY.exr, the first timed image of each render cell

Cells are keyed by a hash of their options, the binary's commit and the device asked for
(matrix.Cell.key), so an interrupted run resumes where it stopped and a new commit runs everything anew.
"""
import collections
import csv
import datetime
import json
import os
import pathlib
import platform
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import uuid

from . import binary as binary_info
from . import exr
from . import matrix as matrix_mod
from . import scenes

def cpu_model():
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _tail(text, lines=3):
    return " | ".join(text.strip().splitlines()[-lines:])


def _worker_binary(task, name):
    """The binary this worker runs: $RENDERTOOL_BIN_DIR/NAME on a worker whose build lives elsewhere."""
    override = os.environ.get("RENDERTOOL_BIN_DIR")
    path = pathlib.Path(override) / name if override else pathlib.Path(task[name.replace("-", "_")])
    if not path.is_absolute():
        path = scenes.REPO / path
    return path


def _check_commit(path, expected):
    """A worker must run the commit the cell's key names, or its figures would be filed under another."""
    found = binary_info.parse_commit(
        subprocess.run([str(path), "--version"], capture_output=True, text=True, timeout=60).stdout)
    if found != expected:
        raise RuntimeError(f"{socket.gethostname()}: {path} is commit {found}, the run is for commit {expected}")


def _stages(report):
    stages = {}
    for stage in report.get("stages", []):
        entry = {"total_ms": stage["total_ms"], "count": stage["count"], "source": stage.get("source", ""),
                 "depth": stage.get("depth", stage["name"].count("/"))}
        for extra in ("rays", "mrays_per_s"):
            if extra in stage:
                entry[extra] = stage[extra]
        stages[stage["name"]] = entry
    return stages


def _base_record(task, kind):
    return {"type": kind, "key": task["key"], "attempt": task["attempt"], "kind": task["kind"],
            "cell": task["options"], "groups": task["groups"], "host": socket.gethostname(),
            "cpu_model": cpu_model(), "cpus": os.cpu_count(), "load_average": os.getloadavg()[0]}


def _render_once(command, task, rendertool, out_json):
    """Runs COMMAND once: (process wall ms, its timings report), refusing a failed run or another commit's."""
    started = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True, timeout=task.get("timeout"))
    wall_ms = (time.monotonic() - started) * 1e3
    if result.returncode != 0:
        raise RuntimeError(f"rendertool exited with status {result.returncode}: {_tail(result.stderr)}")
    with open(out_json) as f:
        report = json.load(f)
    if report.get("commit") != task["commit"]:
        raise RuntimeError(f"{rendertool} is now commit {report.get('commit')}, the run is for commit "
                           f"{task['commit']} (was it rebuilt during the run?)")
    return wall_ms, report


def _run_render(task):
    rendertool = _worker_binary(task, "rendertool")
    _check_commit(rendertool, task["commit"])
    scene = scenes.resolve(task["options"]["scene"])
    baseline_flags = task.get("baseline_flags")
    records, image = [], None
    with tempfile.TemporaryDirectory(prefix="rt-cell-") as tmp:
        def command(flags, name):
            out_exr, out_json = os.path.join(tmp, f"{name}.exr"), os.path.join(tmp, f"{name}.json")
            return [str(rendertool), str(scene), "-o", out_exr, "--timings-json", out_json, "-q",
                    "--no-scene-stats", *flags], out_exr, out_json

        sorted_run = command(task["flags"], "out")
        unsorted_run = command(baseline_flags, "unsorted") if baseline_flags is not None else None
        for run in range(task["warmup"] + task["repetitions"]):
            # The unsorted run first, then the sorted one: the pair's two frames are seconds apart.
            baseline = None
            if unsorted_run:
                base_wall_ms, base_report = _render_once(unsorted_run[0], task, rendertool, unsorted_run[2])
                if run >= task["warmup"]:
                    baseline = {"baseline_stages": _stages(base_report),
                                "baseline_gpu_total_ms": base_report.get("gpu_total_ms"),
                                "baseline_image_sha256": exr.pixel_hash(exr.read(unsorted_run[1])),
                                "baseline_process_wall_ms": base_wall_ms,
                                "baseline_command": [os.path.basename(unsorted_run[0][0]), *unsorted_run[0][1:2],
                                                     *baseline_flags]}
            wall_ms, report = _render_once(sorted_run[0], task, rendertool, sorted_run[2])
            if run < task["warmup"]:
                continue
            pixels = exr.read(sorted_run[1])
            record = _base_record(task, "rep")
            record.update({
                "rep": run - task["warmup"], "time": now(), "commit": report.get("commit"),
                "version": report.get("version"), "device": report.get("device", {}),
                "gpu_model": report.get("device", {}).get("name"), "options": report.get("options", {}),
                "process_wall_ms": wall_ms, "wall_ms": report.get("wall_ms"),
                "gpu_total_ms": report.get("gpu_total_ms"), "stages": _stages(report),
                "counters": report.get("counters", {}), "image_sha256": exr.pixel_hash(pixels),
                "command": [os.path.basename(sorted_run[0][0]), *sorted_run[0][1:2], *task["flags"]]})
            if baseline:
                record.update(baseline)
            records.append(record)
            if image is None:
                with open(sorted_run[1], "rb") as f:
                    image = f.read()
    return records, image


def _run_bench(task):
    bench = _worker_binary(task, "rendertool-bench")
    _check_commit(_worker_binary(task, "rendertool"), task["commit"])
    options = task["options"]
    command = [str(bench), options["bench"], "--json"]
    if options.get("quick") == "on":
        command.append("--quick")
    if options.get("device", "default") != "default":
        command += ["--device", options["device"]]
    env = dict(os.environ)
    if options.get("scenes"):
        env["RENDERTOOL_BENCH_SCENES"] = ":".join(str(scenes.resolve(s)) for s in options["scenes"].split(","))
    if options.get("configs"):
        env["RENDERTOOL_BENCH_BVH_CONFIGS"] = options["configs"]
    started = time.monotonic()
    result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=task.get("timeout"))
    figures = []
    for line in result.stdout.splitlines():
        try:
            figure = json.loads(line)
        except ValueError:
            continue
        if isinstance(figure, dict) and "metric" in figure:
            figures.append(figure)
    if not figures:
        raise RuntimeError(f"rendertool-bench {options['bench']} gave no figure (exit status "
                           f"{result.returncode}): {_tail(result.stderr)}")
    record = _base_record(task, "bench")
    record.update({"bench": options["bench"], "time": now(), "commit": task["commit"],
                   "returncode": result.returncode, "process_wall_ms": (time.monotonic() - started) * 1e3,
                   "figures": figures, "stderr_tail": _tail(result.stderr, 5)})
    return [record], None


def run_cell(task):
    """Runs one cell where this is called (a Dask worker or the client); never raises for a failed cell."""
    started = time.monotonic()
    try:
        records, image = (_run_bench if task["kind"] == "bench" else _run_render)(task)
        status, error = "done", None
    except Exception as failure:  # the cell failed; the run goes on and reports it
        records, image, status, error = [], None, "failed", str(failure)
    return {"key": task["key"], "attempt": task["attempt"], "status": status, "error": error,
            "records": records, "image": image, "host": socket.gethostname(),
            "seconds": time.monotonic() - started}


# --- the client side ----------------------------------------------------------------------------------

class Store:
    def __init__(self, directory):
        self.dir = pathlib.Path(directory)
        self.results = self.dir / "results.jsonl"
        self.runs = self.dir / "runs.jsonl"
        self.images = self.dir / "images"

    def load(self):
        """(records of finished cells by key, last failure by key) from results.jsonl."""
        lines = []
        if self.results.is_file():
            for line in self.results.read_text().splitlines():
                try:
                    lines.append(json.loads(line))
                except ValueError:
                    continue  # the half-written last line of an interrupted run
        done, failed, by_attempt = {}, {}, {}
        for line in lines:
            if line.get("type") == "cell":
                if line["status"] == "done":
                    done[line["key"]] = line["attempt"]
                    failed.pop(line["key"], None)
                elif line["key"] not in done:
                    failed[line["key"]] = line
            else:
                by_attempt.setdefault(line.get("attempt"), []).append(line)
        return {key: by_attempt.get(attempt, []) for key, attempt in done.items()}, failed

    def seconds_by_kind(self):
        """{kind: [seconds]} of the finished cells in the store, for estimates of a new run's time."""
        out = collections.defaultdict(list)
        if self.results.is_file():
            for line in self.results.read_text().splitlines():
                if '"type": "cell"' in line and '"status": "done"' in line:
                    try:
                        marker = json.loads(line)
                    except ValueError:
                        continue
                    out[marker.get("kind", "render")].append(marker["seconds"])
        return out

    def runs_log(self):
        if not self.runs.is_file():
            return []
        out = []
        for line in self.runs.read_text().splitlines():
            try:
                out.append(json.loads(line))
            except ValueError:
                continue
        return out

    def _append(self, path, lines):
        self.dir.mkdir(parents=True, exist_ok=True)
        # An interrupted write can leave a line without its newline; start on a fresh line after it.
        prefix = ""
        if path.is_file() and path.stat().st_size:
            with open(path, "rb") as f:
                f.seek(-1, os.SEEK_END)
                prefix = "" if f.read(1) == b"\n" else "\n"
        with open(path, "a") as f:
            f.write(prefix + "".join(json.dumps(line, sort_keys=True) + "\n" for line in lines))
            f.flush()
            os.fsync(f.fileno())

    def add(self, result, cell_description, commit, kind="render"):
        """Keeps one cell's result: its image, then its records and the line that marks it finished."""
        if result["image"]:
            self.images.mkdir(parents=True, exist_ok=True)
            partial = self.images / f"{result['key']}.partial.exr"
            partial.write_bytes(result["image"])
            partial.replace(self.images / f"{result['key']}.exr")
        marker = {"type": "cell", "key": result["key"], "attempt": result["attempt"], "status": result["status"],
                  "commit": commit, "kind": kind,
                  "error": result["error"], "host": result["host"], "seconds": result["seconds"],
                  "cell": cell_description, "time": now()}
        self._append(self.results, [*result["records"], marker])

    def log_run(self, entry):
        self._append(self.runs, [entry])


class Progress:
    """Cells done and an estimate of the time left, on stderr.

    A rendertool-bench job takes minutes where a render cell takes seconds, so each kind is estimated
    from its own mean: this run's cells of that kind, else those of earlier runs in the store, else the
    mean of everything finished so far. With several workers the sum is divided among them."""

    def __init__(self, tasks, resumed, history=None, parallel=1, stream=sys.stderr):
        self.left = collections.Counter(t["kind"] for t in tasks)
        self.total, self.done = len(tasks) + resumed, resumed
        self.history = {kind: list(times) for kind, times in (history or {}).items()}
        self.seconds = collections.defaultdict(list)
        self.parallel = max(1, parallel)
        self.started = time.monotonic()
        self.stream = stream

    def set_parallel(self, workers):
        self.parallel = max(1, workers)

    def estimate(self):
        everything = [t for times in self.seconds.values() for t in times]
        fallback = statistics.mean(everything) if everything else 0.0
        total = 0.0
        for kind, count in self.left.items():
            times = self.seconds.get(kind) or self.history.get(kind)
            total += count * (statistics.mean(times) if times else fallback)
        return total / self.parallel

    def update(self, task, seconds, text):
        self.done += 1
        self.left[task["kind"]] -= 1
        self.seconds[task["kind"]].append(seconds)
        elapsed = time.monotonic() - self.started
        print(f"comparison: {self.done}/{self.total} cells, {_clock(elapsed)} elapsed, about "
              f"{_clock(self.estimate())} left — {text}", file=self.stream, flush=True)


def _clock(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


def plan(matrix, rendertool, bench, store, repetitions=None, timeout=None):
    """(tasks to run, cells skipped with reasons, cells already done) for MATRIX against the binary."""
    info = binary_info.Binary(rendertool)
    done, _ = store.load()
    tasks, skipped, finished = [], [], 0
    for cell in matrix.cells():
        key = cell.key(info.commit)
        if cell.kind == "render":
            flags, reason = cell.render_flags(info)
        else:
            flags, reason = [], None if pathlib.Path(bench).exists() else f"{bench} does not exist"
        if reason:
            skipped.append({"key": key, "cell": cell.options, "groups": cell.groups, "reason": reason})
            continue
        wanted = repetitions or matrix.repetitions
        if key in done and (cell.kind == "bench" or sum(r["type"] == "rep" for r in done[key]) >= wanted):
            finished += 1  # a cell kept with fewer repetitions than now asked for runs again, whole
            continue
        task = {"key": key, "attempt": uuid.uuid4().hex[:12], "kind": cell.kind, "options": cell.options,
                "groups": cell.groups, "flags": flags, "commit": info.commit, "rendertool": str(rendertool),
                "rendertool_bench": str(bench), "warmup": matrix.warmup,
                "repetitions": repetitions or matrix.repetitions, "timeout": timeout,
                "describe": cell.describe()}
        baseline = cell.baseline_flags(flags) if cell.kind == "render" else None
        if baseline is not None:
            task["baseline_flags"] = baseline  # a sorted cell: each run paired with an unsorted one
            task["describe"] += " (paired)"
        tasks.append(task)
    return info, tasks, skipped, finished


def warn_skipped(skipped, stream=sys.stderr):
    """One warning per reason, with the number of cells it skips."""
    counts = {}
    for entry in skipped:
        counts[entry["reason"]] = counts.get(entry["reason"], 0) + 1
    for reason, count in counts.items():
        print(f"comparison: warning: {reason}: {count} cell{'s' if count > 1 else ''} skipped", file=stream)


def run_serial(tasks, on_result):
    for task in tasks:
        on_result(task, run_cell(task))


def write_summary(store, path=None):
    """summary.csv from the raw records: per render cell and stage, the spread over repetitions."""
    done, _ = store.load()
    path = pathlib.Path(path or store.dir / "summary.csv")
    axes = list(matrix_mod.AXES)
    extra = sorted({a for records in done.values() for r in records[:1] for a in r["cell"]} - set(axes)
                   - {"bench", "quick", "scenes", "configs"})
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["key", "groups", *axes, *extra, "device_name", "commit", "stage", "reps",
                         "median_ms", "min_ms", "max_ms"])
        for key, records in sorted(done.items(), key=lambda kv: kv[0]):
            reps = [r for r in records if r["type"] == "rep"]
            if not reps:
                continue
            cell = reps[0]["cell"]
            series = {"process_wall": [r["process_wall_ms"] for r in reps]}
            if all(r.get("gpu_total_ms") is not None for r in reps):
                series["gpu_total"] = [r["gpu_total_ms"] for r in reps]
            for name in reps[0]["stages"]:
                values = [r["stages"][name]["total_ms"] for r in reps if name in r["stages"]]
                series[name] = values
            for stage, values in series.items():
                writer.writerow([key, ";".join(reps[0]["groups"]), *(cell.get(a) or "" for a in axes),
                                 *(cell.get(a) or "" for a in extra), reps[0]["device"].get("name", ""),
                                 reps[0]["commit"], stage, len(values), f"{statistics.median(values):.6g}",
                                 f"{min(values):.6g}", f"{max(values):.6g}"])
    return path

