#version 460
// Test kernel: out[i] = texelFetch(texels, i) for i < count, proving BindingSet + TexelBufferView.
#extension GL_GOOGLE_include_directive : require
#include "shared/fill_pattern.h"
#include "lib/common.glsl"

layout(set = 0, binding = 0) uniform samplerBuffer texels;
layout(push_constant, scalar) uniform Push { FillPatternPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.count) return;
    Vec4Array(pc.target).v[i] = texelFetch(texels, int(i));
}
