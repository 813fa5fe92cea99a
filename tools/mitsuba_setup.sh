#!/usr/bin/env bash
# Makes build/mitsuba-venv: a Python virtual environment with Mitsuba 3 from PyPI, the peer renderer of
# `rendertool-bench render` (tools/mitsuba/README.md). Idempotent: a second run checks and changes nothing.
# Never needed by the test suite, whose Mitsuba tests skip without this environment.
#
# Debian packages: python3-venv, and libllvm19 for Mitsuba's llvm_* variants, which load libLLVM at run
# time (the scalar_* variants need no LLVM). Debian 12 also offers libllvm15 (Mesa's lavapipe uses it) and
# libllvm16, but Dr.Jit 1.5's kernels for the path integrator abort in their instruction selection
# ("Cannot select: fminimum"); 19.1.7 works. render_mitsuba.py points Dr.Jit at the newest libLLVM
# installed through DRJIT_LIBLLVM_PATH unless that is already set.
# Usage: tools/mitsuba_setup.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

mitsuba_version=3.9.1
drjit_version=1.5.0  # the Dr.Jit that mitsuba 3.9.1's wheel is built against
venv=build/mitsuba-venv
python=/usr/bin/python3  # Debian's: python3-venv below is its venv module

packages=(python3 python3-venv libllvm19)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "mitsuba_setup: installing Debian packages ${missing[*]}"
    if [[ $(id -u) -eq 0 ]]; then
        sudo=()
    elif command -v sudo >/dev/null; then
        sudo=(sudo)
    else
        echo "mitsuba_setup: error: packages ${missing[*]} are missing and installing them needs root (or sudo)" >&2
        exit 1
    fi
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
else
    echo "mitsuba_setup: Debian packages ${packages[*]} already installed"
fi

if [[ ! -x $venv/bin/python ]]; then
    echo "mitsuba_setup: creating the virtual environment $venv"
    mkdir -p build
    "$python" -m venv "$venv"
fi
installed=$("$venv/bin/python" -c 'import mitsuba, drjit; print(mitsuba.__version__, drjit.__version__)' \
    2>/dev/null || true)
if [[ $installed != "$mitsuba_version $drjit_version" ]]; then
    echo "mitsuba_setup: installing mitsuba==$mitsuba_version drjit==$drjit_version from PyPI" \
        "(found: ${installed:-none})"
    "$venv/bin/python" -m pip install -q --disable-pip-version-check \
        "mitsuba==$mitsuba_version" "drjit==$drjit_version"
else
    echo "mitsuba_setup: $venv already has mitsuba $mitsuba_version, drjit $drjit_version"
fi

# Versions, variants, the libLLVM Dr.Jit loads, and an 8x8 llvm_ad_rgb render; fails if that cannot run.
"$venv/bin/python" tools/mitsuba/render_mitsuba.py --check
echo "mitsuba_setup: ready: $venv/bin/python tools/mitsuba/render_mitsuba.py SCENE.xml --variant llvm_ad_rgb ..."
