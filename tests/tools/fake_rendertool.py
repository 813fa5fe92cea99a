#!/usr/bin/python3
"""A stand-in for rendertool in the batch tools' tests: the same command line, --help, --version and
--list-devices shapes, a timings JSON and an uncompressed EXR, in milliseconds and without a device.

Its figures are deterministic functions of the options that change an image (scene, size, spp, depth,
seed), so a cell gives the same counters and pixels on any worker and in any order; sorting options add
`pt/bounceN/sort` stages but, like rendertool's, do not change the pixels, nor does --batch-paths. The
timings report's options.argv gives the arguments it got. The environment steers it:
    FAKE_RENDERTOOL_COMMIT   the commit it reports (default fake0001)
    FAKE_RENDERTOOL_SORT     1: it has --sort {off,morton}, --sort-origin-bits [0 - 32] and --packet-size [0 - 64]
    FAKE_RENDERTOOL_SLEEP    seconds each render takes
    FAKE_RENDERTOOL_LOG      a file each render appends "pid ppid argv" to (when it starts)
    FAKE_RENDERTOOL_FAIL     a render whose scene path contains this text exits 1
    FAKE_RENDERTOOL_HOLD     N:FILE: the Nth render in the log waits until FILE exists (a test kills its
                             worker meanwhile, knowing which cell that worker was running)
"""
import argparse
import hashlib
import json
import os
import struct
import sys
import time

HELP = """rendertool: a fake for the batch tools' tests.
Usage: rendertool [OPTIONS] [scene]

Options:
  -h,--help                         Print this help message and exit
  --version                         Print the version and git commit, then exit

Rendering:
  --width UINT:UINT in [1 - 16384]=512
                                    Image width in pixels
  --height UINT:UINT in [1 - 16384]=384
                                    Image height in pixels
  --spp UINT:UINT in [1 - 65536]=4  Samples per pixel
  --seed UINT=1                     Random seed
  --max-depth UINT:UINT in [0 - 64]=8
                                    Bounces per path
  --bvh TEXT:{karras,ploc}=karras   BVH builder
  --batch-paths UINT:UINT in [0 - 2147483648]=0
                                    Paths in flight per batch
{sort}
Output:
  -o,--output TEXT=out.exr          Output OpenEXR file
  --timings-json TEXT               Write stage timings as JSON to FILE
  -q,--quiet                        Print no stage table
  --no-scene-stats{false}           Do not print the scene statistics

Device:
  --device TEXT                     Vulkan device
  --list-devices                    List every Vulkan device and exit
"""
SORT_HELP = """  --sort TEXT:{off,morton}=off     Ray sorting between bounces
  --sort-origin-bits UINT:UINT in [0 - 32]=12
                                    Origin bits of the sort key
  --packet-size UINT:UINT in [0 - 64]=0
                                    Rays per packet
"""


