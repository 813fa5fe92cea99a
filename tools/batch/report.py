"""Raw batch results into a Markdown report with tables and PNG plots (matplotlib, Agg backend).

It reads only what runner.Store keeps (results.jsonl, runs.jsonl, images/), so tables and plots can be
redrawn without running anything. Each section says which cells it uses; a section without data says
"not measured" and why (the option did not exist in the binary, the bench job did not run, ...), and
no figure is ever made up. Times are medians over a cell's repetitions; counters (rays per bounce,
triangles) come from the first repetition, as they do not depend on timing. A sorted cell's records carry
the unsorted run made just before each repetition (runner: baseline_stages); its sorted / unsorted ratios
are taken per repetition, within each pair, and summarized as median [min–max]. Only a sorted cell
without them is compared with the separate `off` cell, timed at another time.
"""
import collections
import datetime
import math
import os
import pathlib
import re
import statistics

from . import compare as compare_mod
from . import matrix as matrix_mod
from . import runner, scenes

# The frame's GPU stages in the order they run (pt/total/* sums a stage kind over the bounces).
FRAME_STAGES = ("bvh", "trace/gather", "pt/generate", "pt/total/queue", "pt/total/sort", "pt/total/extend",
                "pt/total/shade", "pt/total/shadow_queue", "pt/total/shadow_sort", "pt/total/shadow",
                "pt/accumulate", "pt/resolve")
HOST_STAGES = ("scene/load", "setup/pipelines", "setup/first-use", "scene/upload")
TRAVERSAL = ("extend", "shadow")
NOT_MEASURED = "*Not measured:"


def _median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def _fmt(value, digits=3):
    if value is None:
        return "–"
    if isinstance(value, str):
        return value
    if value == 0:
        return "0"
    if float(value).is_integer() and abs(value) < 1e15:
        return f"{int(value):,}"
    magnitude = abs(value)
    if magnitude >= 1000:
        return f"{value:,.0f}"
    return f"{value:.{max(0, digits - 1 - int(math.floor(math.log10(magnitude))))}f}" if magnitude >= 1e-3 \
        else f"{value:.2e}"


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(c) if not isinstance(c, str) else c for c in row) + " |" for row in rows]
    return "\n".join(lines)


# One bounce of a sorted render cell against unsorted runs (Report.break_even): ms are medians over the
# repetitions; ratio = (cost + after) / before. Paired (the cell's records carry the unsorted run made just
# before each repetition): ratio, low and high are the median, min and max of the per-repetition ratios.
# Not paired (against the separate `off` cell): the ratio of the medians, low and high from the repetitions'
# extremes (fastest stages against the slowest). cost is None where the bounce ran no sort stage.
BounceBalance = collections.namedtuple(
    "BounceBalance", "bounce rays cost before after saved ratio low high spread paired")
# A sorted render cell with what it is compared against: base is the `off` cell (None when paired or absent),
# frame the whole frame's sorted / unsorted ratio as (median, low, high) or None, frame_ms (unsorted, sorted).
SortedCell = collections.namedtuple("SortedCell", "cell base label balances paired frame frame_ms spread")


def _span_text(median, low, high, spread=True):
    """'median [low–high]', or the median alone without a spread."""
    if median is None:
        return "–"
    if spread and low is not None and high is not None:
        return f"{_fmt(median)} [{_fmt(low)}–{_fmt(high)}]"
    return _fmt(median)


def _ratio_text(balance):
    """A bounce's (sort + sorted) / unsorted, with its range over the repetitions when the cells have one."""
    return _span_text(balance.ratio, balance.low, balance.high, balance.spread)


def _frame_text(entry):
    return _span_text(*entry.frame, entry.spread) if entry.frame else "–"


def _stage_ms(stages, name):
    entry = stages.get(name)
    return entry["total_ms"] if entry else 0.0


def _sort_ms(stages, bounce_prefix):
    """One run's milliseconds of the sorting stages directly under BOUNCE_PREFIX (those named *sort*), or None."""
    found = [entry["total_ms"] for name, entry in stages.items() if name.startswith(bounce_prefix + "/")
             and "/" not in name[len(bounce_prefix) + 1:] and "sort" in name[len(bounce_prefix) + 1:]]
    return sum(found) if found else None


def _frame_of(stages, gpu_total_ms):
    """One run's frame GPU ms: the path tracer's `pt` stage, else the GPU total."""
    return stages["pt"]["total_ms"] if "pt" in stages else gpu_total_ms


def _bounces(stage_names):
    return sorted({int(n.split("/")[1][6:]) for n in stage_names if n.startswith("pt/bounce")
                   and n.split("/")[1][6:].isdigit()})


class CellResult:
    """One render cell's repetitions, reduced to medians."""

    def __init__(self, key, records):
        reps = [r for r in records if r["type"] == "rep"]
        first = reps[0]
        self.key = key
        self.cell = first["cell"]
        self.groups = first["groups"]
        self.scene = scenes.label(self.cell["scene"])
        self.device = first["device"].get("name", "?")
        self.driver = first["device"].get("driver_info", "")
        self.commit = first["commit"]
        self.counters = first["counters"]
        self.reps = len(reps)
        self.hashes = [r["image_sha256"] for r in reps]
        # A sorted cell's paired unsorted runs, one per repetition (runner: baseline_flags), when it has them.
        self.paired = all("baseline_stages" in r for r in reps)
        self.pairs = [(r["stages"], r.get("gpu_total_ms"), r["baseline_stages"], r.get("baseline_gpu_total_ms"))
                      for r in reps] if self.paired else []
        self.baseline_hashes = [r.get("baseline_image_sha256") for r in reps] if self.paired else []
        self.stage_names = list(first["stages"])
        self.stages = {}
        for name in self.stage_names:
            entries = [r["stages"][name] for r in reps if name in r["stages"]]
            self.stages[name] = {"median": _median([e["total_ms"] for e in entries]),
                                 "min": min(e["total_ms"] for e in entries),
                                 "max": max(e["total_ms"] for e in entries), "rays": entries[0].get("rays")}
        self.process_wall_ms = _median([r["process_wall_ms"] for r in reps])
        self.gpu_total_ms = _median([r.get("gpu_total_ms") for r in reps])
        self.host, self.cpu_model = first["host"], first["cpu_model"]
        self.cpus = first.get("cpus")
        self.load_average = _median([r.get("load_average") for r in reps])

    def ms(self, stage):
        entry = self.stages.get(stage)
        return entry["median"] if entry else None

    def rays(self, stage):
        entry = self.stages.get(stage)
        return entry["rays"] if entry else None

    @property
    def triangles(self):
        return self.counters.get("scene/triangles")

    def sort_stage_ms(self, bounce_prefix, which="median"):
        """Milliseconds (WHICH: median, min or max over the repetitions) of the sorting stages directly under
        BOUNCE_PREFIX (pt/bounceN): those named *sort*."""
        total, found = 0.0, False
        for name in self.stage_names:
            rest = name[len(bounce_prefix) + 1:] if name.startswith(bounce_prefix + "/") else None
            if rest and "/" not in rest and "sort" in rest:
                total += self.stages[name][which]
                found = True
        return total if found else None

    def stage_sum(self, names, which="median"):
        """The sum over NAMES of each stage's WHICH (median, min or max) ms; 0 for stages that did not run."""
        return sum(self.stages[n][which] for n in names if n in self.stages)

    def frame_ms(self):
        """(median, min, max) GPU ms of the path tracer's frame (the `pt` stage), else of the GPU total."""
        if "pt" in self.stages:
            s = self.stages["pt"]
            return s["median"], s["min"], s["max"]
        return self.gpu_total_ms, self.gpu_total_ms, self.gpu_total_ms

    def setting(self, *exclude):
        """The cell's options without EXCLUDE: cells that differ only there are compared."""
        return tuple(sorted((a, v) for a, v in self.cell.items() if a not in exclude)) + (("commit", self.commit),)


# rendertool-bench sort's case names (app/bench/bench_sort.cpp): the seed's two ray sets per scene, the path
# tracer's queues per bounce and sorter configuration, the extension rays of bounces 1-4 together (the goal
# figure), whole frames, and statistics of the queues captured from one render (configuration "queue").
_SEED_CASE = re.compile(r"^(?P<scene>[^/]+)/(?P<set>primary|soft-shadow x\d+) (?P<what>.+)$")
_QUEUE_CASE = re.compile(r"^(?P<scene>[^/]+)/bounce(?P<bounce>\d+)/(?P<queue>extension|shadow) (?P<config>\S+) "
                         r"(?P<what>.+)$")
_SPAN_CASE = re.compile(r"^(?P<scene>[^/]+)/bounces(?P<span>\d+-\d+)/extension (?P<config>\S+) (?P<what>.+)$")
_FRAME_CASE = re.compile(r"^(?P<scene>[^/]+)/frame (?P<config>\S+) (?P<what>.+)$")
_SORTED_NOTE = re.compile(r"sorted: ([-+0-9.eE]+|nan|inf)")
SORT_GOAL = 0.8  # the goal: (sort + sorted trace) / unsorted trace over the diffuse bounces
CAPTURED = "queue"  # the configuration name of the captured queues' statistics


