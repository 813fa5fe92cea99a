"""Cells handed to Dask distributed (Debian's python3-distributed).

Without a scheduler address this starts a local cluster of `workers` processes, one thread each. The
default is one worker: lavapipe runs every compute dispatch on all of the machine's cores, so a second
rendertool process at the same time would halve the first one's speed and both timings would be wrong.
More workers help only with several devices, or with workers on other machines:

    dask-scheduler --port 8786                                   # on any machine
    PYTHONPATH=tools dask-worker tcp://HOST:8786 --nthreads 1 --resources "device-llvmpipe=1"
    tools/comparison.py run --preset quick --scheduler tcp://HOST:8786

A worker runs from its own checkout of the same commit (PYTHONPATH=tools, from the repository root;
RENDERTOOL_BIN_DIR when its build is not build/release/app): it resolves the cells' scenes and binaries
itself, and refuses a cell when its rendertool is another commit. Cells that ask for a device (the
matrix's device axis) need the worker resource device-<name>, so they run only where that device is; a
cell of device "default" runs on any worker. A worker that dies loses nothing: the scheduler gives its
cells to another worker, and results are written only by this client, as each cell finishes.
"""
import logging
import re


def resource_name(device):
    """device-llvmpipe for the device axis value 'llvmpipe'; None for 'default' (any worker)."""
    if device in (None, "", "default"):
        return None
    return "device-" + re.sub(r"[^a-z0-9]+", "-", device.lower()).strip("-")


def local_resources(devices, local_device_names):
    """The local workers' resources: one per device of the matrix that some local device's name contains."""
    resources = {}
    for device in devices:
        name = resource_name(device)
        if name and any(device.lower() in local.lower() for local in local_device_names):
            resources[name] = 1
    return resources


def run(tasks, on_result, scheduler=None, workers=1, local_device_names=(), on_workers=None):
    """Runs TASKS (runner.run_cell's dicts) on Dask; calls on_result(task, result) as each one finishes
    and on_workers(count) once the cluster's workers are known."""
    from distributed import Client, LocalCluster, as_completed  # imported here: the serial path needs none

    from . import runner

    cluster = None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        devices = {t["options"].get("device", "default") for t in tasks}
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               resources=local_resources(devices, local_device_names) or None,
                               dashboard_address=None, silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        if scheduler:
            try:
                client.wait_for_workers(1, timeout=60)
            except TimeoutError:
                raise RuntimeError(f"no Dask worker joined the scheduler {scheduler} within 60 s") from None
        available = set()
        known = client.scheduler_info()["workers"]
        for info in known.values():
            available.update(info.get("resources", {}))
        if on_workers:
            on_workers(len(known))
        futures = {}
        for task in tasks:
            needed = resource_name(task["options"].get("device", "default"))
            if needed and needed not in available:
                # Dask would wait for such a worker for ever: say so now instead.
                on_result(task, {"key": task["key"], "attempt": task["attempt"], "status": "failed",
                                 "error": f"no worker has the resource {needed} (start one with "
                                          f"--resources \"{needed}=1\")",
                                 "records": [], "image": None, "host": "", "seconds": 0.0})
                continue
            future = client.submit(runner.run_cell, task, key=f"cell-{task['key']}-{task['attempt']}",
                                   resources={needed: 1} if needed else None, pure=False)
            futures[future] = task
        for future in as_completed(list(futures)):
            task = futures[future]
            try:
                result = future.result()
            except Exception as failure:  # e.g. KilledWorker: the scheduler gave up on the cell
                result = {"key": task["key"], "attempt": task["attempt"], "status": "failed",
                          "error": f"{type(failure).__name__}: {failure}", "records": [], "image": None,
                          "host": "", "seconds": 0.0}
            on_result(task, result)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
