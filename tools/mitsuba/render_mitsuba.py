#!/usr/bin/env python3
"""Renders a Mitsuba 3 scene (from gltf_to_mitsuba.py) and times it, as the peer figure for
`rendertool-bench render`. Run it with the Python of the virtual environment tools/mitsuba_setup.sh makes:

    build/mitsuba-venv/bin/python tools/mitsuba/render_mitsuba.py SCENE.xml --variant llvm_ad_rgb \\
        --threads 2 --out OUT.exr [--spp N] [--seed S] [--max-spp-per-pass N] [--json]

Large sample counts are split into passes of at most --max-spp-per-pass samples per pixel with different
seeds, averaged (exact with the box filter): one llvm pass holds every sample's path state at once. An
untimed render of the first pass compiles the kernels first (llvm_* variants JIT-compile the whole path
tracer with LLVM; Dr.Jit also caches kernels on disk, so a second process starts warm); then the timed
render, which counts the render only (not loading, not writing the EXR). Each pass ends with dr.eval and
the render with dr.sync_thread, so the clock stops when the image exists.

Prints one JSON object with --json (variant, threads, spp, width, height, max_depth, rr_depth, render_ms,
render_cpu_ms: all threads' CPU time in the timed render, warmup_ms, load_ms, passes, Mitsuba and Dr.Jit
versions, the LLVM version and library Dr.Jit loaded, CPU model), else a one-line summary.
`render_mitsuba.py --check` only reports the versions, the variants and the LLVM library, and fails when
the llvm variants cannot render (tools/mitsuba_setup.sh runs it).

The llvm variants load the system's libLLVM at run time. Without DRJIT_LIBLLVM_PATH this script points
Dr.Jit at the newest one installed, so the choice does not depend on Dr.Jit's own search order. Dr.Jit 1.5
refuses LLVM 14 (it needs opaque pointers, LLVM 15+), and with Debian 12's LLVM 15 and 16 the path
integrator's kernel aborts the process in LLVM's instruction selection ("LLVM ERROR: Cannot select: ...
fminimum"); Debian 12's libllvm19 (19.1.7) works. Older versions are refused here with a sentence rather
than an abort.
"""
import argparse
import glob
import json
import os
import pathlib
import platform
import re
import sys
import time
import xml.etree.ElementTree as ET


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


# The oldest LLVM whose code generation handles every kernel of Mitsuba's path integrator (see above).
MIN_LLVM_MAJOR = 17
LIBLLVM_NAME = re.compile(r"^libLLVM(?:-(\d+)[.\d]*\.so(?:\.\d+)*|\.so\.(\d+)(?:\.\d+)*)$")


def newest_libllvm():
    """(major, path) of the newest libLLVM shared library in the system's library folders, or None."""
    best = None
    for folder in ("/usr/lib/x86_64-linux-gnu", "/usr/lib/aarch64-linux-gnu", "/usr/lib64", "/usr/lib"):
        for path in sorted(glob.glob(os.path.join(folder, "libLLVM*.so*"))):
            match = LIBLLVM_NAME.match(os.path.basename(path))
            if match:
                major = int(match.group(1) or match.group(2))
                if best is None or major > best[0]:
                    best = (major, path)
    return best


def integrator_settings(xml_path):
    """max_depth and rr_depth as written in the scene (for the report; Mitsuba keeps them private)."""
    try:
        integrator = ET.parse(xml_path).getroot().find("integrator")
    except (OSError, ET.ParseError):
        return {}
    if integrator is None:
        return {}
    return {e.get("name"): int(e.get("value")) for e in integrator.findall("integer")}


def fail(message, code=1):
    print(f"render_mitsuba: error: {message}", file=sys.stderr)
    return code


def choose_libllvm():
    """Sets DRJIT_LIBLLVM_PATH (unless the caller did) before Dr.Jit loads; returns the path or None."""
    if os.environ.get("DRJIT_LIBLLVM_PATH"):
        return os.environ["DRJIT_LIBLLVM_PATH"]
    found = newest_libllvm()
    if found is None:
        return None
    os.environ["DRJIT_LIBLLVM_PATH"] = found[1]
    return found[1]


