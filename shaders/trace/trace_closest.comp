#version 460
// Closest hit for a batch of rays: hits[i] = the nearest triangle that rays[i] hits (lib/traverse.glsl).
// Contract: reads rays[0 .. count) (set 1, a RayBuffer), writes hits[0 .. count) once each, where count =
// pc.rayCount or the GPU-side count at pc.rayCountAddress (clamped to pc.rayCount, the threads dispatched). With statistics
// on (specialization constant 3) also writes rayStats[i] and one TraceGroupStats per subgroup.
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
    Hit hit = traceClosestHit(ray, valid, pc.rootIndex, c, truncated);
    if (valid) {
        storeHitWords(pc.hits, i, hit);
        if (truncated && pc.truncated != 0) atomicAdd(UintArray(pc.truncated).v[0], 1u);
        if (kTraceStatistics)
            TraceRayStatsArray(pc.rayStats).v[i] = TraceRayStats(c.nodes, c.triangles, c.iterations, 0u);
    }
    traceWriteGroupStats(c, pc);
}
