"""The run matrix: groups of axes whose product gives the cells, plus the rendertool-bench jobs.

A matrix is a TOML or JSON file (presets/quick.toml and presets/full.toml are the two presets) or lists
given on the command line:

    name = "quick"        # names the results folder build/comparison/<name>/
    repetitions = 3       # timed runs per cell, after `warmup` untimed ones
    warmup = 1
    [[group]]             # one product of axes; a cell in several groups runs once
    name = "builders"
    scene = ["scenes/cornell_box.gltf", "shared:chinesedragon/chinesedragon.gltf"]
    bvh = ["karras", "ploc"]
    sort = ["off"]
    resolution = ["128x96"]
    spp = [4]
    max_depth = [5]
    device = ["default"]  # a --device value (part of a device name), or "default" for the binary's choice
    [bench.bvh]           # rendertool-bench jobs; their JSON lines are kept with the cells' results
    scenes = ["shared:chinesedragon/chinesedragon.gltf"]
    builders = ["karras", "ploc"]
    [bench.sort]          # one per subcommand: bvh, trace, render, sort (bench_quick adds --quick)

Every other axis name is a rendertool option with '_' for '-' (seed = [1, 2] runs --seed 1 and --seed 2,
batch_paths = [19200] runs --batch-paths 19200).
The sorting parameters (origin bits, direction bits, packet size, queues, first bounce) mean nothing
without sorting, so a cell with sort = "off" drops them, and the duplicates this makes are merged.

A sorted cell (sort set and not "off") is paired: each of its runs follows a run of the same command
without sorting (its flags less --sort and the sorting parameters, UNSORTED_FLAGS; the rest, such as
--batch-paths, kept), so that sorted and unsorted frames are compared within one repetition rather than
across cells timed minutes apart on a machine whose speed drifts. Its key says so (Cell.key).
"""
import hashlib
import itertools
import json
import pathlib
import tomllib

from . import scenes

PRESETS = pathlib.Path(__file__).resolve().parent / "presets"
SORT_PARAMETERS = ("sort_origin_bits", "sort_dir_bits", "packet_size", "sort_queues", "sort_from_bounce")
# The axes every render cell has, in the order tables list them; a missing one takes the binary's default.
AXES = ("scene", "bvh", "sort", *SORT_PARAMETERS, "resolution", "spp", "max_depth", "device")
# A binary without --sort does not sort: for it, sort = "off" is what it does with no flag at all, so those
# cells run today, and become the baseline of the sorted cells once --sort lands (the commit is in the key).
IMPLICIT_WHEN_ABSENT = {"--sort": "off"}
BENCH_KINDS = ("bvh", "trace", "render", "sort")
# rendertool-bench bvh's configuration names for the builders of --bvh (Morton code width 30, its default).
BENCH_BVH_CONFIG = {"karras": "karras30", "karras-top-down": "karras-td30", "split-list": "split30",
                    "ploc": "ploc30"}
_TOP_LEVEL = {"name", "repetitions", "warmup", "group", "bench", "bench_quick", "description"}


class MatrixError(ValueError):
    pass


def flag(axis):
    return "--" + axis.replace("_", "-")


# The flags a paired cell's unsorted runs leave out, each with its value: --sort and the sorting parameters
# (--sort-origin-bits, --sort-dir-bits, --packet-size, --sort-queues, --sort-from-bounce). Without them
# rendertool does not sort (--sort's default is off) and everything else about the frame stays the same.
UNSORTED_FLAGS = (flag("sort"), *(flag(p) for p in SORT_PARAMETERS))


