#!/usr/bin/env bash
# Runs every rendertool-bench subcommand with --json on one device and collects the JSON lines into
# RESULTS_DIR/<device>-<commit>-<date>.jsonl, plus a summary table of every figure with a baseline.
# Usage: tools/bench_all.sh [--quick] [--repeat N] [--device INDEX|NAME] [--results DIR] [SUBCOMMAND ...]
# --repeat N: N whole runs, one file each (...-rK.jsonl), summarized as median, min and max per figure.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=() device=() results="$root/build/bench-results" subcommands=() repeat=1
while (($#)); do
    case "$1" in
        --quick) quick=(--quick) ;;
        --repeat) repeat="$2"; shift ;;
        --device) device=(--device "$2"); shift ;;
        --results) results="$2"; shift ;;
        -h|--help) sed -n '2,5p' "${BASH_SOURCE[0]}"; exit 0 ;;
        *) subcommands+=("$1") ;;
    esac
    shift
done
((${#subcommands[@]})) || subcommands=(prims bvh trace)
[[ "$repeat" =~ ^[1-9][0-9]*$ ]] || { echo "bench_all: --repeat needs a positive count, not '$repeat'" >&2; exit 2; }

bench="${RENDERTOOL_BENCH:-$root/build/release/app/rendertool-bench}"
[[ -x "$bench" ]] || "$root/tools/setup.sh" release
mkdir -p "$results"
commit="$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
device_name="$("$root/build/release/app/rendertool" --list-devices 2>/dev/null | head -1 | sed 's/^[0-9]*: //; s/[^A-Za-z0-9]\+/-/g' | cut -c1-40)"
stem="$results/${device_name:-device}-$commit-$(date +%Y%m%d-%H%M%S)"
outs=()
for ((k = 1; k <= repeat; ++k)); do
    out="$stem.jsonl"
    ((repeat == 1)) || out="$stem-r$k.jsonl"
    label=""
    ((repeat == 1)) || label=" (run $k of $repeat)"
    for sub in "${subcommands[@]}"; do
        echo "bench_all: $sub$label" >&2
        "$bench" "$sub" --json "${quick[@]}" "${device[@]}" | tee -a "$out" >/dev/null
    done
    echo "bench_all: wrote $out" >&2
    outs+=("$out")
done
if ((repeat == 1)); then
    python3 "$root/tools/bench_summary.py" "${outs[@]}"
else
    python3 "$root/tools/bench_summary.py" --spread "${outs[@]}"
fi
