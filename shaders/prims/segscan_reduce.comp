#version 460
// Reduce step of the inclusive segmented prefix sum (reduce-then-scan, see scan_reduce.comp): summarizes
// each tile as the pair (any head in the tile, sum of the values after its last head, or of all of them).
// Pairs combine as (fa, va) + (fb, vb) = (fa | fb, fb ? vb : va + vb) (Blelloch, "Prefix Sums and Their
// Applications", 1990, sec. 1.5: segmented scan as a scan with this associative operator).
// Contract: level 0 reads values[0 .. len) and flags[0 .. len) (uint32, non-zero starts a segment); upper
// levels (kPairs = 1) read uvec2 pairs from values. Writes output[t] = uvec2(anyHead, sum) per tile t.
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"
#include "lib/scan.glsl"

layout(constant_id = 2) const uint kItemsPerThread = 8;
layout(constant_id = 3) const uint kPairs = 0;
layout(push_constant, scalar) uniform Push { SegScanPush pc; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer PairArray { uvec2 v[]; };

void main() {
    const uint tileSize = kWorkgroupSize * kItemsPerThread;
    uint n = levelLength(primCount(pc.countAddress, pc.hostCount, pc.maxCount), pc.level, tileSize);
    uint tile = linearGroupIndex();
    if (tile >= divCeil(n, tileSize)) return;
    // Blocked arrangement: the serial part below walks each invocation's elements in order.
    uint first = tile * tileSize + gl_LocalInvocationIndex * kItemsPerThread;
    uint run = 0u;
    bool saw = false;
    [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
        uint idx = first + i;
        bool valid = idx < n;
        uvec2 p = uvec2(0u);
        if (kPairs != 0u) {
            if (valid) p = PairArray(pc.values).v[idx];
        } else if (valid) {
            p = uvec2(UintArray(pc.flags).v[idx], UintArray(pc.values).v[idx]);
        }
        bool head = p.x != 0u;
        run = head ? p.y : run + p.y;
        saw = saw || head;
    }
    bool totalHead;
    uint totalValue;
    workgroupSegmentedExclusiveAdd(saw, run, 0u, totalHead, totalValue);
    if (gl_LocalInvocationIndex == 0u) PairArray(pc.dst).v[tile] = uvec2(totalHead ? 1u : 0u, totalValue);
}
