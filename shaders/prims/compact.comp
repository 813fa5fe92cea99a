#version 460
// Stream compaction: output[k] = the k-th element whose keep flag is non-zero, in input order; the kept
// count goes to pc.keptAddress. This is level 0 of the keep-flag prefix sum (scan_reduce.comp with
// kScanNormalize produced the per-tile counts, and the scan of those counts is pc.offsets), scattering
// instead of writing the scan, so the positions never reach memory (Billeter et al., "Efficient Stream
// Compaction on Wide SIMD Many-Core Architectures", HPG 2009, sec. 3: count, scan, move).
// Elements (kElementWords): 0 = the element's index (values unused), 1 = uint32, 2 = uint64.
// Contract: reads flags[0 .. n) and values of kept elements; writes output[0 .. kept). output must not
// overlap values.
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"
#include "lib/scan.glsl"

layout(constant_id = 2) const uint kItemsPerThread = 8;
layout(constant_id = 3) const uint kElementWords = 1;
layout(push_constant, scalar) uniform Push { CompactPush pc; };

void main() {
    const uint tileSize = kWorkgroupSize * kItemsPerThread;
    uint n = primCount(pc.countAddress, pc.hostCount, pc.maxCount);
    uint tile = linearGroupIndex();
    // Tile 0 always runs so that a single-tile compaction writes a count of 0 for an empty input.
    if (tile >= max(divCeil(n, tileSize), 1u)) return;
    UintArray flags = UintArray(pc.flags);
    uint first = tile * tileSize + gl_LocalInvocationIndex * kItemsPerThread;
    bool keep[kItemsPerThread];
    uint kept = 0u;
    [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
        uint idx = first + i;
        keep[i] = idx < n && flags.v[idx] != 0u;
        kept += keep[i] ? 1u : 0u;
    }
    uint total;
    uint pos = workgroupExclusiveAdd(kept, total);
    if (pc.offsets != 0ul) pos += UintArray(pc.offsets).v[tile];
    [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
        uint idx = first + i;
        if (keep[i]) {
            if (kElementWords == 0u) {
                UintArray(pc.dst).v[pos] = idx;
            } else if (kElementWords == 1u) {
                UintArray(pc.dst).v[pos] = UintArray(pc.values).v[idx];
            } else {
                Uint64Array(pc.dst).v[pos] = Uint64Array(pc.values).v[idx];
            }
            ++pos;
        }
    }
    if (pc.offsets == 0ul && pc.keptAddress != 0ul && gl_LocalInvocationIndex == 0u)
        UintArray(pc.keptAddress).v[0] = total;
}