def llvm_problem(dr, library):
    """None when the llvm variants can render, else one sentence saying why not."""
    hint = "run tools/mitsuba_setup.sh (it installs Debian's libllvm19)"
    if not dr.has_backend(dr.JitBackend.LLVM):
        return f"Dr.Jit's LLVM backend found no usable libLLVM (tried {library or 'its own search'}); {hint}"
    version = tuple(dr.detail.llvm_version())
    if version[0] < MIN_LLVM_MAJOR:
        return (f"{library} is LLVM {'.'.join(map(str, version))}, whose code generation aborts on Mitsuba's "
                f"path integrator (Cannot select: fminimum); LLVM {MIN_LLVM_MAJOR} or newer is needed: {hint}, "
                "or set DRJIT_LIBLLVM_PATH")
    return None


def check(library):
    """--check: versions, variants and the LLVM library; non-zero when llvm_ad_rgb cannot render."""
    import drjit as dr
    import mitsuba as mi
    print(f"mitsuba {mi.__version__}, drjit {dr.__version__}, variants {', '.join(mi.variants())}")
    try:
        mi.set_variant("llvm_ad_rgb")
    except ImportError as e:  # Dr.Jit found no libLLVM at all
        return fail(f"{str(e).strip()} (DRJIT_LIBLLVM_PATH={library or '(unset)'})")
    problem = llvm_problem(dr, library)
    llvm = "none" if not dr.has_backend(dr.JitBackend.LLVM) else ".".join(map(str, dr.detail.llvm_version()))
    print(f"DRJIT_LIBLLVM_PATH={library or '(unset)'}: LLVM {llvm}")
    if problem:
        return fail(problem)
    # The smallest render that compiles the same kinds of kernels as a real one.
    scene = mi.load_dict({"type": "scene", "integrator": {"type": "path", "max_depth": 3},
                          "sphere": {"type": "sphere", "emitter": {"type": "area"}},
                          "sensor": {"type": "perspective", "to_world": mi.ScalarTransform4f().look_at(
                              origin=[0, 0, 4], target=[0, 0, 0], up=[0, 1, 0]),
                              "film": {"type": "hdrfilm", "width": 8, "height": 8}}})
    mean = dr.mean(mi.render(scene, spp=4).array)
    print(f"llvm_ad_rgb: an 8x8 test render works (mean radiance {mean[0]:.3f})")
    return 0


