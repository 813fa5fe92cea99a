#!/usr/bin/env python3
"""Where lavapipe spends a compute pass's time, instruction by instruction.

llvmpipe compiles every shader to x86 code in anonymous executable pages, which perf samples but cannot
name. This script runs a command (typically a rendertool-bench run long enough to sit in the pass of
interest), samples it with `perf record` after a delay, copies the JIT pages out of the still-running
process (/proc/PID/mem), disassembles them with objdump and prints, per page range, its share of the samples and
its hottest 64-byte windows; the annotated listings (samples per instruction) go to --out.

    tools/jit_profile.py --delay 12 --seconds 5 -- \\
        build/release/app/rendertool-bench trace --quick --runs 1000
    RENDERTOOL_BENCH_SCENES=/nonexistent RENDERTOOL_BENCH_BVH_CONFIGS=karras30 tools/jit_profile.py \\
        --after-output cpu-sah/spheres-1M --delay 3 -- build/release/app/rendertool-bench bvh --quick --json --runs 150

Needs perf and objdump (Debian: linux-perf, binutils) and permission to read the child's memory (root, or
kernel.yama.ptrace_scope = 0). Samples land a few instructions after the one that stalled (skid): a
load that misses shows as time on the instruction after it. docs/trace.md ("What lavapipe does with a
traversal loop") and docs/bvh.md ("What llvmpipe makes of a memory access") show what the listings
revealed: per-lane loops for every buffer-reference access, texel fetches as called functions, and
single-use vector chains scalarized into those loops.
"""
import argparse
import bisect
import collections
import os
import re
import subprocess
import sys
import tempfile
import threading
import time


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--delay", type=float, default=10.0,
                        help="seconds to wait before sampling (after --after-output's text, if given)")
    parser.add_argument("--after-output", default=None,
                        help="start the delay once a line of the command's output contains this text")
    parser.add_argument("--seconds", type=float, default=5.0, help="seconds to sample")
    parser.add_argument("--frequency", type=int, default=4000, help="perf sampling frequency (Hz)")
    parser.add_argument("--windows", type=int, default=12, help="hottest 64-byte windows to print per range")
    parser.add_argument("--out", default=None, help="folder for the annotated listings (default: a temp dir)")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- then the command to profile")
    args = parser.parse_args()
    command = args.command[1:] if args.command and args.command[0] == "--" else args.command
    if not command:
        parser.error("no command given (put it after --)")
    out = args.out or tempfile.mkdtemp(prefix="jit-profile-")
    os.makedirs(out, exist_ok=True)

    seen = threading.Event()
    if args.after_output is None:
        seen.set()
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def drain():  # keeps the pipe from filling, and watches for the text
        for line in child.stdout:
            if args.after_output is not None and args.after_output in line:
                seen.set()
        seen.set()

    threading.Thread(target=drain, daemon=True).start()
    try:
        seen.wait()
        time.sleep(args.delay)
        if child.poll() is not None:
            sys.exit("jit_profile: the command ended before the delay was over; make it run longer")
        perf_data = os.path.join(out, "perf.data")
        subprocess.run(["perf", "record", "-F", str(args.frequency), "-p", str(child.pid), "-o", perf_data,
                        "--", "sleep", str(args.seconds)], check=True, capture_output=True)
        # The JIT pages: anonymous, executable, not backed by a file. Copied while the process still runs.
        ranges = []
        with open(f"/proc/{child.pid}/maps") as maps:
            for line in maps:
                fields = line.split()
                if len(fields) == 5 and "x" in fields[1] and fields[3] == "00:00":
                    lo, hi = (int(x, 16) for x in fields[0].split("-"))
                    ranges.append((lo, hi))
        with open(f"/proc/{child.pid}/mem", "rb") as memory:
            for lo, hi in ranges:
                try:
                    memory.seek(lo)
                    code = memory.read(hi - lo)
                except OSError:
                    continue  # unmapped since /proc/PID/maps was read
                with open(f"{out}/{lo:x}.bin", "wb") as dump:
                    dump.write(code)
    finally:
        child.kill()
        child.wait()

    script = subprocess.run(["perf", "script", "-i", perf_data, "-F", "ip,dso"], capture_output=True, text=True)
    ips = collections.Counter()
    total = 0
    for line in script.stdout.splitlines():
        fields = line.split()
        if not fields:
            continue
        total += 1
        if "perf-" in line or "[JIT]" in line or "[unknown]" in line:
            ips[int(fields[0], 16)] += 1
    print(f"{total} samples, {sum(ips.values())} in JIT code; listings in {out}")

    per_range = []
    for lo, hi in ranges:
        samples = sum(n for ip, n in ips.items() if lo <= ip < hi)
        if samples:
            per_range.append((samples, lo, hi))
    for samples, lo, hi in sorted(per_range, reverse=True):
        binary = f"{out}/{lo:x}.bin"
        if not os.path.exists(binary):
            continue
        asm = subprocess.run(["objdump", "-D", "-b", "binary", "-mi386:x86-64", f"--adjust-vma={lo:#x}", binary],
                             capture_output=True, text=True).stdout
        instructions = []
        for line in asm.splitlines():
            m = re.match(r"\s*([0-9a-f]+):\s+((?:[0-9a-f]{2} )+)\s*(.*)", line)
            if m and m.group(3).strip():
                instructions.append((int(m.group(1), 16), m.group(3).strip()))
        # A sample lands on the instruction that holds its address. objdump reads the pages linearly, so
        # where llvmpipe put constants between functions it can fall out of step with the real instruction
        # boundaries for a while; a sample inside a misread instruction then counts for the one that
        # starts before it rather than being dropped.
        starts = [address for address, _ in instructions]
        counts = collections.Counter()
        for ip, n in ips.items():
            if lo <= ip < hi and starts:
                counts[starts[max(bisect.bisect_right(starts, ip) - 1, 0)]] += n
        windows = collections.Counter()
        with open(f"{out}/{lo:x}.txt", "w") as listing:
            for address, text in instructions:
                n = counts.get(address, 0)
                windows[address >> 6] += n
                listing.write(f"{n:7d} {address:x} {text}\n")
        print(f"\n{lo:#x}-{hi:#x}: {samples} samples ({100.0 * samples / max(total, 1):.1f} %), "
              f"{out}/{lo:x}.txt; hottest 64-byte windows:")
        for window, n in sorted(windows.items(), key=lambda kv: -kv[1])[:args.windows]:
            print(f"  {window << 6:#x}  {n:6d}  {100.0 * n / samples:5.1f} %")


if __name__ == "__main__":
    main()
