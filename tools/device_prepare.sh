#!/usr/bin/env bash
# Run HERE (the development machine) before lending a GPU machine one call: builds the release binaries
# and packs them with every shared library they need that a bare CUDA image lacks (Vulkan loader,
# OpenEXR, tinygltf, Embree, TBB, ...) and a few small shared scenes into .device/ (git-ignored), which
# the device call carries. Then, on the device machine: `bash tools/device_run.sh` (see there).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
tools/setup.sh release >/dev/null
grep -qx '/.device/' .git/info/exclude 2>/dev/null || echo '/.device/' >>.git/info/exclude
rm -rf .device && mkdir -p .device/bin .device/lib .device/scenes
cp build/release/app/rendertool build/release/app/rendertool-bench .device/bin/
# Every non-glibc library the binaries link, resolved here; the device image has its own libc.
for bin in .device/bin/*; do
    ldd "$bin" | awk '/=> \//{print $3}'
done | sort -u | grep -Ev '/(libc|libm|libpthread|libdl|librt|libgcc_s|ld-linux[^/]*)\.so' |
    while read -r lib; do cp -L "$lib" .device/lib/; done
cp -L /usr/lib/x86_64-linux-gnu/libvulkan.so.1 .device/lib/
for s in chinesedragon sampleroom teapot; do cp -r "$root/../shared/scenes/$s" .device/scenes/; done
mkdir -p .device/scenes/builtin && cp scenes/*.gltf .device/scenes/builtin/
du -sh .device
echo "device_prepare: now run on the device: carry [.device], command 'bash tools/device_run.sh'"
