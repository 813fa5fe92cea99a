#!/usr/bin/env bash
# Fuzzes the glTF loader with libFuzzer for a bounded time, installing clang if it is missing.
#
#   tools/fuzz.sh [SECONDS] [LIBFUZZER_OPTION...]   fuzz for SECONDS (default 60), then print stats
#   tools/fuzz.sh --replay FILE...                  run saved inputs once (a crash-* artifact, say)
#
# Builds the `fuzz` preset (clang, ASan + UBSan + coverage) in build/fuzz. New corpus entries collect in
# build/fuzz/tests/fuzz/corpus; crashes are written there as crash-*, timeouts as timeout-*, and the
# script exits non-zero.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

have_libfuzzer() {
    command -v clang++ > /dev/null 2>&1 || return 1
    local lib
    lib="$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a)"
    [[ -f "$lib" ]]
}

if ! have_libfuzzer; then
    echo "fuzz.sh: clang with libFuzzer not found; installing clang and libclang-rt-14-dev" >&2
    sudo_cmd=()
    [[ "$(id -u)" -ne 0 ]] && sudo_cmd=(sudo)
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq clang libclang-rt-14-dev
fi

jobs="${FUZZ_BUILD_JOBS:-2}"
cmake --preset fuzz > /dev/null
cmake --build --preset fuzz --target fuzz_gltf_loader -j "$jobs"

dir="build/fuzz/tests/fuzz"
binary="$dir/fuzz_gltf_loader"

if [[ "${1:-}" == "--replay" ]]; then
    shift
    exec "$binary" "$@"
fi

seconds="${1:-60}"
[[ $# -gt 0 ]] && shift
if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
    echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2
    exit 2
fi
mkdir -p "$dir/corpus"
exec "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -dict=tests/fixtures/gltf/gltf.dict -artifact_prefix="$dir/" "$@" \
    "$dir/corpus" tests/fixtures/gltf scenes
