#!/usr/bin/env bash
# The README's second command (and CI's): set up and build, then run the whole test suite
# (labels unit, gpu, image; the validation layer is on in every GPU test).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh" release
cd "$root"
ctest --preset release -j "$(nproc)" --timeout 600 "$@"
