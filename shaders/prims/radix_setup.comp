#version 460
// For a radix sort whose count lives on the GPU: writes the length of the digit histogram,
// ceil(min(count, maxCount) / chunkSize) * kRadixBuckets, where the histogram scan reads its own count.
// One invocation. Contract: reads countAddress[0], writes histogramCountAddress[0].
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(push_constant, scalar) uniform Push { RadixSetupPush pc; };

void main() {
    if (gl_LocalInvocationIndex != 0u || linearGroupIndex() != 0u) return;
    uint n = primCount(pc.countAddress, 0u, pc.maxCount);
    UintArray(pc.histogramCountAddress).v[0] = divCeil(n, pc.chunkSize) * kRadixBuckets;
}
