#version 460
// Test kernel (tests/gpu/test_trace_robustness.cpp): trace_any.comp with the alpha hook of
// lib/traverse.glsl defined, accepting a hit on an alpha-masked triangle only where its first
// barycentric is below 0.5, a rule the CPU reference (trace::AlphaMask) repeats.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace.h"
#include "lib/common.glsl"

#define RT_TRACE_ALPHA_HOOK
bool traceAlphaAccepts(uint triangleId, vec2 barycentrics) { return barycentrics.x < 0.5; }
#include "lib/traverse.glsl"

layout(push_constant, scalar) uniform Push { TracePush pc; };

void main() {
    uint i = traceRayIndex(pc);
    TraceCounters c = traceCountersZero();
    bool valid = i < pc.rayCount;
    Ray ray = Ray(vec4(0.0), vec4(0.0, 0.0, 1.0, 0.0));
    if (valid) ray = traceLoadRay(i);
    bool truncated;
    uint result = traceAnyHit(ray, valid, pc.rootIndex, c, truncated);
    if (valid) {
        UintArray(pc.hits).v[i] = result;
        if (truncated && pc.truncated != 0) atomicAdd(UintArray(pc.truncated).v[0], 1u);
    }
}
