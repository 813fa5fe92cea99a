#version 460
// raysort/decompress, first step (Garanzha and Loop 2010, sec. 3.4, "unpacking"): the sorted chunks' sizes
// and bases, gathered through the ids the chunk sort carried, and the run heads of the sorted keys (where
// a run of equal keys starts: the packets never cross one). With kGatherChunks = false, for the direct
// sort, whose "chunks" are single rays, only the run heads are written.
// Contract: reads sortedKeys (and sortedIds, chunkSizes, chunkBase) for k < count; writes runHeads (and
// sortedSizes, sortedBases) [0, count).
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "lib/common.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
layout(constant_id = 3) const bool kGatherChunks = true;
layout(push_constant, scalar) uniform Push { RaySortChunkOrderPush pc; };

void main() {
    uint count = min(UintArray(pc.countAddress).v[0], pc.maxCount);
    uint k = linearInvocationIndex();
    if (k >= count) return;
    uint previous = max(k, 1u) - 1u;
    bool differs;
    if (kKeyWords == 2u) {
        Uint64Array keys = Uint64Array(pc.sortedKeys);
        differs = keys.v[k] != keys.v[previous];
    } else {
        UintArray keys = UintArray(pc.sortedKeys);
        differs = keys.v[k] != keys.v[previous];
    }
    UintArray(pc.runHeads).v[k] = (k == 0u || differs) ? 1u : 0u;
    if (kGatherChunks) {
        uint j = UintArray(pc.sortedIds).v[k];
        UintArray(pc.sortedSizes).v[k] = UintArray(pc.chunkSizes).v[j];
        UintArray(pc.sortedBases).v[k] = UintArray(pc.chunkBase).v[j];
    }
}
