#version 460
// Wavefront "extend": the closest hit of every ray in the extension queue being traced (set 1), through
// lib/traverse.glsl with the alpha hook of lib/pt_scene.glsl (MASK and BLEND materials). Contract: as
// trace_closest.comp, with the queue's length read on the GPU (TracePush::rayCountAddress) and an
// indirect dispatch sized from it (pt_queue_args.comp).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/trace.h"
#include "lib/common.glsl"
#define RT_PT_FEATURES_ID 6  // kPtSpecFeaturesTrace: after lib/traverse.glsl's constants
#include "lib/pt_scene.glsl"

#define RT_TRACE_ALPHA_HOOK
bool traceAlphaAccepts(uint triangleId, vec2 barycentrics) { return ptAlphaAccepts(triangleId, barycentrics); }
#include "lib/traverse.glsl"
#include "lib/raysort_order.glsl"  // kRaySortTraceOrder, spec constant 7

layout(push_constant, scalar) uniform Push { TracePush pc; };

void main() {
    uint count = min(pc.rayCount, UintArray(pc.rayCountAddress).v[0]);
    // Queue order, or the ray sorter's (lib/raysort_order.glsl): the queue entry this invocation traces.
    bool valid;
    uint i = kRaySortTraceOrder ? raySortTraceEntry(pc, count, valid) : traceRayIndex(pc);
    if (!kRaySortTraceOrder) valid = i < count;
    TraceCounters c = traceCountersZero();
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
