#!/usr/bin/python3
"""Batch timing runs of rendertool and the comparison report (tools/batch/).

    comparison.py run --preset quick --report docs/comparison.md   run the quick matrix, then write the report
    comparison.py run --scene scenes/cornell_box.gltf --bvh karras,ploc --resolution 64x48 --spp 1
    comparison.py run --preset full --scheduler tcp://HOST:8786     cells on remote Dask workers
    comparison.py report build/comparison/quick --out docs/comparison.md   from the raw results only
    comparison.py cells --preset full                               the cells, and those this binary skips
    comparison.py compare A.exr B.exr [--json]                      RMSE, relative MSE, max |diff|, SSIM

Results go to build/comparison/<matrix name>/ (results.jsonl, runs.jsonl, summary.csv, images/); a run
that is interrupted resumes where it stopped when started again with the same matrix and binary.
The interpreter is Debian's (/usr/bin/python3): numpy, matplotlib, distributed and skimage come from the
python3-* packages that tools/setup.sh installs.
"""
import argparse
import json
import pathlib
import socket
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from batch import matrix as matrix_mod  # noqa: E402
from batch import runner, scenes  # noqa: E402

BIN = scenes.REPO / "build" / "release" / "app"
AXIS_FLAGS = ("scene", "bvh", "sort", "sort_origin_bits", "sort_dir_bits", "packet_size", "sort_queues",
              "sort_from_bounce", "resolution", "spp", "max_depth", "device")


def add_matrix_arguments(parser):
    source = parser.add_argument_group("matrix (a preset, a file, or lists of values)")
    source.add_argument("--preset", help="quick or full (tools/batch/presets/)")
    source.add_argument("--matrix", type=pathlib.Path, help="a .toml or .json matrix file")
    source.add_argument("--name", default="cli", help="results folder name for a command-line matrix")
    for axis in AXIS_FLAGS:
        source.add_argument("--" + axis.replace("_", "-"), dest=axis, metavar="A,B,...",
                            help=f"values of the {axis} axis, comma-separated")
    source.add_argument("--repetitions", type=int, help="timed runs per cell (default: the matrix's, else 3)")
    source.add_argument("--warmup", type=int, default=1, help="untimed runs first, for a command-line matrix")
    parser.add_argument("--rendertool", type=pathlib.Path, default=BIN / "rendertool")
    parser.add_argument("--bench", type=pathlib.Path, default=BIN / "rendertool-bench")


def load_matrix(args):
    lists = {axis: getattr(args, axis) for axis in AXIS_FLAGS if getattr(args, axis)}
    chosen = sum(bool(x) for x in (args.preset, args.matrix, lists))
    if chosen != 1:
        raise matrix_mod.MatrixError("give exactly one of --preset, --matrix or axis lists such as --scene")
    if args.preset or args.matrix:
        return matrix_mod.load(args.preset or args.matrix)
    return matrix_mod.from_lists(args.name, lists, args.repetitions or 3, args.warmup)


def command_run(args):
    matrix = load_matrix(args)
    if args.repetitions is not None and args.repetitions < 1:
        raise matrix_mod.MatrixError("--repetitions must be at least 1")
    store = runner.Store(args.out or scenes.REPO / "build" / "comparison" / matrix.name)
    info, tasks, skipped, finished = runner.plan(matrix, args.rendertool, args.bench, store,
                                                 repetitions=args.repetitions, timeout=args.cell_timeout)
    runner.warn_skipped(skipped)
    total = len(tasks) + finished
    print(f"comparison: matrix {matrix.name}: {total} cells to keep ({finished} already done), "
          f"{len(skipped)} skipped; rendertool commit {info.commit}; results in {store.dir}", file=sys.stderr)
    backend = "serial" if args.serial else f"dask ({args.scheduler or f'local cluster, {args.workers} worker(s)'})"
    store.log_run({"event": "start", "time": runner.now(), "matrix": matrix.to_json(),
                   "rendertool": str(args.rendertool),
                   "version": info.version, "commit": info.commit, "backend": backend, "cells": total,
                   "to_run": len(tasks), "resumed": finished, "skipped": skipped, "host": socket.gethostname()})
    progress = runner.Progress(tasks, finished, store.seconds_by_kind())
    failures = []

    def on_result(task, result):
        store.add(result, task["describe"], task["commit"], task["kind"])
        if result["status"] != "done":
            failures.append((task["describe"], result["error"]))
            print(f"comparison: warning: {task['describe']} failed: {result['error']}", file=sys.stderr)
        progress.update(task, result["seconds"], task["describe"] + ("" if result["status"] == "done" else " (failed)"))

    started = time.monotonic()
    if tasks:
        if args.serial:
            runner.run_serial(tasks, on_result)
        else:
            from batch import dask_backend
            names = [name for _, name, _ in info.devices()] if not args.scheduler else []
            dask_backend.run(tasks, on_result, scheduler=args.scheduler, workers=args.workers,
                             local_device_names=names, on_workers=progress.set_parallel)
    summary = runner.write_summary(store)
    wall = time.monotonic() - started
    store.log_run({"event": "end", "time": runner.now(), "matrix_name": matrix.name, "commit": info.commit,
                   "backend": backend, "wall_s": wall, "ran": len(tasks), "failed": len(failures)})
    print(f"comparison: {len(tasks) - len(failures)} cells ran in {wall:.0f} s, {len(failures)} failed; "
          f"wrote {summary}", file=sys.stderr)
    if args.report:
        from batch import report
        report.write(args.report, [store.dir], compare_binary=args.compare)
    return 1 if failures else 0


