#version 460
// Test kernel: target[firstElement + i] = hash(firstElement + i, seed) for i < count. Used to prove that
// device addresses reach past maxStorageBufferRange and that large dispatches fold into 2D correctly.
#extension GL_GOOGLE_include_directive : require
#include "shared/fill_pattern.h"
#include "lib/common.glsl"
#include "lib/rng.glsl"

layout(push_constant, scalar) uniform Push { FillPatternPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.count) return;
    uint64_t element = pc.firstElement + uint64_t(i);
    UintArray(pc.target + element * 4ul).v[0] = hashCombine(uint(element), pc.seed);
}