class Cell:
    """One configuration to run: a rendertool render, or one rendertool-bench subcommand."""

    def __init__(self, kind, options, groups=()):
        self.kind = kind  # "render" or "bench"
        self.options = dict(options)  # axis -> value (str), or None for "not passed"
        self.groups = list(groups)

    def identity(self):
        return json.dumps({"kind": self.kind, "options": self.options}, sort_keys=True)

    def key(self, commit):
        """The cell's key in the raw results: its options, the binary's commit and the device asked for, and
        for a sorted cell that its repetitions are paired with unsorted runs (so that results of the runner
        before pairing, which hold none, are never taken for paired ones)."""
        content = {"cell": self.identity(), "commit": commit, "device": self.options.get("device", "default")}
        if self.paired:
            content["paired"] = True
        text = json.dumps(content, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def device(self):
        return self.options.get("device") or "default"

    @property
    def paired(self):
        """Whether the runner times this cell against unsorted runs of the same command: a sorted render cell."""
        return self.kind == "render" and self.options.get("sort") not in (None, "off")

    def render_flags(self, binary):
        """(rendertool arguments after the scene, why the binary cannot run the cell or None)."""
        args = []
        for axis, value in self.options.items():
            if axis == "scene" or value is None or (axis == "device" and value == "default"):
                continue
            if axis == "resolution":
                width, height = value.lower().split("x")
                pairs = [("--width", width), ("--height", height)]
            else:
                pairs = [(flag(axis), value)]
            for name, text in pairs:
                if name not in binary.options and IMPLICIT_WHEN_ABSENT.get(name) == str(text):
                    continue
                reason = binary.refuses(name, text)
                if reason:
                    return None, reason
                args += [name, str(text)]
        return args, None

    def baseline_flags(self, flags):
        """The flags of the unsorted runs paired with this cell's FLAGS (render_flags'), or None when the
        cell does not sort."""
        return unsorted_flags(flags) if self.paired else None

    def describe(self):
        if self.kind == "bench":
            return f"rendertool-bench {self.options['bench']}"
        shown = [scenes.label(self.options["scene"])]
        shown += [f"{a}={v}" for a, v in self.options.items() if a != "scene" and v is not None]
        return " ".join(shown)


class Matrix:
    def __init__(self, name, groups, repetitions=3, warmup=1, bench=None, bench_quick=True, description=""):
        self.name = name
        self.groups = groups  # [(group name, {axis: [values]})]
        self.repetitions = repetitions
        self.warmup = warmup
        self.bench = bench or {}  # kind -> {"scenes": [...], "builders": [...]}
        self.bench_quick = bench_quick
        self.description = description

    def to_json(self):
        return {"name": self.name, "description": self.description, "repetitions": self.repetitions,
                "warmup": self.warmup, "bench_quick": self.bench_quick, "bench": self.bench,
                "group": [{"name": n, **axes} for n, axes in self.groups]}

    def cells(self):
        """Every distinct cell, render cells first in the groups' order, then the bench jobs."""
        found = {}
        for group_name, axes in self.groups:
            names = [a for a in AXES if a in axes] + sorted(a for a in axes if a not in AXES)
            for values in itertools.product(*(axes[a] for a in names)):
                options = {a: (None if v is None else str(v)) for a, v in zip(names, values)}
                if options.get("sort") in (None, "off"):
                    for p in SORT_PARAMETERS:
                        if p in options:
                            options[p] = None
                cell = Cell("render", options)
                cell = found.setdefault(cell.identity(), cell)
                if group_name not in cell.groups:
                    cell.groups.append(group_name)
        for kind in BENCH_KINDS:
            if kind not in self.bench:
                continue
            job = self.bench[kind]
            options = {"bench": kind, "quick": "on" if self.bench_quick else "off",
                       "scenes": ",".join(job.get("scenes", [])) or None, "device": job.get("device", "default")}
            if kind == "bvh" and job.get("builders"):
                options["configs"] = ",".join(BENCH_BVH_CONFIG[b] for b in job["builders"])
            cell = Cell("bench", options, ["bench"])
            found.setdefault(cell.identity(), cell)
        return list(found.values())


def unsorted_flags(flags):
    """FLAGS (a rendertool argument list of flag, value pairs) without the sorting ones and their values."""
    out, index = [], 0
    while index < len(flags):
        if flags[index] in UNSORTED_FLAGS:
            index += 2
            continue
        out.append(flags[index])
        index += 1
    return out


def _as_list(value):
    return value if isinstance(value, list) else [value]


def from_dict(data, origin):
    unknown = set(data) - _TOP_LEVEL
    if unknown:
        raise MatrixError(f"{origin}: unknown key(s) {', '.join(sorted(unknown))} "
                          f"(known: {', '.join(sorted(_TOP_LEVEL))})")
    groups = []
    for index, group in enumerate(_as_list(data.get("group", []))):
        group = dict(group)
        name = str(group.pop("name", f"group{index}"))
        axes = {axis: _as_list(values) for axis, values in group.items()}
        if "scene" not in axes:
            raise MatrixError(f"{origin}: group '{name}' has no scene axis")
        for axis, values in axes.items():
            if not values:
                raise MatrixError(f"{origin}: group '{name}': axis {axis} has no values")
        for value in axes.get("resolution", []):
            parts = str(value).lower().split("x")
            if len(parts) != 2 or not all(p.isdigit() for p in parts):
                raise MatrixError(f"{origin}: group '{name}': resolution '{value}' is not WIDTHxHEIGHT")
        groups.append((name, axes))
    bench = {}
    for kind, job in dict(data.get("bench", {})).items():
        if kind not in BENCH_KINDS:
            raise MatrixError(f"{origin}: bench.{kind} is not one of {', '.join(BENCH_KINDS)}")
        job = dict(job) if isinstance(job, dict) else {}
        for builder in job.get("builders", []):
            if builder not in BENCH_BVH_CONFIG:
                raise MatrixError(f"{origin}: bench.{kind}: builder '{builder}' has no rendertool-bench configuration")
        bench[kind] = job
    repetitions, warmup = int(data.get("repetitions", 3)), int(data.get("warmup", 1))
    if repetitions < 1 or warmup < 0:
        raise MatrixError(f"{origin}: repetitions must be at least 1 and warmup at least 0")
    if not groups and not bench:
        raise MatrixError(f"{origin}: the matrix has no group and no bench job")
    return Matrix(str(data.get("name", pathlib.Path(origin).stem)), groups, repetitions, warmup, bench,
                  bool(data.get("bench_quick", True)), str(data.get("description", "")))


def load(name_or_path):
    """A preset by name (quick, full) or a .toml / .json matrix file."""
    path = pathlib.Path(name_or_path)
    if not path.suffix and (PRESETS / f"{name_or_path}.toml").is_file():
        path = PRESETS / f"{name_or_path}.toml"
    if not path.is_file():
        presets = ", ".join(sorted(p.stem for p in PRESETS.glob("*.toml")))
        raise MatrixError(f"{name_or_path}: no such matrix file or preset (presets: {presets})")
    text = path.read_text()
    try:
        data = json.loads(text) if path.suffix == ".json" else tomllib.loads(text)
    except (ValueError, tomllib.TOMLDecodeError) as error:
        raise MatrixError(f"{path}: {error}") from None
    return from_dict(data, str(path))


def from_lists(name, axes, repetitions, warmup):
    """A one-group matrix from command-line lists: {axis: "a,b,c"}."""
    group = {axis: [v.strip() for v in text.split(",") if v.strip()] for axis, text in axes.items() if text}
    return from_dict({"name": name, "repetitions": repetitions, "warmup": warmup,
                      "group": [{"name": "cli", **group}]}, "command line")