def command_cells(args):
    matrix = load_matrix(args)
    store = runner.Store(args.out or scenes.REPO / "build" / "comparison" / matrix.name)
    info, tasks, skipped, finished = runner.plan(matrix, args.rendertool, args.bench, store)
    for task in tasks:
        print(f"{task['key']}  run   {task['describe']}")
    for entry in skipped:
        print(f"{entry['key']}  skip  {entry['reason']}")
    print(f"{len(tasks)} to run, {finished} done, {len(skipped)} skipped (commit {info.commit})")
    return 0


def command_report(args):
    from batch import report
    report.write(args.out, args.results, compare_binary=args.compare, plots=args.plots)
    return 0


def command_compare(args):
    from batch import compare
    figures = compare.compare(args.result, args.reference, args.compare)
    if args.json:
        print(json.dumps(figures))
    else:
        for name, value in figures.items():
            print(f"{name:14s} {value}")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    compare_default = BIN / "rendertool-compare"

    run = sub.add_parser("run", help="run a matrix (resumes an interrupted run)")
    add_matrix_arguments(run)
    run.add_argument("--out", type=pathlib.Path, help="results folder (default build/comparison/<matrix name>)")
    backend = run.add_mutually_exclusive_group()
    backend.add_argument("--serial", action="store_true", help="run the cells in this process, without Dask")
    backend.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="a running Dask scheduler")
    run.add_argument("--workers", type=int, default=1,
                     help="local Dask workers (default 1: one rendertool on lavapipe already uses every core)")
    run.add_argument("--cell-timeout", type=float, help="seconds one rendertool run may take (default: no limit)")
    run.add_argument("--report", type=pathlib.Path, help="then write the report (Markdown) here")
    run.add_argument("--compare", type=pathlib.Path, default=compare_default)

    cells = sub.add_parser("cells", help="list the matrix's cells and those the binary cannot run")
    add_matrix_arguments(cells)
    cells.add_argument("--out", type=pathlib.Path)

    rep = sub.add_parser("report", help="write the Markdown report from raw results only")
    rep.add_argument("results", nargs="+", type=pathlib.Path, help="results folders (build/comparison/NAME)")
    rep.add_argument("--out", type=pathlib.Path, required=True, help="the report's .md file")
    rep.add_argument("--plots", type=pathlib.Path, help="folder for the PNGs (default: beside the report)")
    rep.add_argument("--compare", type=pathlib.Path, default=compare_default)

    cmp_ = sub.add_parser("compare", help="compare two EXR images")
    cmp_.add_argument("result", type=pathlib.Path)
    cmp_.add_argument("reference", type=pathlib.Path)
    cmp_.add_argument("--json", action="store_true")
    cmp_.add_argument("--compare", type=pathlib.Path, default=compare_default)

    args = parser.parse_args()
    if getattr(args, "workers", 1) < 1:
        parser.error("--workers must be at least 1")
    try:
        return {"run": command_run, "cells": command_cells, "report": command_report,
                "compare": command_compare}[args.command](args)
    except (matrix_mod.MatrixError, RuntimeError, OSError, ValueError) as error:
        print(f"comparison: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("comparison: interrupted; finished cells are kept, run the same command again to resume",
              file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
