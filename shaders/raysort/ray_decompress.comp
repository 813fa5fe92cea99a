#version 460
// raysort/decompress, the scatter before the segmented scan (Garanzha and Loop 2010, sec. 3.4): sorted
// chunk k starts at output position p = ScanChunkSize[k]; S[p] = ChunkBase of the chunk and HeadFlags[p] =
// 1, so that the inclusive segmented scan of S (all ones elsewhere) bounded by the flags gives ChunkBase +
// offset within the chunk, the queue entry of every sorted position. With kRestore, run after the scan, it
// puts back S[p] = 1 and HeadFlags[p] = 0: S stays all ones between sorts (filled once when allocated) and
// no pass over every ray refills it.
// Contract: reads scanSizes (and sortedBases) [0, count); writes segmentValues and heads at those positions.
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "lib/common.glsl"

layout(constant_id = 2) const bool kRestore = false;
layout(push_constant, scalar) uniform Push { RaySortDecompressPush pc; };

void main() {
    uint count = min(UintArray(pc.countAddress).v[0], pc.maxCount);
    uint k = linearInvocationIndex();
    if (k >= count) return;
    uint p = UintArray(pc.scanSizes).v[k];
    UintArray(pc.segmentValues).v[p] = kRestore ? 1u : UintArray(pc.sortedBases).v[k];
    UintArray(pc.heads).v[p] = kRestore ? 0u : 1u;
}
