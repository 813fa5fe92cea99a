#version 460
// raysort/compress, after the stream compaction of the head flags into ChunkBase (Garanzha and Loop 2010,
// sec. 3.2, "ray array compaction"): chunk j's key ChunkHash[j] = keys[ChunkBase[j]] and its size
// ChunkSize[j] = ChunkBase[j + 1] - ChunkBase[j] (the last one's against the ray count), and j itself as
// the value the chunk sort carries. It also clears the head flag at ChunkBase[j]: those were the only ones,
// so the flags are all 0 afterwards and the decompression can set its own in the same array.
// Contract: reads chunkBase [0, chunkCount) and keys at those positions; writes chunkKeys, chunkSizes and
// chunkIds [0, chunkCount) and heads at the chunk bases.
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "lib/common.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
layout(push_constant, scalar) uniform Push { RaySortChunksPush pc; };

void main() {
    uint chunks = min(UintArray(pc.chunkCountAddress).v[0], pc.maxCount);
    uint rays = min(UintArray(pc.rayCountAddress).v[0], pc.maxCount);
    uint j = linearInvocationIndex();
    if (j >= chunks) return;
    UintArray base = UintArray(pc.chunkBase);
    uint first = base.v[j];
    uint end = j + 1u < chunks ? base.v[min(j + 1u, chunks - 1u)] : rays;
    if (kKeyWords == 2u)
        Uint64Array(pc.chunkKeys).v[j] = Uint64Array(pc.keys).v[first];
    else
        UintArray(pc.chunkKeys).v[j] = UintArray(pc.keys).v[first];
    UintArray(pc.chunkSizes).v[j] = end - first;
    UintArray(pc.chunkIds).v[j] = j;
    UintArray(pc.heads).v[first] = 0u;
}