def main(argv):
    p = argparse.ArgumentParser(description="Renders and times a Mitsuba 3 scene.")
    p.add_argument("scene", nargs="?", help="Mitsuba XML scene")
    p.add_argument("--variant", default="llvm_ad_rgb", help="Mitsuba variant, e.g. llvm_ad_rgb or scalar_rgb")
    p.add_argument("--threads", type=int, default=os.cpu_count(), help="worker threads (default: all cores)")
    p.add_argument("--out", help="OpenEXR image to write")
    p.add_argument("--spp", type=int, help="samples per pixel (default: the scene's sampler)")
    p.add_argument("--seed", type=int, default=1, help="random seed of the timed render (default 1)")
    p.add_argument("--max-spp-per-pass", type=int, default=256,
                   help="split larger sample counts into passes of at most this many (default 256)")
    p.add_argument("--no-warmup", action="store_true", help="time the first render, compilation included")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--check", action="store_true", help="report versions and the LLVM library, then exit")
    args = p.parse_args(argv)

    library = choose_libllvm()
    try:
        import drjit as dr
        import mitsuba as mi
    except ImportError as e:
        return fail(f"{e}; run tools/mitsuba_setup.sh and use build/mitsuba-venv/bin/python")
    if args.check:
        return check(library)

    if not args.scene or not args.out:
        return fail("a scene and --out OUT.exr are required", 2)
    out = pathlib.Path(args.out)
    if not pathlib.Path(args.scene).is_file():
        return fail(f"scene {args.scene} does not exist", 2)
    if not out.parent.is_dir():
        return fail(f"output directory {out.parent} does not exist", 2)
    if args.threads < 1 or (args.spp is not None and args.spp < 1) or args.max_spp_per_pass < 1:
        return fail("--threads, --spp and --max-spp-per-pass must be at least 1", 2)
    if args.variant not in mi.variants():
        return fail(f"variant {args.variant} is not one of {', '.join(mi.variants())}", 2)
    try:
        mi.set_variant(args.variant)
    except ImportError as e:  # e.g. no libLLVM for an llvm variant, no CUDA driver for a cuda one
        return fail(str(e).strip())
    if args.variant.startswith("llvm"):
        problem = llvm_problem(dr, library)
        if problem:
            return fail(problem)
    # Dr.Jit's thread pool runs both the scalar variants' image blocks and the llvm variants' kernels.
    dr.set_thread_count(args.threads)
    try:
        start = time.perf_counter()
        scene = mi.load_file(args.scene)
        load_ms = 1e3 * (time.perf_counter() - start)
    except RuntimeError as e:
        return fail(f"{args.scene}: {str(e).strip().splitlines()[-1]}")

    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().size())
    spp = args.spp or int(sensor.sampler().sample_count())
    passes = -(-spp // args.max_spp_per_pass)
    pass_spp = [spp // passes + (1 if i < spp % passes else 0) for i in range(passes)]

    def render(seed_base, pass_spp):
        image = None
        for i, n in enumerate(pass_spp):
            part = mi.render(scene, spp=n, seed=seed_base * passes + i)
            part = part * (n / spp)
            image = part if image is None else image + part
            dr.eval(image)  # one pass at a time: no pass's path state waits for another's
        dr.sync_thread()
        return image

    warmup_ms = None
    if not args.no_warmup:
        start = time.perf_counter()
        # One pass compiles every kernel: later renders, of any seed or sample count, load none (Dr.Jit's
        # log shows no kernel load after it).
        render(args.seed + 1000003, pass_spp[:1])  # a seed the timed render never uses
        warmup_ms = 1e3 * (time.perf_counter() - start)
    start, start_cpu = time.perf_counter(), time.process_time()
    image = render(args.seed, pass_spp)
    render_ms = 1e3 * (time.perf_counter() - start)
    # CPU time of all the process's threads: on a machine shared with other work, render_cpu_ms / threads
    # is what the render would take alone, where render_ms also counts the time others had the cores.
    render_cpu_ms = 1e3 * (time.process_time() - start_cpu)

    # With Dr.Jit's pool at one thread, Mitsuba 3.9.1's Bitmap.write of an EXR never returns (seen with
    # both variants); the render is timed already, so the pool gets a second thread first.
    dr.set_thread_count(max(args.threads, 2))
    tmp = out.with_name(out.stem + ".tmp" + out.suffix)
    mi.Bitmap(image).write(str(tmp))
    os.replace(tmp, out)

    llvm = ".".join(map(str, dr.detail.llvm_version())) if args.variant.startswith("llvm") else None
    record = {"renderer": "mitsuba", "variant": args.variant, "threads": args.threads, "spp": spp,
              "width": width, "height": height, **integrator_settings(args.scene),
              "render_ms": round(render_ms, 3), "render_cpu_ms": round(render_cpu_ms, 3), "warmup_ms": None if warmup_ms is None else round(warmup_ms, 3),
              "load_ms": round(load_ms, 3), "passes": passes, "mitsuba_version": mi.__version__,
              "drjit_version": dr.__version__, "llvm_version": llvm, "libllvm": library if llvm else None,
              "cpu_model": cpu_model(), "scene": str(args.scene), "out": str(out)}
    if args.json:
        print(json.dumps(record))
    else:
        warm = "no warm-up" if warmup_ms is None else f"warm-up {warmup_ms:.0f} ms"
        print(f"mitsuba {mi.__version__} {args.variant}, {args.threads} threads: {width}x{height}, {spp} spp "
              f"in {passes} pass(es): render {render_ms:.0f} ms, {render_cpu_ms:.0f} ms CPU ({warm}, load {load_ms:.0f} ms) -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
