#version 460
// Any hit for a batch of shadow rays: occluders[i] = the id of some triangle that rays[i] hits within
// (tMin, tMax), or kHitMiss when none does; traversal stops at the first one it finds (lib/traverse.glsl).
// Contract: as trace_closest.comp, with one uint per ray in place of a Hit.
#extension GL_GOOGLE_include_directive : require
#include "shared/trace.h"
#include "lib/common.glsl"
#include "lib/traverse.glsl"

layout(push_constant, scalar) uniform Push { TracePush pc; };

void main() {
    uint i = traceRayIndex(pc);
    uint count = pc.rayCount;
    if (pc.rayCountAddress != 0) count = min(count, UintArray(pc.rayCountAddress).v[0]);
    TraceCounters c = traceCountersZero();
    bool valid = i < count;
    Ray ray = Ray(vec4(0.0), vec4(0.0, 0.0, 1.0, 0.0));
    if (valid) ray = traceLoadRay(i);
    bool truncated;
    uint occluder = traceAnyHit(ray, valid, pc.rootIndex, c, truncated);
    if (valid) {
        UintArray(pc.hits).v[i] = occluder;
        if (truncated && pc.truncated != 0) atomicAdd(UintArray(pc.truncated).v[0], 1u);
        if (kTraceStatistics)
            TraceRayStatsArray(pc.rayStats).v[i] = TraceRayStats(c.nodes, c.triangles, c.iterations, 0u);
    }
    traceWriteGroupStats(c, pc);
}
