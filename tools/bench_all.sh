#!/usr/bin/env bash
# Runs every rendertool-bench subcommand with --json on one device and collects the JSON lines into
# RESULTS_DIR/<device>-<commit>-<date>.jsonl, plus a summary table of every figure with a baseline.
# Usage: tools/bench_all.sh [--quick] [--device INDEX|NAME] [--results DIR] [SUBCOMMAND ...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=() device=() results="$root/build/bench-results" subcommands=()
while (($#)); do
    case "$1" in
        --quick) quick=(--quick) ;;
        --device) device=(--device "$2"); shift ;;
        --results) results="$2"; shift ;;
        -h|--help) sed -n '2,4p' "${BASH_SOURCE[0]}"; exit 0 ;;
        *) subcommands+=("$1") ;;
    esac
    shift
done
((${#subcommands[@]})) || subcommands=(prims bvh trace)

bench="${RENDERTOOL_BENCH:-$root/build/release/app/rendertool-bench}"
[[ -x "$bench" ]] || "$root/tools/setup.sh" release
mkdir -p "$results"
commit="$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
device_name="$("$root/build/release/app/rendertool" --list-devices 2>/dev/null | head -1 | sed 's/^[0-9]*: //; s/[^A-Za-z0-9]\+/-/g' | cut -c1-40)"
out="$results/${device_name:-device}-$commit-$(date +%Y%m%d-%H%M%S).jsonl"
for sub in "${subcommands[@]}"; do
    echo "bench_all: $sub" >&2
    "$bench" "$sub" --json "${quick[@]}" "${device[@]}" | tee -a "$out" >/dev/null
done
echo "bench_all: wrote $out" >&2
python3 "$root/tools/bench_summary.py" "$out"
