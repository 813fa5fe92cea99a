#version 460
// A plain copy, one uvec4 per invocation: the bandwidth ceiling rendertool-bench compares the sort with.
// Contract: output[i] = input[i] for i < vec4Count; the arrays must not overlap.
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { CopyPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.vec4Count) return;
    UVec4Array(pc.dst).v[i] = UVec4Array(pc.src).v[i];
}
