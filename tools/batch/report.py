"""Raw batch results into a Markdown report with tables and PNG plots (matplotlib, Agg backend).

It reads only what runner.Store keeps (results.jsonl, runs.jsonl, images/), so tables and plots can be
redrawn without running anything. Each section says which cells it uses; a section without data says
"not measured" and why (the option did not exist in the binary, the bench job did not run, ...), and
no figure is ever made up. Times are medians over a cell's repetitions; counters (rays per bounce,
triangles) come from the first repetition, as they do not depend on timing.
"""
import collections
import datetime
import math
import os
import pathlib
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

    def sort_stage_ms(self, bounce_prefix):
        """Milliseconds of the sorting stages directly under BOUNCE_PREFIX (pt/bounceN): those named *sort*."""
        total, found = 0.0, False
        for name in self.stage_names:
            rest = name[len(bounce_prefix) + 1:] if name.startswith(bounce_prefix + "/") else None
            if rest and "/" not in rest and "sort" in rest:
                total += self.stages[name]["median"]
                found = True
        return total if found else None

    def setting(self, *exclude):
        """The cell's options without EXCLUDE: cells that differ only there are compared."""
        return tuple(sorted((a, v) for a, v in self.cell.items() if a not in exclude)) + (("commit", self.commit),)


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
        """Per scene setting, the cell without sorting, the first builder of karras, ploc, ... present."""
        order = ["karras", "karras-top-down", "split-list", "ploc"]
        chosen = {}
        for c in self.r.cells:
            if c.cell.get("sort") not in (None, "off"):
                continue
            group = (c.scene, c.cell.get("resolution"), c.cell.get("spp"), c.cell.get("max_depth"), c.device,
                     c.commit)
            rank = order.index(c.cell.get("bvh")) if c.cell.get("bvh") in order else len(order)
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

    def sorting_section(self):
        self.add("## Sorting: its cost per bounce against the traversal time it saves", "")
        self.add("For each sorted cell and the cell that differs from it only by not sorting: per bounce, the "
                 "sorting stages' time (the scopes named `*sort*` directly under `pt/bounceN`: `sort` before "
                 "extension rays, `shadow_sort` before shadow rays) against the "
                 "traversal time saved (extension + shadow rays, unsorted minus sorted). Sorting pays for a "
                 "bounce where the saving exceeds the cost (saved / cost above 1: the break-even).", "")
        sorted_cells = [c for c in self.r.cells if c.cell.get("sort") not in (None, "off")]
        if not sorted_cells:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("sort") not in (None, "off"))
            self.not_measured(why or "the results hold no cell with sorting on")
            return
        baselines = {c.setting(*matrix_mod.SORT_PARAMETERS, "sort"): c for c in self.r.cells
                     if c.cell.get("sort") in (None, "off")}
        rows, frame_rows, plotted = [], [], []
        for c in sorted_cells:
            base = baselines.get(c.setting(*matrix_mod.SORT_PARAMETERS, "sort"))
            label = f"{c.scene} {c.cell.get('bvh')} sort={c.cell['sort']}" + "".join(
                f" {p}={c.cell[p]}" for p in matrix_mod.SORT_PARAMETERS if c.cell.get(p))
            if base is None:
                frame_rows.append([label, "–", _fmt(c.ms("pt")), "–", "no unsorted cell to compare with"])
                continue
            frame_rows.append([label, _fmt(base.ms("pt")), _fmt(c.ms("pt")),
                               _fmt(base.ms("pt") / c.ms("pt") if c.ms("pt") else None), ""])
            bounces = sorted({int(n.split("/")[1][6:]) for n in c.stage_names if n.startswith("pt/bounce")
                              and n.split("/")[1][6:].isdigit()})
            per_bounce = []
            for b in bounces:
                prefix = f"pt/bounce{b}"
                cost = c.sort_stage_ms(prefix)
                before = sum(base.ms(f"{prefix}/{k}") or 0.0 for k in TRAVERSAL)
                after = sum(c.ms(f"{prefix}/{k}") or 0.0 for k in TRAVERSAL)
                saved = before - after
                rays = c.rays(f"{prefix}/extend")
                ratio = saved / cost if cost else None
                rows.append([label, str(b), _fmt(rays), _fmt(cost) if cost is not None else "no sort stage",
                             _fmt(before), _fmt(after), _fmt(saved), _fmt(ratio),
                             "yes" if cost is not None and saved > cost else "no"])
                per_bounce.append((b, cost or 0.0, saved))
            plotted.append((label, per_bounce))
        self.add("Whole frame (`pt`, GPU ms):", "", _table(["cell", "unsorted", "sorted", "speed-up", "note"],
                                                           frame_rows), "")
        if rows:
            self.add(_table(["cell", "bounce", "extension rays", "sort ms", "traversal ms unsorted",
                             "traversal ms sorted", "saved ms", "saved / cost", "pays"], rows), "")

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
                rows.append(self.compare_row(c, base, f"sort={c.cell['sort']}"))
        if rows:
            self.add("Across sort modes (each against the same cell unsorted):", "",
                     _table(["scene", "cell", "identical", "RMSE", "rel. MSE", "max abs", "SSIM"], rows), "")
        else:
            why = self.r.skipped_reasons(lambda s: s["cell"].get("sort") not in (None, "off"))
            self.not_measured("across sort modes: " + (why or "no scene setting ran with more than one sort mode"))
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
            self.add("Across builders (each against karras; different trees can break ties between equally "
                     "near triangles differently, so small differences are expected):", "",
                     _table(["scene", "cell", "identical", "RMSE", "rel. MSE", "max abs", "SSIM"], rows), "")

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
        for section in (self.runs_section, self.stages_section, self.sorting_section, self.builders_section,
                        self.scaling_section, self.images_section, self.mitsuba_section, self.embree_section,
                        self.missing_section):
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
