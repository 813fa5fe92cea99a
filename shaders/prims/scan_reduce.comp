#version 460
// Reduce step of the reduce-then-scan prefix sum (Merrill & Garland, "Single-pass Parallel Prefix Scan with
// Decoupled Look-back", 2016, sec. 3's "reduce-then-scan", chosen because lavapipe gives work-groups no
// forward-progress guarantee, so no work-group may wait on another).
// Contract: reads level `pc.level` of the scan (input[0 .. len)); writes output[t] = sum of tile t, one tile
// = kWorkgroupSize * kItemsPerThread elements, for t < ceil(len / tile). With kScanNormalize every input
// counts as (x != 0 ? 1 : 0), so keep flags reduce to keep counts.
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"
#include "lib/scan.glsl"

layout(constant_id = 2) const uint kItemsPerThread = 8;
layout(constant_id = 3) const uint kPairLoads = 0;  // input 8-byte aligned: load two elements per uint64
layout(push_constant, scalar) uniform Push { ScanPush pc; };

void main() {
    const uint tileSize = kWorkgroupSize * kItemsPerThread;
    uint n = levelLength(primCount(pc.countAddress, pc.hostCount, pc.maxCount), pc.level, tileSize);
    uint tile = linearGroupIndex();
    if (tile >= divCeil(n, tileSize)) return;
    bool normalize = (pc.flags & kScanNormalize) != 0u;
    UintArray src = UintArray(pc.src);
    // Work-group-strided order: the sum does not care, and each load instruction covers consecutive words.
    // With kPairLoads each invocation reads uint64 pairs: on lavapipe a load costs the same per lane
    // whatever its width up to 64 bits, so this halves the cost of the kernel.
    uint sum = 0u;
    if (kPairLoads != 0u) {
        uint firstPair = (tile * tileSize) / 2u + gl_LocalInvocationIndex;
        [[unroll]] for (uint i = 0u; i < kItemsPerThread / 2u; ++i) {
            uint idx = 2u * (firstPair + i * kWorkgroupSize);
            uvec2 x = uvec2(0u);
            if (idx + 1u < n) {
                x = unpackUint2x32(Uint64Array(pc.src).v[idx / 2u]);
            } else if (idx < n) {
                x.x = src.v[idx];
            }
            sum += normalize ? min(x.x, 1u) + min(x.y, 1u) : x.x + x.y;
        }
    } else {
        uint first = tile * tileSize + gl_LocalInvocationIndex;
        [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
            uint idx = first + i * kWorkgroupSize;
            uint x = idx < n ? src.v[idx] : 0u;
            sum += normalize ? min(x, 1u) : x;
        }
    }
    uint total = workgroupAdd(sum);
    if (gl_LocalInvocationIndex == 0u) UintArray(pc.dst).v[tile] = total;
}