# The fixed comparison with the literature. Only what the papers' abstracts and bibliographic records state
# is quoted (checked at diglib.eg.org, hgpu.org/?p=2076 and arxiv.org/abs/2506.11273); the papers' own
# tables were not at hand, so no per-scene figure of theirs is given.
LITERATURE = (
    "Garanzha and Loop, *Fast Ray Sorting and Breadth-First Packet Traversal for GPU Ray Tracing* (Eurographics "
    "2010, Computer Graphics Forum 29(2), 289-298, doi:10.1111/j.1467-8659.2009.01598.x), introduced the sorter "
    "this code follows: a hash per ray, compression of runs of equal hashes into chunks, a sort of the chunks, "
    "decompression, and packets. Their abstract reports the whole pipeline, sorting together with breadth-first "
    "frustum traversal of the packets, about 3x faster than an optimized depth-first ray tracer in one kernel with "
    "the same data and intersection routines, demonstrated on soft shadows from area lights, under CUDA on the "
    "GPUs of 2010: a figure for sorting and packet traversal together, not for sorting alone, the figure measured "
    "here. Meister, Bokšanský, Guthe and Bittner, *On Ray Reordering Techniques for Faster GPU Ray Tracing* (I3D "
    "2020, the ACM Symposium on Interactive 3D Graphics and Games, doi:10.1145/3384382.3384534; arXiv:2506.11273), "
    "compare sorting keys that are agnostic to the trace kernel in a wavefront path tracer whose trace kernels are "
    "NVIDIA's RTX ones, and propose a modification of an earlier key that uses an estimate of each ray's "
    "termination point, well suited to secondary rays; their abstract reports a 1.3-2.0x higher trace speed on "
    "recent GPUs, and that recovering the reordering's overhead in the hardware-accelerated trace phase is "
    "problematic (the faster trace does not readily pay for the sort). Which key ranked first in which scene is in "
    "their tables, not checked here. The settings differ from ours: both ran on GPUs, whose SIMT warps (32 lanes "
    "on NVIDIA's) gain from coherent rays through less divergence and more coalesced memory access, Garanzha and "
    "Loop with a packet (frustum) breadth-first traversal that only sorted rays make possible, Meister et al. with "
    "fixed-function traversal hardware. Unless the device named above is a GPU, rendertool's figures here come "
    "from lavapipe, a CPU device whose subgroups are 8 SIMD lanes wide (256-bit vectors), with a CPU's large "
    "caches, and whose cores run the sort's steps as well; its traversal is per ray (a stack per lane; a packet "
    "only decides which rays share a trace work-group), so sorting can buy only fuller SIMD lanes in the traversal "
    "loops and cache locality, and the break-even above is what that buys against what the sort costs."
)


class SortBench:
    """One `rendertool-bench sort --json` job's figures, by case (every key keeps the order of the output)."""

    def __init__(self, record):
        figures = record["figures"]
        self.device = figures[0].get("device", "?") if figures else "?"
        self.seed = {}  # (scene, ray set) -> {what: figure}
        self.queues = {}  # (scene, bounce, queue, configuration) -> {what: figure}
        self.captured = {}  # (scene, bounce, queue) -> {what: figure}
        self.spans = {}  # (scene, bounces "1-4", configuration) -> figure
        self.frames = {}  # (scene, configuration) -> figure
        self.scenes, self.configs = [], []
        for f in figures:
            case = f.get("case", "")
            seed, queue, span, frame = (pattern.match(case) for pattern in
                                        (_SEED_CASE, _QUEUE_CASE, _SPAN_CASE, _FRAME_CASE))
            if seed:
                scene = seed["scene"]
                self.seed.setdefault((scene, seed["set"]), {})[seed["what"]] = f
            elif queue and queue["config"] == CAPTURED:
                scene = queue["scene"]
                self.captured.setdefault((scene, int(queue["bounce"]), queue["queue"]), {})[queue["what"]] = f
            elif queue:
                scene, config = queue["scene"], queue["config"]
                key = (scene, int(queue["bounce"]), queue["queue"], config)
                self.queues.setdefault(key, {})[queue["what"]] = f
                if config not in self.configs:
                    self.configs.append(config)
            elif span:
                scene = span["scene"]
                self.spans[(scene, span["span"], span["config"])] = f
            elif frame:
                scene = frame["scene"]
                self.frames[(scene, frame["config"])] = f
            else:
                continue
            if scene not in self.scenes:
                self.scenes.append(scene)

    def __bool__(self):
        return bool(self.seed or self.queues or self.captured or self.spans or self.frames)

    def paired(self, scene, bounce, queue, config):
        """(sort + sorted trace) / unsorted trace of one queue, the median of paired rounds, or None."""
        f = self.queues.get((scene, bounce, queue, config), {}).get("sort+trace/unsorted paired")
        return f["value"] if f else None


def _value(figure):
    return figure["value"] if figure else None


def _change(figure):
    """'unsorted → sorted' of a figure whose value is the sorted one and whose baseline the unsorted one."""
    if not figure:
        return "–"
    if figure.get("baseline_value") is None:
        return _fmt(figure["value"])
    return f"{_fmt(figure['baseline_value'])} → {_fmt(figure['value'])}"


def _scramble_change(figure):
    """'queue order → sorted' of a scramble figure: the sorted value is in its note ('queue order; sorted: X')."""
    if not figure:
        return "–"
    match = _SORTED_NOTE.search(figure.get("note", ""))
    return f"{_fmt(figure['value'])} → {_fmt(float(match.group(1)))}" if match else _fmt(figure["value"])


def _is_auto(config):
    """Whether a sort mode or rendertool-bench sort configuration is auto's (it decides itself whether to sort)."""
    return str(config or "").startswith("auto")


def _listed(items, limit=12):
    """ITEMS joined with commas, the tail past LIMIT counted."""
    shown = ", ".join(items[:limit])
    return shown + (f" and {len(items) - limit} more" if len(items) > limit else "")


class Results:
    def __init__(self, folders):
        self.cells, self.bench, self.failed, self.skipped, self.runs = [], [], [], [], []
        self.images, self.older = {}, 0
        for folder in folders:
            store = runner.Store(folder)
            done, failed = store.load()
            log = store.runs_log()
            starts = [e for e in log if e.get("event", "start") == "start"]
            # The latest run's commit is the one reported: figures of older binaries stay in the raw file
            # but are not mixed in (their count is given). Without a run log, every commit is kept.
            commit = starts[-1]["commit"] if starts else None
            for key, records in done.items():
                if commit and records and records[0].get("commit") != commit:
                    self.older += 1
                    continue
                if any(r["type"] == "rep" for r in records):
                    self.cells.append(CellResult(key, records))
                    self.images[key] = store.images / f"{key}.exr"
                self.bench += [r for r in records if r["type"] == "bench"]
            self.failed += [f for f in failed.values() if not commit or f.get("commit") in (None, commit)]
            if starts:
                # The latest run decides what was skipped: an older binary's skips may have run since.
                self.skipped += [s for s in starts[-1].get("skipped", []) if s["key"] not in done]
            self.runs.append((str(folder), log))

    def bench_figures(self, kind):
        """The figures of the latest bench job of KIND (one per device)."""
        latest = {}
        for record in self.bench:
            if record["bench"] == kind:
                device = record["figures"][0].get("device", "?") if record["figures"] else "?"
                if device not in latest or record["time"] > latest[device]["time"]:
                    latest[device] = record
        return list(latest.values())

    def skipped_reasons(self, predicate=lambda s: True):
        reasons = collections.Counter(s["reason"] for s in self.skipped if predicate(s))
        return "; ".join(f"{r} ({n} cell{'s' if n > 1 else ''} skipped)" for r, n in reasons.items())


