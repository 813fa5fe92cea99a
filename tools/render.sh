#!/usr/bin/env bash
# The README's first command: set up and build on first use, then run rendertool with the given options
# (default: the built-in job to out.exr).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/setup.sh" release >&2
exec "$root/build/release/app/rendertool" "$@"
