#version 460
// Scan step of the inclusive segmented prefix sum (see segscan_reduce.comp). Level 0 writes
// output[i] = sum of values from the last head at or before i (element 0 always starts a segment); upper
// levels (kPairs = 1) write, in place, the exclusive segmented scan of their tile pairs: the sum carried
// into each tile of the level below. The carry into this tile is offsets[tile].y (0 at the top level).
// Each invocation owns kItemsPerThread consecutive elements: a serial scan, then one workgroup segmented
// scan of the per-invocation summaries. Contract: reads values/flags[0 .. len) and offsets; writes
// output[0 .. len); output may equal values.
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
    uint first = tile * tileSize + gl_LocalInvocationIndex * kItemsPerThread;
    uint sums[kItemsPerThread];
    bool heads[kItemsPerThread];  // a head at or before the element (level 0) or strictly before it (pairs)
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
        if (kPairs != 0u) {  // exclusive: the state before this pair
            sums[i] = run;
            heads[i] = saw;
        }
        run = head ? p.y : run + p.y;
        saw = saw || head;
        if (kPairs == 0u) {  // inclusive
            sums[i] = run;
            heads[i] = saw;
        }
    }
    uint carry = 0u;
    if (pc.offsets != 0ul) carry = PairArray(pc.offsets).v[tile].y;
    bool totalHead;
    uint totalValue;
    uint carryIn = workgroupSegmentedExclusiveAdd(saw, run, carry, totalHead, totalValue);
    [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
        uint idx = first + i;
        if (idx >= n) continue;
        uint value = heads[i] ? sums[i] : carryIn + sums[i];
        if (kPairs != 0u) {
            PairArray(pc.dst).v[idx] = uvec2(heads[i] ? 1u : 0u, value);
        } else {
            UintArray(pc.dst).v[idx] = value;
        }
    }
}