class Report:
    def __init__(self, results, plots_dir, link_prefix, compare_binary):
        self.r = results
        self.plots_dir = pathlib.Path(plots_dir)
        self.link_prefix = link_prefix
        self.compare_binary = compare_binary
        self.out = []

    # --- helpers ----------------------------------------------------------------------------------

    def add(self, *lines):
        self.out += lines

    def not_measured(self, why):
        self.add(f"{NOT_MEASURED} {why}*", "")

    def plot(self, name, draw):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        self.plots_dir.mkdir(parents=True, exist_ok=True)
        figure = draw(plt)
        path = self.plots_dir / f"{name}.png"
        figure.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(figure)
        self.add(f"![{name}]({self.link_prefix}{name}.png)", "")

    def baseline_cells(self):
        """Per scene setting, the cell without sorting, the first builder of karras, ploc, ... present, and of
        those the one with the fewest other options (a sorting group's off cell may add --batch-paths)."""
        order = ["karras", "karras-top-down", "split-list", "ploc"]
        chosen = {}
        for c in self.r.cells:
            if c.cell.get("sort") not in (None, "off"):
                continue
            group = (c.scene, c.cell.get("resolution"), c.cell.get("spp"), c.cell.get("max_depth"), c.device,
                     c.commit)
            rank = (order.index(c.cell.get("bvh")) if c.cell.get("bvh") in order else len(order),
                    sum(v is not None for v in c.cell.values()))
            if group not in chosen or rank < chosen[group][0]:
                chosen[group] = (rank, c)
        return [c for _, c in sorted(chosen.values(), key=lambda rc: (rc[1].scene, rc[1].cell.get("resolution") or ""))]

    # --- sections ---------------------------------------------------------------------------------

    def runs_section(self):
        self.add("## Runs", "")
        if not self.r.cells and not self.r.bench:
            self.not_measured("no finished cell in the given results folders")
            return
        devices = sorted({(c.device, c.driver, c.commit, c.host, c.cpu_model) for c in self.r.cells})
        self.add(_table(["device", "driver", "commit", "host", "CPU"], devices), "")
        rows = []
        for folder, log in self.r.runs:
            for entry in log:
                if entry.get("event") == "end":
                    rows.append([pathlib.Path(folder).name, entry["time"], entry["commit"], entry["backend"],
                                 str(entry["ran"]), str(entry["failed"]), _fmt(entry["wall_s"] / 60.0)])
        if rows:
            self.add("Each invocation of `tools/comparison.py run` on these results (a resumed run adds a row):",
                     "", _table(["results", "ended (UTC)", "commit", "backend", "cells run", "failed",
                                 "wall minutes"], rows), "")
        loads = [c.load_average for c in self.r.cells if c.load_average is not None]
        if loads:
            self.add(f"Load average (1 minute) when the timed runs ended: median {_fmt(statistics.median(loads))}, "
                     f"max {_fmt(max(loads))}, on {self.r.cells[0].cpus} CPUs. Above the CPU count, other "
                     "processes shared the machine and times are longer and noisier than on an idle one.", "")
        reps = sorted({c.reps for c in self.r.cells})
        self.add(f"{len(self.r.cells)} render cells ({'/'.join(map(str, reps))} timed repetitions each, after "
                 f"untimed warm-up runs), {len(self.r.bench)} rendertool-bench jobs, {len(self.r.failed)} failed, "
                 f"{len(self.r.skipped)} skipped by the binary's options" +
                 (f"; {self.r.older} cells of older commits are in the raw results but not here."
                  if self.r.older else "."), "")

    def stages_section(self):
        self.add("## Stage breakdown per scene", "")
        cells = self.baseline_cells()
        if not cells:
            self.not_measured("no render cell without sorting finished")
            return
        self.add("GPU milliseconds per frame (median over repetitions; min–max in brackets) of the cell without "
                 "sorting and with the first builder present (karras where it ran). `pt/total/*` sums a stage "
                 "kind over every bounce. Host stages are wall-clock set-up, outside the GPU total.", "")
        header = ["stage"] + [f"{c.scene} {c.cell.get('resolution', '')} {c.cell.get('spp', '?')}spp "
                              f"d{c.cell.get('max_depth', '?')} ({c.cell.get('bvh', '?')})" for c in cells]
        rows = []
        for stage in FRAME_STAGES + HOST_STAGES:
            if not any(stage in c.stages for c in cells):
                continue
            row = [f"`{stage}`"]
            for c in cells:
                s = c.stages.get(stage)
                if not s:
                    row.append("–")
                    continue
                share = f", {100 * s['median'] / c.gpu_total_ms:.0f}%" if c.gpu_total_ms and stage in FRAME_STAGES \
                    else ""
                row.append(f"{_fmt(s['median'])} [{_fmt(s['min'])}–{_fmt(s['max'])}]{share}")
            rows.append(row)
        rows.append(["GPU total"] + [_fmt(c.gpu_total_ms) for c in cells])
        rows.append(["process wall"] + [_fmt(c.process_wall_ms) for c in cells])
        rows.append(["rays (extension + shadow)"] + [_fmt(c.counters.get("pt/rays")) for c in cells])
        self.add(_table(header, rows), "")

        def draw(plt):
            fig, ax = plt.subplots(figsize=(8, 0.6 * len(cells) + 1.5))
            labels = [f"{c.scene} {c.cell.get('resolution', '')}" for c in cells]
            left = [0.0] * len(cells)
            for stage in FRAME_STAGES:
                widths = [c.ms(stage) or 0.0 for c in cells]
                if any(widths):
                    ax.barh(labels, widths, left=left, label=stage)
                    left = [a + b for a, b in zip(left, widths)]
            ax.set_xlabel("GPU ms per frame (median)")
            ax.invert_yaxis()
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
            ax.set_title("Where a frame's GPU time goes")
            return fig

        self.plot("stages", draw)

    @staticmethod
    def sort_options(c):
        """'sort=gl sort_origin_bits=2': a cell's sort mode and the sorting parameters it sets."""
        return f"sort={c.cell['sort']}" + "".join(
            f" {p}={c.cell[p]}" for p in matrix_mod.SORT_PARAMETERS if c.cell.get(p))

    def sort_label(self, c):
        return f"{c.scene} {c.cell.get('bvh')} {self.sort_options(c)}"

    def break_even(self):
        """Per sorted render cell, a SortedCell: per bounce a BounceBalance, and the whole frame's ratio.

        Paired cells (their records carry the unsorted run made just before each repetition) are compared
        repetition by repetition; a cell without them falls back to the separate cell that differs only by
        not sorting, whose repetitions ran at other times: its range takes the fastest repetition of each
        stage on one side and the slowest on the other."""
        baselines = {c.setting(*matrix_mod.SORT_PARAMETERS, "sort"): c for c in self.r.cells
                     if c.cell.get("sort") in (None, "off")}
        out = []
        for c in self.r.cells:
            if c.cell.get("sort") in (None, "off"):
                continue
            if c.paired:
                out.append(self.paired_balance(c))
                continue
            base = baselines.get(c.setting(*matrix_mod.SORT_PARAMETERS, "sort"))
            balances, frame, frame_ms = [], None, None
            spread = base is not None and min(c.reps, base.reps) > 1
            if base is not None:
                for b in _bounces(c.stage_names):
                    prefix = f"pt/bounce{b}"
                    names = [f"{prefix}/{k}" for k in TRAVERSAL]
                    cost = c.sort_stage_ms(prefix)
                    before, after = base.stage_sum(names), c.stage_sum(names)
                    ratio = low = high = None
                    if before:
                        ratio = ((cost or 0.0) + after) / before
                        fastest = (c.sort_stage_ms(prefix, "min") or 0.0) + c.stage_sum(names, "min")
                        slowest = (c.sort_stage_ms(prefix, "max") or 0.0) + c.stage_sum(names, "max")
                        low = fastest / base.stage_sum(names, "max")
                        high = slowest / base.stage_sum(names, "min") if base.stage_sum(names, "min") else None
                    balances.append(BounceBalance(b, c.rays(f"{prefix}/extend"), cost, before, after, before - after,
                                                  ratio, low, high, spread, False))
                (s_ms, s_lo, s_hi), (u_ms, u_lo, u_hi) = c.frame_ms(), base.frame_ms()
                if s_ms is not None and u_ms:
                    frame = (s_ms / u_ms, s_lo / u_hi if u_hi else None, s_hi / u_lo if u_lo else None)
                    frame_ms = (u_ms, s_ms)
            out.append(SortedCell(c, base, self.sort_label(c), balances, False, frame, frame_ms, spread))
        return out

    def paired_balance(self, c):
        """A paired cell's SortedCell: per bounce and for the frame, the median [min–max] over its repetitions
        of each repetition's sorted figure over the unsorted run just before it."""
        bounces = _bounces(set(c.stage_names) | {n for _, _, base, _ in c.pairs for n in base})
        balances = []
        for b in bounces:
            prefix = f"pt/bounce{b}"
            names = [f"{prefix}/{k}" for k in TRAVERSAL]
            costs, befores, afters, ratios = [], [], [], []
            for stages, _, base, _ in c.pairs:
                cost = _sort_ms(stages, prefix)
                before, after = sum(_stage_ms(base, n) for n in names), sum(_stage_ms(stages, n) for n in names)
                costs.append(cost)
                befores.append(before)
                afters.append(after)
                if before:
                    ratios.append(((cost or 0.0) + after) / before)
            ran = any(cost is not None for cost in costs)
            balances.append(BounceBalance(
                b, c.rays(f"{prefix}/extend"), _median([cost or 0.0 for cost in costs]) if ran else None,
                _median(befores), _median(afters), _median([x - y for x, y in zip(befores, afters)]),
                _median(ratios), min(ratios) if ratios else None, max(ratios) if ratios else None,
                len(ratios) > 1, True))
        frames = [(_frame_of(stages, total), _frame_of(base, base_total)) for stages, total, base, base_total in c.pairs]
        ratios = [s / u for s, u in frames if s is not None and u]
        frame = (_median(ratios), min(ratios), max(ratios)) if ratios else None
        frame_ms = (_median([u for _, u in frames]), _median([s for s, _ in frames])) if ratios else None
        return SortedCell(c, None, self.sort_label(c), balances, True, frame, frame_ms, c.reps > 1)

    def sorting_section(self):
        self.add("## Sorting: its cost per bounce against the traversal time it saves", "")
        entries = self.break_even()
        if not entries:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("sort") not in (None, "off"))
            self.not_measured(why or "the results hold no cell with sorting on")
            return
        paired = [e for e in entries if e.paired]
        unpaired = [e for e in entries if not e.paired and e.base is not None]
        text = ("Per sorted cell and bounce, the sorting stages' time (the scopes named `*sort*` directly under "
                "`pt/bounceN`: `sort` before extension rays, `shadow_sort` before shadow rays) against the "
                "traversal time saved (extension + shadow rays, unsorted minus sorted). Sorting pays for a bounce "
                "where the saving exceeds the cost (saved / cost above 1: the break-even), that is where "
                "(sort + sorted traversal) / unsorted traversal is below 1; a bounce without a sort stage (auto "
                "tracing a queue unsorted, or one before `--sort-from-bounce`) sorted nothing, and its ratio is "
                "only the difference between two runs.")
        if paired:
            reps = sorted({e.cell.reps for e in paired})
            text += (f" {len(paired)} of {len(entries)} sorted cells are paired: before each of their repetitions "
                     f"({'/'.join(map(str, reps))} per cell) the runner rendered the same command without sorting, "
                     "so each repetition gives one ratio of two frames rendered seconds apart, and the tables give "
                     "the median [min–max] of these paired ratios (ms columns: medians over the repetitions).")
        if unpaired:
            many = len(unpaired) > 1
            text += (f" {len(unpaired)} sorted cell{'s have' if many else ' has'} no paired runs and "
                     f"{'are' if many else 'is'} compared with the cell that differs only by not sorting (`off`), "
                     "timed at another time: ratios of the medians, in brackets from the fastest repetition of each "
                     "stage against the slowest one's.")
        self.add(text, "")
        mixed = bool(paired) and bool(unpaired)
        ratio_header = "(sort + sorted) / unsorted" + (", paired: median [min–max]" if paired and not unpaired else "")
        frame_header = "sorted / unsorted" + (", paired: median [min–max]" if paired and not unpaired else "")
        rows, frame_rows, plotted = [], [], []
        for e in entries:
            source = "paired runs" if e.paired else "`off` cell"
            if e.frame is None:
                frame_rows.append([e.label, "–", _fmt(e.cell.ms("pt")), "–", "no unsorted run to compare with"])
                continue
            frame_rows.append([e.label, _fmt(e.frame_ms[0]), _fmt(e.frame_ms[1]), _frame_text(e),
                               f"{source}, {e.cell.reps} repetitions" if e.paired else f"{source} (not paired)"])
            for b in e.balances:
                if b.cost is None:
                    continue  # nothing sorted there: Conclusions lists these as not counted
                rows.append([e.label, str(b.bounce), _fmt(b.rays),
                             _fmt(b.cost) if b.cost is not None else "no sort stage", _fmt(b.before), _fmt(b.after),
                             _fmt(b.saved), _fmt(b.saved / b.cost if b.cost else None),
                             "–" if b.cost is None else "yes" if b.ratio is not None and b.ratio < 1 else "no",
                             _ratio_text(b)] + ([source] if mixed else []))
            plotted.append((e.label, [(b.bounce, b.cost or 0.0, b.saved) for b in e.balances]))
        self.add("Whole frame (`pt`, GPU ms):", "",
                 _table(["cell", "unsorted", "sorted", frame_header, "unsorted from"], frame_rows), "")
        if rows:
            self.add(_table(["cell", "bounce", "extension rays", "sort ms", "traversal ms unsorted",
                             "traversal ms sorted", "saved ms", "saved / cost", "pays", ratio_header] +
                            (["unsorted from"] if mixed else []), rows), "")

            def draw(plt):
                fig, axes = plt.subplots(len(plotted), 1, figsize=(8, 2.2 * len(plotted) + 0.5), squeeze=False)
                for ax, (label, data) in zip(axes[:, 0], plotted):
                    xs = [b for b, _, _ in data]
                    ax.bar([x - 0.2 for x in xs], [cost for _, cost, _ in data], width=0.4, label="sort cost")
                    ax.bar([x + 0.2 for x in xs], [saved for _, _, saved in data], width=0.4,
                           label="traversal saved")
                    ax.axhline(0, color="black", linewidth=0.5)
                    ax.set_title(label, fontsize=8)
                    ax.set_ylabel("ms")
                ax.set_xlabel("bounce")
                axes[0, 0].legend(fontsize=7)
                return fig

            self.plot("sorting_break_even", draw)

    def sort_benches(self):
        """The latest rendertool-bench sort job per device, parsed; those without a figure it knows are left out."""
        if not hasattr(self, "_sort_benches"):
            self._sort_benches = [b for b in (SortBench(r) for r in self.r.bench_figures("sort")) if b]
        return self._sort_benches

    def sort_bench_missing(self):
        """Why there is no rendertool-bench sort figure: skipped, failed, gave nothing readable, or not asked for."""
        failed = [f for f in self.r.failed if f.get("cell") == "rendertool-bench sort"]
        if failed:
            return f"rendertool-bench sort failed: {failed[-1].get('error')}"
        why = self.r.skipped_reasons(lambda s: s["cell"].get("bench") == "sort")
        if why:
            return why
        if self.r.bench_figures("sort"):
            return "rendertool-bench sort ran but gave no figure of the cases this report reads"
        return "no rendertool-bench sort job in these results (the matrix has no [bench.sort])"

    def sort_bench_section(self):
        self.add("## Ray sorting: the seed's experiments and the path tracer's queues", "")
        benches = self.sort_benches()
        if not benches:
            self.not_measured(self.sort_bench_missing())
            return
        self.add("From `rendertool-bench sort --json` (app/bench/bench_sort.cpp), GPU timestamps. The seed's two "
                 "experiments: primary rays and 16 soft-shadow rays per primary hit, traced unsorted and in the "
                 "sorter's order by the same trace kernel, runs alternating. The path tracer: whole renders per "
                 "sorter configuration, each right after one without sorting (`off`), per bounce and queue the "
                 "sort's steps and the trace stage. Ratios are times over the unsorted trace's, below 1 faster; "
                 "'paired' figures are medians of the per-run ratios, steadier than a ratio of two medians on a "
                 "machine whose speed drifts. rays/chunk is the compression of equal hashes (Garanzha and Loop's "
                 "chunks). The goal on the diffuse bounces: (sort + sorted trace) / unsorted trace <= "
                 f"{SORT_GOAL:g}.", "")
        for index, bench in enumerate(benches):
            self.add(f"### On {bench.device}", "")
            self.sort_seed_table(bench)
            if not bench.queues:
                self.not_measured("the path tracer's queues: rendertool-bench sort gave none of their figures")
            for scene in bench.scenes:
                self.sort_queue_tables(bench, scene)
            self.sort_goal_lines(bench)
            self.sort_frame_table(bench)
            self.sort_plot(bench, "sort_per_bounce" + (f"_{index + 1}" if index else ""))

    def sort_seed_table(self, bench):
        if not bench.seed:
            self.not_measured("the seed's experiments: rendertool-bench sort gave none of their figures")
            return
        rows = []
        for (scene, ray_set), f in bench.seed.items():
            steps = [(what[5:], fig["value"]) for what, fig in f.items() if what.startswith("sort/")]
            sort_ms = _value(f.get("sort"))
            sort_text = _fmt(sort_ms) + (" (" + ", ".join(f"{name} {_fmt(ms)}" for name, ms in steps) + ")"
                                         if steps else "")
            trace = f.get("trace sorted")
            rows.append([scene, ray_set, _fmt(_value(f.get("rays"))), _fmt(_value(f.get("compression"))), sort_text,
                         _fmt(trace.get("baseline_value")) if trace else "–", _fmt(_value(trace)),
                         _fmt(_value(f.get("trace sorted/unsorted paired"))),
                         _fmt(_value(f.get("sort+sorted/unsorted paired"))), _change(f.get("nodes/ray sorted")),
                         _change(f.get("simd both loops sorted"))])
        self.add("The seed's experiments (sort ms with its steps; nodes per ray and the traversal loops' SIMD "
                 "utilization unsorted → sorted):", "",
                 _table(["scene", "rays", "n", "rays/chunk", "sort ms (steps)", "trace ms unsorted",
                         "trace ms sorted", "sorted / unsorted (paired)", "(sort + sorted) / unsorted (paired)",
                         "nodes/ray", "SIMD %"], rows), "")

    def sort_queue_tables(self, bench, scene):
        keys = sorted((k for k in bench.queues if k[0] == scene),
                      key=lambda k: (k[1], k[2] != "extension", bench.configs.index(k[3])))
        if keys:
            rows = []
            for key in keys:
                f = bench.queues[key]
                decision = f.get("decision")
                choice = ""
                if decision:
                    choice = ("sort" if decision["value"] >= 0.5 else "no sort") + \
                        (" (undecided)" if decision.get("note") == "undecided" else "")
                trace = f.get("trace")
                rows.append([str(key[1]), key[2], f"`{key[3]}`", _fmt(_value(f.get("rays"))),
                             _fmt(_value(f.get("compression"))), _fmt(_value(f.get("sort"))), _fmt(_value(trace)),
                             _fmt(trace.get("baseline_value")) if trace else "–",
                             _fmt(_value(f.get("trace/unsorted paired"))),
                             _fmt(_value(f.get("sort+trace/unsorted paired"))), choice])
            self.add(f"**{scene}**, the path tracer's queues per bounce and sorter configuration (`off` ms: the "
                     "unsorted trace of the same rounds; auto's choice is its decision for that queue):", "",
                     _table(["bounce", "queue", "configuration", "rays", "rays/chunk", "sort ms", "trace ms",
                             "off ms", "trace / off (paired)", "(sort + trace) / off (paired)", "auto's choice"],
                            rows), "")
        captured = sorted((k for k in bench.captured if k[0] == scene), key=lambda k: (k[1], k[2] != "extension"))
        if captured:
            rows = []
            for key in captured:
                f = bench.captured[key]
                n = next((fig.get("n") for fig in f.values() if fig.get("n") is not None), None)
                rows.append([str(key[1]), key[2], _fmt(n), _fmt(_value(f.get("compression"))),
                             _change(f.get("nodes/ray sorted")), _change(f.get("simd both loops sorted")),
                             _scramble_change(f.get("equal-key neighbours")),
                             _scramble_change(f.get("mean key distance"))])
            self.add(f"**{scene}**, the queues as one render left them (its first batch), unsorted → sorted with the "
                     "first configuration that is not auto; scramble: neighbours with equal keys, and the mean key "
                     "distance between neighbours as a share of the key range:", "",
                     _table(["bounce", "queue", "rays", "rays/chunk", "nodes/ray", "SIMD %",
                             "equal-key neighbours %", "mean key distance"], rows), "")

    def sort_goal_lines(self, bench):
        if not bench.spans:
            self.not_measured(f"the goal figure (bounces 1-4, extension rays) on {bench.device}")
            return
        lines = []
        for (scene, span, config), f in bench.spans.items():
            verdict = "met" if f["value"] <= SORT_GOAL else "missed"
            lines.append(f"- {scene}, `{config}`: (sort + trace) / unsorted trace of the extension rays over bounces "
                         f"{span} = {_fmt(f['value'])}: goal (<= {SORT_GOAL:g}) {verdict}")
        self.add("The goal, per scene and configuration (median of the paired rounds' ratios):", "", *lines, "")

    def sort_frame_table(self, bench):
        if not bench.frames:
            return
        configs = [c for c in bench.configs if any((s, c) in bench.frames for s in bench.scenes)]
        configs += [c for _, c in bench.frames if c not in configs]
        rows = [[scene] + [_fmt(_value(bench.frames.get((scene, c)))) for c in configs]
                for scene in bench.scenes if any((scene, c) in bench.frames for c in configs)]
        self.add("Whole frame (every `pt` stage, GPU ms) per configuration over the same frame with `--sort off`, "
                 "median of the paired renders' ratios:", "",
                 _table(["scene", *(f"`{c}`" for c in configs)], rows), "")

    def sort_plot(self, bench, name):
        scenes = [s for s in bench.scenes if any(k[0] == s for k in bench.queues)]
        if not scenes:
            return

        def draw(plt):
            fig, axes = plt.subplots(len(scenes), 2, figsize=(9, 2.6 * len(scenes) + 0.6), squeeze=False)
            for row, scene in zip(axes, scenes):
                for ax, queue in zip(row, ("extension", "shadow")):
                    for config in bench.configs:
                        points = sorted((k[1], bench.paired(*k)) for k in bench.queues
                                        if k[0] == scene and k[2] == queue and k[3] == config
                                        and bench.paired(*k) is not None)
                        if points:
                            ax.plot([b for b, _ in points], [v for _, v in points], marker="o", label=config)
                    ax.axhline(1.0, color="grey", linewidth=1, label="break-even")
                    ax.axhline(SORT_GOAL, color="green", linestyle="--", linewidth=1, label=f"goal {SORT_GOAL:g}")
                    ax.set_title(f"{scene}: {queue} rays", fontsize=9)
                    ax.set_xlabel("bounce")
                    ax.set_ylabel("(sort + trace) / unsorted")
            axes[0, 0].legend(fontsize=7)
            fig.suptitle(f"rendertool-bench sort on {bench.device}", fontsize=9)
            return fig

        self.plot(name, draw)

    def builders_section(self):
        self.add("## Builders: build time, SAH cost and render time", "")
        self.add("As Karras and Aila (2013) frame it, what counts is the total time to build and then trace: "
                 "T(R) = T_build + R / throughput. Build time is the `bvh` stage (GPU, median), throughput "
                 "the extension and shadow rays over their traversal time in the frame, SAH cost (C_t = C_i = "
                 "1, one triangle per leaf, relative to the root's area) and tree height come from "
                 "`rendertool-bench bvh` on the same mesh. 'Pays after' is the ray count R at which a builder's "
                 "total time drops below the fastest-building one's.", "")
        sah, height = {}, {}
        for record in self.r.bench_figures("bvh"):
            for f in record["figures"]:
                parts = f["case"].split("/")
                if len(parts) == 3 and parts[2] == "sah" and f["metric"] == "SAH":
                    sah[(parts[0], parts[1])] = f["value"]
                if len(parts) == 3 and parts[2] == "height":
                    height[(parts[0], parts[1])] = f["value"]
        by_scene = collections.defaultdict(list)
        for c in self.r.cells:
            if c.cell.get("sort") in (None, "off") and "builders" in c.groups:
                by_scene[(c.scene, c.cell.get("resolution"), c.device, c.commit)].append(c)
        if not by_scene:
            self.not_measured("no cell of a 'builders' group finished")
            return
        rows, curves = [], []
        for (scene, resolution, _, _), cells in sorted(by_scene.items()):
            builds = []
            for c in cells:
                rays = sum(c.rays(f"pt/total/{k}") or 0 for k in TRAVERSAL)
                traversal_ms = sum(c.ms(f"pt/total/{k}") or 0.0 for k in TRAVERSAL)
                throughput = rays / traversal_ms if traversal_ms else None  # rays per ms
                builds.append((c, c.ms("bvh"), throughput, rays))
            fastest = min(builds, key=lambda b: b[1] or math.inf)
            def config_sah(cell):
                return sah.get((matrix_mod.BENCH_BVH_CONFIG.get(cell.cell.get("bvh"), ""), scene))

            for c, build, throughput, rays in builds:
                config = matrix_mod.BENCH_BVH_CONFIG.get(c.cell.get("bvh"), "")
                pays = None
                if c is not fastest[0] and throughput and fastest[2] and throughput > fastest[2]:
                    pays = (build - fastest[1]) / (1 / fastest[2] - 1 / throughput)
                if c is fastest[0]:
                    verdict = "fastest build"
                elif config_sah(c) is not None and config_sah(c) == config_sah(fastest[0]):
                    # Karras's tree built three ways: a throughput difference would be the machine's noise.
                    verdict = "never (the same tree: equal SAH)"
                else:
                    verdict = f"{_fmt(pays / 1e6)} M rays" if pays is not None else "never"
                rows.append([scene, resolution or "", c.cell.get("bvh", "?"), _fmt(c.triangles), _fmt(build),
                             _fmt(sah.get((config, scene))) if (config, scene) in sah else "not measured",
                             _fmt(height.get((config, scene))) if (config, scene) in height else "–",
                             _fmt(throughput / 1e3 if throughput else None), _fmt(c.ms("pt")),
                             _fmt((build or 0) + (c.ms("pt") or 0)), verdict])
            curves.append((f"{scene} {resolution}", builds))
        self.add(_table(["scene", "image", "builder", "triangles", "build ms", "SAH cost", "height",
                         "Mrays/s", "render ms", "build + render ms", "pays after"], rows), "")
        if not sah:
            why = "no rendertool-bench bvh job in these results" if not self.r.bench_figures("bvh") else \
                "rendertool-bench bvh did not cover these scenes"
            self.not_measured(f"SAH cost: {why}")

        def draw(plt):
            fig, axes = plt.subplots(1, len(curves), figsize=(4.2 * len(curves), 3.4), squeeze=False)
            for ax, (label, builds) in zip(axes[0], curves):
                top = max(b[3] for b in builds) * 1000 or 1e6
                xs = [top * 10 ** (k / 20 - 3) for k in range(81)]
                for c, build, throughput, rays in builds:
                    if build is None or not throughput:
                        continue
                    ax.plot(xs, [build + x / throughput for x in xs], label=c.cell.get("bvh"))
                ax.axvline(builds[0][3], color="grey", linestyle=":", linewidth=1)
                ax.set_xscale("log")
                ax.set_yscale("log")
                ax.set_xlabel("rays traced (dotted: this frame's)")
                ax.set_ylabel("build + trace ms")
                ax.set_title(label, fontsize=9)
                ax.legend(fontsize=7)
            return fig

        self.plot("builders_total_time", draw)

    def scaling_section(self):
        self.add("## Scaling with triangle count", "")
        cells = [c for c in self.r.cells if "scaling" in c.groups and c.triangles]
        if not cells:
            why = "no cell of a 'scaling' group finished"
            failed = [f for f in self.r.failed if "make_scene" in str(f.get("cell", ""))]
            self.not_measured(why + (f" ({len(failed)} failed)" if failed else ""))
            return
        self.add("Generated scenes (tools/make_scene.py, instanced icospheres). Build throughput is triangles "
                 "over the `bvh` stage; trace throughput extension + shadow rays over their traversal time.", "")
        by_builder = collections.defaultdict(list)
        rows = []
        for c in sorted(cells, key=lambda c: (c.cell.get("bvh", ""), c.triangles)):
            rays = sum(c.rays(f"pt/total/{k}") or 0 for k in TRAVERSAL)
            traversal_ms = sum(c.ms(f"pt/total/{k}") or 0.0 for k in TRAVERSAL)
            mrays = rays / traversal_ms / 1e3 if traversal_ms else None
            mtris = c.triangles / c.ms("bvh") / 1e3 if c.ms("bvh") else None
            rows.append([c.scene, c.cell.get("bvh", "?"), _fmt(c.triangles), _fmt(c.ms("bvh")), _fmt(mtris),
                         _fmt(mrays), _fmt(c.ms("pt")), _fmt(c.ms("scene/load")),
                         _fmt(c.counters.get("bvh/build_peak_bytes", 0) / 2 ** 20)])
            by_builder[c.cell.get("bvh", "?")].append((c.triangles, c.ms("bvh"), mrays))
        self.add(_table(["scene", "builder", "triangles", "build ms", "build Mtris/s", "trace Mrays/s",
                         "render ms", "load ms", "build peak MiB"], rows), "")
        largest = max(c.triangles for c in cells)
        if largest < 9e6:
            self.not_measured(f"above {_fmt(largest)} triangles in these results (the full preset goes to "
                              f"~10.5M)")

        def draw(plt):
            fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.4))
            for builder, points in sorted(by_builder.items()):
                points.sort()
                a.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=builder)
                b.plot([p[0] for p in points], [p[2] for p in points], marker="o", label=builder)
            for ax, title in ((a, "BVH build ms"), (b, "trace Mrays/s")):
                ax.set_xscale("log")
                ax.set_xlabel("triangles")
                ax.set_title(title, fontsize=9)
                ax.legend(fontsize=7)
            a.set_yscale("log")
            return fig

        self.plot("scaling", draw)

    def images_section(self):
        self.add("## Image equality", "")
        self.add("Pixels are compared by a hash of the decoded EXR channels (the file's own bytes differ: "
                 "its header holds the run's timings). Sorting reorders rays, never their random numbers, so "
                 "every sort mode must give the unsorted image exactly.", "")
        groups = collections.defaultdict(list)
        for c in self.r.cells:
            groups[c.setting(*matrix_mod.SORT_PARAMETERS, "sort")].append(c)
        rows = []
        for cells in groups.values():
            base = next((c for c in cells if c.cell.get("sort") in (None, "off")), None)
            for c in cells:
                if c is base or base is None:
                    continue
                rows.append(self.compare_row(c, base, self.sort_options(c)))
        if rows:
            self.add_differing("Across sort modes (each against the same cell unsorted)", rows)
        else:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("sort") not in (None, "off"))
            self.not_measured("across sort modes: " + (why or "no scene setting ran with more than one sort mode"))
        paired = [c for c in self.r.cells if c.paired and c.cell.get("sort") not in (None, "off")]
        if paired:
            rows, same = [], 0
            for c in paired:
                matching = sum(a == b for a, b in zip(c.hashes, c.baseline_hashes))
                same += matching == c.reps
                rows.append([c.scene, f"{c.cell.get('bvh')} {self.sort_options(c)}",
                             "yes" if matching == c.reps else "no",
                             f"{matching} of {c.reps}"])
            self.add("Each sorted repetition against the unsorted run paired with it (the same command without "
                     f"sorting, just before it): {same} of {len(paired)} sorted cells gave the unsorted pixels in "
                     "every repetition" + ("." if same == len(paired) else
                                           "; a sort must never change pixels, so the others are a bug:"), "")
            if same != len(paired):
                self.add(_table(["scene", "cell", "identical", "repetitions identical"],
                                [row for row in rows if row[2] == "no"]), "")
        stable = [c for c in self.r.cells if len(set(c.hashes)) == 1]
        self.add(f"Across repetitions: {len(stable)} of {len(self.r.cells)} cells gave identical pixels in every "
                 "repetition (the same seed gives the same image)." +
                 ("" if len(stable) == len(self.r.cells) else " Not: " + ", ".join(
                     f"{c.scene} {c.cell.get('bvh')}" for c in self.r.cells if len(set(c.hashes)) > 1)), "")
        rows = []
        by_setting = collections.defaultdict(list)
        for c in self.r.cells:
            if c.cell.get("sort") in (None, "off"):
                by_setting[c.setting("bvh")].append(c)
        for cells in by_setting.values():
            base = next((c for c in cells if c.cell.get("bvh") == "karras"), None)
            for c in cells:
                if base is not None and c is not base:
                    rows.append(self.compare_row(c, base, f"bvh={c.cell.get('bvh')} vs karras"))
        if rows:
            self.add_differing("Across builders (each against karras; different trees can break ties between "
                               "equally near triangles differently, so small differences are expected)", rows)

    def add_differing(self, what, rows):
        """A comparison's identical cells as a count, the others as a table with their errors."""
        differing = [row for row in rows if row[2] != "yes"]
        text = f"{what}: {len(rows) - len(differing)} of {len(rows)} cells identical"
        if not differing:
            self.add(text + ".", "")
            return
        self.add(text + "; the others:", "",
                 _table(["scene", "cell", "identical", "RMSE", "rel. MSE", "max abs", "SSIM"], differing), "")

    def compare_row(self, c, base, label):
        identical = c.hashes[0] == base.hashes[0]
        figures = None
        if not identical:
            a, b = self.r.images.get(c.key), self.r.images.get(base.key)
            if a and b and a.is_file() and b.is_file() and self.compare_binary and \
                    pathlib.Path(self.compare_binary).exists():
                try:
                    figures = compare_mod.compare(a, b, self.compare_binary)
                except (RuntimeError, ValueError, OSError) as error:
                    return [c.scene, label, "no", f"comparison failed: {error}", "", "", ""]
        if identical:
            return [c.scene, label, "yes", "0", "0", "0", "1"]
        if figures is None:
            return [c.scene, label, "no", "images or rendertool-compare missing", "", "", ""]
        return [c.scene, label, "no", _fmt(figures["rmse"]), _fmt(figures["relative_mse"]),
                _fmt(figures["max_abs"]), f"{figures['ssim']:.5f}"]

    def mitsuba_section(self):
        self.add("## rendertool against Mitsuba 3", "")
        records = self.r.bench_figures("render")
        if not records:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("bench") == "render")
            self.not_measured(why or "no rendertool-bench render job in these results")
            return
        self.add("From `rendertool-bench render --json`: both renderers on the same scenes reduced to their "
                 "diffuse and emissive parts, at the same resolution, spp and depth; Mitsuba's llvm_ad_rgb on "
                 "every core. Error is the relative MSE against a high-spp Mitsuba image; z below 4 means the "
                 "two means agree within the noise.", "")
        for record in records:
            figures = {(f["case"], f["metric"]): f for f in record["figures"]}
            cases = sorted({case for case, metric in figures if metric == "gpu_ms"})
            rows = []
            for case in cases:
                t = figures[(case, "gpu_ms")]
                err = figures.get((case, "relmse_vs_mitsuba_reference"))
                z = figures.get((case, "mean_difference_z"))
                rows.append([case, t.get("note", ""), _fmt(t["value"]), _fmt(t.get("baseline_value")),
                             _fmt(t["value"] / t["baseline_value"]) if t.get("baseline_value") else "–",
                             _fmt(err["value"]) if err else "–",
                             _fmt(err.get("baseline_value")) if err else "–", _fmt(z["value"]) if z else "–"])
            self.add(_table(["scene", "job", "rendertool ms", "Mitsuba ms", "time ratio", "rel. MSE ours",
                             "rel. MSE Mitsuba", "mean z"], rows), "")
            if not any(r[3] != "–" for r in rows):
                self.not_measured("Mitsuba's side: rendertool-bench render ran without Mitsuba (it needs "
                                  "build/mitsuba-venv: tools/mitsuba_setup.sh)")

    def embree_section(self):
        self.add("## Our traversal against Embree on identical rays", "")
        records = self.r.bench_figures("trace")
        if not records:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("bench") == "trace")
            self.not_measured(why or "no rendertool-bench trace job in these results")
            return
        self.add("From `rendertool-bench trace --json`: the same primary, diffuse and shadow rays traced by our "
                 "GPU kernels (on the LBVH, the PLOC tree and a CPU SAH tree) and by Embree 3 on the CPU. "
                 "Embree's columns are rtcIntersect1/8/16 for closest hits and rtcOccluded1/8/16 for shadow "
                 "rays. 'paired' is the median of Embree ms / ours over alternating runs against 1-ray Embree "
                 "on 2 threads (the steadier figure).", "")
        for record in records:
            rows = collections.OrderedDict()
            for f in record["figures"]:
                case = f["case"]
                if f["metric"] == "Mrays/s" and "baseline" in f and " loop=" not in case:
                    row = rows.setdefault(case, {})
                    row["ours"] = f["value"]
                    # embree_rtcIntersect8_2t and embree_rtcOccluded8_2t (shadow rays) share a column.
                    row[f["baseline"].replace("Occluded", "Intersect")] = f["baseline_value"]
                elif case.endswith("-paired"):
                    rows.setdefault(case.split(" speed-vs-")[0], {})["paired"] = f["value"]
                elif case.endswith(" agreement"):
                    rows.setdefault(case[:-len(" agreement")], {})["agreement"] = f["value"]
            variants = ["embree_rtcIntersect1_1t", "embree_rtcIntersect1_2t", "embree_rtcIntersect8_2t",
                        "embree_rtcIntersect16_2t"]
            table = [[case, _fmt(v.get("ours")), *(_fmt(v.get(name)) for name in variants), _fmt(v.get("paired")),
                      _fmt(v.get("agreement"))] for case, v in rows.items()]
            self.add(_table(["rays and tree", "ours Mrays/s", "Embree 1 thread", "Embree 2 threads",
                             "Embree x8 2t", "Embree x16 2t", "paired (Embree ms / ours)", "% agree"], table), "")

    def conclusions_section(self):
        self.add("## Conclusions", "")
        benches = self.sort_benches()
        entries = self.break_even()
        devices = sorted({e.cell.device for e in entries} | {b.device for b in benches})
        if not devices:
            self.not_measured("conclusions on sorting: no sorted render cell and no rendertool-bench sort figure "
                              f"({self.sort_bench_missing()})")
        else:
            self.add("Generated from the figures above, not typed in: each line names where its numbers come from.",
                     "")
        for device in devices:
            self.add(f"### On {device}", "")
            bench = next((b for b in benches if b.device == device), None)
            lines = self.bench_conclusions(bench) if bench else \
                [f"- rendertool-bench sort: not measured on this device ({self.sort_bench_missing()})."]
            lines += self.render_conclusions([e for e in entries if e.cell.device == device])
            lines.append(self.auto_conclusion([e for e in entries if e.cell.device == device], device))
            self.add(*lines, "")
        self.add("### Against the literature", "", LITERATURE, "")

    def bench_conclusions(self, bench):
        """Lines on where sorting paid in rendertool-bench sort: per queue, its best configuration's ratio. auto
        (any configuration named auto*) decides per queue whether to sort, so it is never counted as sorting
        that paid: its decisions and frame are a line of their own."""
        lines = []
        best = {}  # (scene, bounce, queue) -> (configuration, ratio)
        wins = collections.Counter()
        for (scene, bounce, queue, config) in bench.queues:
            ratio = bench.paired(scene, bounce, queue, config)
            if ratio is None or _is_auto(config):
                continue
            wins[config] += 0
            if ratio < 1:
                wins[config] += 1
            if (scene, bounce, queue) not in best or ratio < best[(scene, bounce, queue)][1]:
                best[(scene, bounce, queue)] = (config, ratio)

        def name(key):
            return f"{key[0]} bounce {key[1]} {key[2]}"

        paid = sorted(((k, v) for k, v in best.items() if v[1] < 1), key=lambda kv: kv[1][1])
        unpaid = sorted(((k, v) for k, v in best.items() if v[1] >= 1), key=lambda kv: kv[1][1])
        source = ("rendertool-bench sort: (sort + sorted trace) / unsorted trace of the queue's best "
                  "configuration below 1, auto not counted; medians of paired rounds, the bench keeps no spread")
        if paid:
            key, (config, ratio) = paid[0]
            lines.append(f"- **Sorting paid** for {len(paid)} of {len(best)} queues ({source}): " +
                         _listed([f"{name(k)} (`{c}` {_fmt(r)})" for k, (c, r) in paid]) +
                         f". Best: {_fmt(ratio)}, {name(key)} with `{config}`.")
        elif best:
            key, (config, ratio) = unpaid[0]
            lines.append(f"- **Sorting paid for none** of {len(best)} queues ({source}); the nearest: {name(key)} "
                         f"with `{config}`, {_fmt(ratio)}.")
        if unpaid:
            lines.append(f"- **It did not pay** for {len(unpaid)} of {len(best)} queues (no configuration but auto "
                         "below 1): " + _listed([f"{name(k)} (best `{c}` {_fmt(r)})" for k, (c, r) in unpaid]) + ".")
        if not best:
            lines.append("- rendertool-bench sort gave no figure of a sorting configuration's queues (auto aside) "
                         "on this device.")
        if wins:
            total = collections.Counter(k[3] for k in bench.queues if bench.paired(*k) is not None)
            lines.append("- Queues where each configuration paid: " +
                         ", ".join(f"`{c}` {wins[c]} of {total[c]}" for c in bench.configs if c in wins) + ".")
        seed = []
        for (scene, ray_set), f in bench.seed.items():
            ratio = _value(f.get("sort+sorted/unsorted paired"))
            if ratio is not None:
                seed.append(f"{scene} {ray_set} {_fmt(ratio)} ({'paid' if ratio < 1 else 'did not pay'})")
        if seed:
            lines.append("- The seed's experiments, (sort + sorted trace) / unsorted trace, paired: " +
                         _listed(seed) + ".")
        met = [f"{s} `{c}` ({_fmt(f['value'])})" for (s, _, c), f in bench.spans.items() if f["value"] <= SORT_GOAL]
        missed = [f"{s} `{c}` ({_fmt(f['value'])})" for (s, _, c), f in bench.spans.items()
                  if f["value"] > SORT_GOAL]
        if met or missed:
            lines.append(f"- The goal (<= {SORT_GOAL:g} over the extension rays of bounces 1-4): " +
                         "; ".join(part for part in (
                             ("met by " + _listed(met)) if met else "met by none",
                             ("missed by " + _listed(missed)) if missed else "") if part) + ".")
        frames = [f"{s} `{c}` {_fmt(f['value'])}" for (s, c), f in bench.frames.items() if not _is_auto(c)]
        if frames:
            lines.append("- Whole frames against `--sort off` (paired): " + _listed(frames) + ".")
        lines += self.bench_auto_lines(bench)
        return lines

    def bench_auto_lines(self, bench):
        """auto's per-queue decisions in rendertool-bench sort, with each queue's paired ratio, and its frames."""
        lines = []
        for config in [c for c in bench.configs if _is_auto(c)] + \
                sorted({c for _, c in bench.frames if _is_auto(c) and c not in bench.configs}):
            queues = sorted((k for k in bench.queues if k[3] == config), key=lambda k: (k[0], k[1], k[2] != "extension"))
            decided, shown = 0, []
            for key in queues:
                f = bench.queues[key]
                decision = f.get("decision")
                if decision:
                    choice = "sort" if decision["value"] >= 0.5 else "no sort"
                    decided += choice == "sort"
                    choice += ", undecided" if decision.get("note") == "undecided" else ""
                else:
                    choice = "no decision given"
                shown.append(f"{key[0]} bounce {key[1]} {key[2]} ({choice}, {_fmt(bench.paired(*key))})")
            parts = []
            if queues:
                parts.append(f"sorted {decided} of {len(queues)} queues ((sort + trace) / unsorted trace, paired): " +
                             _listed(shown))
            frames = []
            for (scene, c), f in bench.frames.items():
                if c != config:
                    continue
                others = [f"`{o}` {_fmt(g['value'])}" for (s, o), g in bench.frames.items()
                          if s == scene and not _is_auto(o)]
                frames.append(f"{scene} {_fmt(f['value'])}" + (f" ({', '.join(others)})" if others else ""))
            if frames:
                parts.append("whole frame against `--sort off` (paired): " + _listed(frames))
            if parts:
                lines.append(f"- **`{config}`** in rendertool-bench sort (decides per queue, so not counted above): " +
                             "; ".join(parts) + ".")
        return lines

    def render_conclusions(self, entries):
        """Lines on where sorting paid in the matrix's render cells, with the spread over their repetitions: only
        bounces where a sort stage ran, and never auto's (Report.auto_conclusion)."""
        compared = [e for e in entries if e.frame is not None or any(b.ratio is not None for b in e.balances)]
        counted = [e for e in compared if not _is_auto(e.cell.cell.get("sort"))]
        rows = [(e.label, b) for e in counted for b in e.balances if b.ratio is not None and b.cost is not None]
        sortless = [(e.label, b) for e in counted for b in e.balances if b.ratio is not None and b.cost is None]
        if not rows:
            return ["- Render cells: no bounce of a sorted cell (auto aside) ran a sort stage and had an unsorted "
                    "run to compare with on this device, so no break-even from the matrix."]
        reps = sorted({e.cell.reps for e in counted})
        paid = sorted((r for r in rows if r[1].ratio < 1), key=lambda r: r[1].ratio)
        unpaid = sorted((r for r in rows if r[1].ratio >= 1), key=lambda r: r[1].ratio)
        clear = [r for r in paid if r[1].spread and r[1].high is not None and r[1].high < 1]
        spread = any(b.spread for _, b in rows)
        paired = sum(b.paired for _, b in rows)
        how = []
        if paired:
            how.append("paired: median [min–max] of each repetition's ratio to the unsorted run just before it"
                       if spread else "paired with the unsorted run just before each repetition")
        if paired < len(rows):
            how.append("against the `off` cell" + (", in brackets from the repetitions' fastest and slowest stages"
                                                   if spread else ""))
        lines = []
        counts = str(reps[0]) if len(reps) == 1 else f"{reps[0]} to {reps[-1]}"
        source = (f"the matrix's render cells but auto, {counts} repetitions each, bounces where a sort ran, from the "
                  "break-even table: (sort + sorted traversal) / unsorted traversal below 1; " + "; ".join(how))
        if paid:
            lines.append(f"- **Sorting paid** for {len(paid)} of {len(rows)} bounces ({source}): " +
                         _listed([f"{label} bounce {b.bounce} {_ratio_text(b)}" for label, b in paid]) + "." +
                         (f" Beyond the spread (the whole range below 1): {len(clear)} of them." if spread else ""))
        else:
            lines.append(f"- **Sorting paid for none** of {len(rows)} bounces ({source}).")
        if unpaid:
            lines.append(f"- **It did not pay** for {len(unpaid)} of {len(rows)} bounces of the render cells: " +
                         _listed([f"{label} bounce {b.bounce} {_ratio_text(b)}" for label, b in unpaid], 8) + ".")
        if sortless:
            ratios = [b.ratio for _, b in sortless]
            many = len(sortless) > 1
            span = f"{_fmt(min(ratios))} to {_fmt(max(ratios))}" if many else _fmt(ratios[0])
            lines.append(f"- Not counted: {len(sortless)} bounce{'s' if many else ''} of these cells ran no sort "
                         f"stage (nothing sorted there), so {'their' if many else 'its'} sorted / unsorted traversal, "
                         f"{span}, is only the difference between two runs: " +
                         _listed([f"{label} bounce {b.bounce} {_ratio_text(b)}" for label, b in sortless], 6) + ".")
        return lines

    def auto_conclusion(self, entries, device):
        """auto's render cells on their own: per scene setting its frame against its paired `--sort off` run and
        against gl's paired ratio (within the noise where the min–max ranges overlap), and the bounces where it
        ran a sort stage. An auto cell without paired runs falls back to the separate off and gl cells."""
        verdicts, fallback = [], []
        gl = {e.cell.setting(*matrix_mod.SORT_PARAMETERS, "sort"): e for e in entries
              if e.cell.cell.get("sort") == "gl" and not any(e.cell.cell.get(p) for p in matrix_mod.SORT_PARAMETERS)}
        for e in entries:
            if not _is_auto(e.cell.cell.get("sort")):
                continue
            c = e.cell
            label = f"{c.scene} {c.cell.get('bvh')} {c.cell.get('resolution') or ''}".rstrip() + "".join(
                f" {p}={c.cell[p]}" for p in matrix_mod.SORT_PARAMETERS if c.cell.get(p))
            if not e.paired:
                fallback.append(e)
                continue
            if e.frame is None:
                verdicts.append(f"{label}: no frame figure")
                continue
            median, low, high = e.frame
            if not e.spread:
                against_off = "one repetition, no spread to judge by"
            elif low <= 1 <= high:
                against_off = "within the noise of off"
            else:
                against_off = ("faster" if high < 1 else "slower") + " than off beyond the noise"
            text = f"{label}: auto / off {_frame_text(e)}, {against_off}"
            other = gl.get(c.setting(*matrix_mod.SORT_PARAMETERS, "sort"))
            if other is not None and other.frame is not None:
                g_median, g_low, g_high = other.frame
                if not (e.spread and other.spread):
                    against_gl = "one repetition, no spread to judge by"
                elif low <= g_high and g_low <= high:
                    against_gl = "within the noise of gl"
                else:
                    against_gl = ("faster" if median < g_median else "slower") + " than gl beyond the noise"
                text += (f"; gl / off {_frame_text(other)}" + (" (not paired)" if not other.paired else "") +
                         f", auto {against_gl}")
            else:
                text += "; no gl cell at the same setting"
            sorted_bounces = [b for b in e.balances if b.cost is not None]
            if sorted_bounces:
                text += (f"; a sort stage ran in {len(sorted_bounces)} of {len(e.balances)} bounces (" + ", ".join(
                    f"bounce {b.bounce} {_ratio_text(b)}" for b in sorted_bounces) + ")")
            elif e.balances:
                text += f"; no sort stage ran in any of its {len(e.balances)} bounces (it traced every queue unsorted)"
            verdicts.append(text)
        lines = []
        if verdicts:
            lines.append("- **auto** (render cells; not counted as sorting that paid above, since it decides per "
                         "bounce and queue whether to sort; whole frame `pt` GPU ms over the unsorted run paired with "
                         "each repetition, median [min–max] of the per-repetition ratios; within the noise where "
                         "the ratio's range holds 1 (against off) or overlaps gl's paired range): " +
                         _listed(verdicts, 8) + ".")
        if fallback:
            lines.append(self.auto_unpaired_conclusion(device, {e.cell.key for e in fallback}))
        if not lines:
            lines.append("- **auto**: not measured on this device (no sorted render cell with --sort auto).")
        return "\n".join(lines)

    def auto_unpaired_conclusion(self, device, keys):
        """For auto cells without paired runs: whether auto's frame stayed within the repetitions' spread of the
        better of the separate off and gl cells."""
        by_setting = collections.defaultdict(dict)
        for c in self.r.cells:
            if c.device != device or any(c.cell.get(p) for p in matrix_mod.SORT_PARAMETERS):
                continue
            mode = c.cell.get("sort") or "off"
            if mode in ("off", "gl") or (mode == "auto" and c.key in keys):
                by_setting[c.setting(*matrix_mod.SORT_PARAMETERS, "sort")][mode] = c
        verdicts, within = [], 0
        for cells in [cells for cells in by_setting.values() if len(cells) == 3]:
            auto = cells["auto"]
            better = min((cells["off"], cells["gl"]), key=lambda c: c.frame_ms()[0] or math.inf)
            (a, a_lo, a_hi), (b, b_lo, b_hi) = auto.frame_ms(), better.frame_ms()
            if None in (a, b):
                continue
            label = f"{auto.scene} {auto.cell.get('bvh')} {auto.cell.get('resolution', '')}".rstrip()
            text = (f"{label}: auto {_fmt(a)} [{_fmt(a_lo)}–{_fmt(a_hi)}], {better.cell.get('sort') or 'off'} "
                    f"{_fmt(b)} [{_fmt(b_lo)}–{_fmt(b_hi)}]")
            if min(auto.reps, better.reps) < 2:
                verdicts.append(f"{text}: one repetition, no spread to judge by ({_fmt(a / b)} of it)")
            elif a_lo <= b_hi and b_lo <= a_hi:
                within += 1
                verdicts.append(f"{text}: within the noise")
            elif a > b:
                verdicts.append(f"{text}: slower beyond the noise ({_fmt(a / b)} of it)")
            else:
                within += 1
                verdicts.append(f"{text}: faster beyond the noise ({_fmt(a / b)} of it)")
        if not verdicts:
            return (f"- **auto without paired runs** ({len(keys)} cell{'s' if len(keys) > 1 else ''}): no scene "
                    "setting ran off, gl and auto at the default sorting parameters, so no comparison.")
        return ("- **auto without paired runs against the better of off and gl** (separate cells, timed apart on a "
                "machine whose speed drifts; whole frame `pt` GPU ms, median [min–max] over the repetitions; within "
                "the noise where the two ranges overlap): auto stayed within the noise of the better mode, or beat "
                f"it, in {within} of {len(verdicts)} scene settings: " + _listed(verdicts, 8) + ".")

    def missing_section(self):
        self.add("## Not measured", "")
        if not self.r.skipped and not self.r.failed:
            self.add("Every cell of the matrix ran.", "")
            return
        if self.r.skipped:
            reasons = collections.Counter(s["reason"] for s in self.r.skipped)
            self.add("Skipped because the binary cannot run them (they run once it can):", "")
            self.add(*[f"- {reason}: {count} cell{'s' if count > 1 else ''}" for reason, count in reasons.items()],
                     "")
        if self.r.failed:
            self.add("Failed (run again to retry):", "")
            self.add(*[f"- {f.get('cell', f['key'])}: {f.get('error')}" for f in self.r.failed], "")

    def render(self):
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        self.add("# Comparison report", "",
                 f"Generated {stamp} by `tools/comparison.py report` from raw results only; regenerate it, "
                 "do not edit it (see README: Benchmarks).", "")
        for section in (self.runs_section, self.stages_section, self.sorting_section, self.sort_bench_section,
                        self.builders_section, self.scaling_section, self.images_section, self.mitsuba_section,
                        self.embree_section, self.conclusions_section, self.missing_section):
            section()
        return "\n".join(self.out).rstrip() + "\n"


def write(out, folders, compare_binary=None, plots=None):
    """Writes the report OUT (Markdown) and its PNGs (PLOTS, default: a folder named like OUT beside it)."""
    out = pathlib.Path(out)
    plots = pathlib.Path(plots) if plots else out.with_suffix("")
    results = Results([pathlib.Path(f) for f in folders])
    prefix = os.path.relpath(plots, out.parent).replace(os.sep, "/") + "/"
    text = Report(results, plots, prefix, compare_binary).render()
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return out
