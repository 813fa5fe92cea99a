#version 460
// Test kernel (tests/gpu/test_trace_robustness.cpp): out[i] = offsetRayOrigin(points[i].xyz,
// normals[i].xyz), to compare lib/ray_offset.glsl with its host copy in engine/trace/cpu_trace.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace_test.h"
#include "lib/common.glsl"
#include "lib/ray_offset.glsl"

layout(push_constant, scalar) uniform Push { TraceRayOffsetTestPush pc; };

void main() {
    uint i = linearInvocationIndex();
    if (i >= pc.count) return;
    Vec4Array points = Vec4Array(pc.points);
    vec3 p = points.v[i].xyz;
    vec3 n = points.v[pc.count + i].xyz;
    Vec4Array(pc.offsetPoints).v[i] = vec4(offsetRayOrigin(p, n), 0.0);
}