def write_exr(path, width, height, channels):
    """An uncompressed scanline EXR of float channels {name: [row-major values]} (the OpenEXR layout)."""
    names = sorted(channels)

    def attribute(name, kind, value):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(value)) + value

    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<4i", 0, 0, width - 1, height - 1)
    header = struct.pack("<ii", 20000630, 2)
    header += attribute("channels", "chlist", chlist) + attribute("compression", "compression", b"\0")
    header += attribute("dataWindow", "box2i", box) + attribute("displayWindow", "box2i", box)
    header += attribute("lineOrder", "lineOrder", b"\0") + attribute("pixelAspectRatio", "float", struct.pack("<f", 1))
    header += attribute("screenWindowCenter", "v2f", struct.pack("<2f", 0, 0))
    header += attribute("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0"
    line_bytes = 4 * width * len(names)
    table_end = len(header) + 8 * height
    offsets = [table_end + y * (8 + line_bytes) for y in range(height)]
    with open(path, "wb") as f:
        f.write(header + struct.pack(f"<{height}Q", *offsets))
        for y in range(height):
            f.write(struct.pack("<ii", y, line_bytes))
            for n in names:
                f.write(struct.pack(f"<{width}f", *channels[n][y * width:(y + 1) * width]))


def render(args):
    log = os.environ.get("FAKE_RENDERTOOL_LOG")
    if log:
        with open(log, "a") as f:
            f.write(f"{os.getpid()} {os.getppid()} {' '.join(sys.argv[1:])}\n")
        hold = os.environ.get("FAKE_RENDERTOOL_HOLD")
        if hold:
            number, release = hold.split(":", 1)
            with open(log) as f:
                pids = [line.split()[0] for line in f]
            if pids.index(str(os.getpid())) == int(number) - 1:
                deadline = time.monotonic() + 60
                while not os.path.exists(release) and time.monotonic() < deadline:
                    time.sleep(0.02)
    if os.environ.get("FAKE_RENDERTOOL_FAIL") and os.environ["FAKE_RENDERTOOL_FAIL"] in (args.scene or ""):
        print("rendertool: error: the fake was told to fail on this scene.", file=sys.stderr)
        return 1
    time.sleep(float(os.environ.get("FAKE_RENDERTOOL_SLEEP", "0")))
    image_key = f"{os.path.basename(args.scene or 'cornell')}|{args.width}|{args.height}|{args.spp}|" \
                f"{args.max_depth}|{args.seed}"
    seed = int(hashlib.sha256(image_key.encode()).hexdigest()[:8], 16)
    samples = args.width * args.height * args.spp
    rays = [max(1, samples * (seed % 7 + 3) // (3 + 2 * b)) for b in range(args.max_depth + 1)]
    stages = [{"name": "bvh", "depth": 0, "count": 1, "total_ms": 2.0 if args.bvh == "karras" else 5.0,
               "source": "gpu"}, {"name": "pt", "depth": 0, "count": 1, "total_ms": 10.0, "source": "gpu"}]
    for b, n in enumerate(rays):
        extend = n / 1000.0 * (0.7 if args.sort not in (None, "off") else 1.0)
        stages.append({"name": f"pt/bounce{b}/extend", "depth": 2, "count": 1, "total_ms": extend, "rays": n,
                       "mrays_per_s": n / extend / 1e3, "source": "gpu"})
        if args.sort not in (None, "off"):
            stages.append({"name": f"pt/bounce{b}/sort", "depth": 2, "count": 1, "total_ms": 0.1, "source": "gpu"})
    stages.append({"name": "pt/total/extend", "depth": 2, "count": len(rays), "source": "gpu",
                   "total_ms": sum(s["total_ms"] for s in stages if s["name"].endswith("/extend")), "rays": sum(rays)})
    counters = {f"pt/bounce{b}/extension_rays": float(n) for b, n in enumerate(rays)}
    counters.update({"pt/rays": float(sum(rays)), "scene/triangles": float(seed % 1000 + 12)})
    report = {"commit": os.environ.get("FAKE_RENDERTOOL_COMMIT", "fake0001"), "version": "0.1.0",
              "device": {"name": "fakedevice (LLVM 0, 256 bits)", "driver": "fake", "driver_info": "Fake 1.0",
                         "type": "CPU"},
              "options": {"bvh": args.bvh, "sort": args.sort or "absent", "argv": " ".join(sys.argv[1:])},
              "gpu_total_ms": 12.0, "wall_ms": 20.0, "stages": stages, "counters": counters}
    pixels = args.width * args.height
    values = [((seed >> (i % 24)) % 97) / 97.0 for i in range(pixels)]
    write_exr(args.output, args.width, args.height,
              {"R": values, "G": values[::-1], "B": [0.5] * pixels, "A": [1.0] * pixels})
    with open(args.timings_json, "w") as f:
        json.dump(report, f)
    return 0


def main():
    has_sort = os.environ.get("FAKE_RENDERTOOL_SORT") == "1"
    if "--version" in sys.argv:
        print(f"rendertool 0.1.0 (commit {os.environ.get('FAKE_RENDERTOOL_COMMIT', 'fake0001')})")
        return 0
    if "--help" in sys.argv:
        print(HELP.replace("{sort}\n", SORT_HELP if has_sort else ""))
        return 0
    if "--list-devices" in sys.argv:
        print("0: fakedevice (LLVM 0, 256 bits) (CPU)\n   usable            yes")
        return 0
    parser = argparse.ArgumentParser()
    parser.add_argument("scene", nargs="?")
    parser.add_argument("-o", "--output", default="out.exr")
    parser.add_argument("--timings-json")
    parser.add_argument("-q", "--quiet", action="store_true")
    parser.add_argument("--no-scene-stats", action="store_true")
    parser.add_argument("--width", type=int, default=512)
    parser.add_argument("--height", type=int, default=384)
    parser.add_argument("--spp", type=int, default=4)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--max-depth", type=int, default=8)
    parser.add_argument("--bvh", choices=["karras", "ploc"], default="karras")
    parser.add_argument("--batch-paths", type=int, default=0)
    parser.add_argument("--device")
    if has_sort:
        parser.add_argument("--sort", choices=["off", "morton"])
        parser.add_argument("--sort-origin-bits", type=int)
        parser.add_argument("--packet-size", type=int)
    args = parser.parse_args()
    if not has_sort:
        args.sort = None
    return render(args)


if __name__ == "__main__":
    sys.exit(main())
