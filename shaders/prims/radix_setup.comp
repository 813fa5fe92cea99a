#version 460
// For a radix sort whose count lives on the GPU: writes the length of the digit histogram,
// ceil(min(count, maxCount) / chunkSize) * kBuckets, where the histogram scan reads its own count,
// and the indirect dispatch of the histogram and scatter kernels for that many chunks, so that a sort of
// few keys in a large buffer (the ray sorter's chunks) does not dispatch for the buffer's size.
// One invocation. Contract: reads countAddress[0], writes histogramCountAddress[0] and dispatchArgs.
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(push_constant, scalar) uniform Push { RadixSetupPush pc; };
layout(constant_id = 2) const uint kBuckets = 256;  // 1 << the sort's digit width

void main() {
    if (gl_LocalInvocationIndex != 0u || linearGroupIndex() != 0u) return;
    uint n = primCount(pc.countAddress, 0u, pc.maxCount);
    uint chunks = divCeil(n, pc.chunkSize);
    UintArray(pc.histogramCountAddress).v[0] = chunks * kBuckets;
    uint groups = divCeil(chunks, pc.chunksPerGroup);
    uint x = min(groups, pc.maxGroupsX);
    UVec4Array(pc.dispatchArgs).v[0] = uvec4(x, x == 0u ? 1u : divCeil(groups, x), 1u, 0u);
}
