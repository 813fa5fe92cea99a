#version 460
// Wavefront "shadow": any-hit traversal of the shadow queue (set 1) with the alpha hook, then each
// unoccluded ray adds its contribution (computed by pt_shade with the light's MIS weight) to its path's
// radiance. A path has at most one shadow ray per bounce, so each slot is written by one invocation and
// the sum's order is fixed: shade's terms first, then this one, bounce by bounce.
// Contract: reads shadow rays, slots and contributions [0, count); writes radiance of those slots; the
// TracePush hits buffer is unused (the occluder is consumed here).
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
    uint occluder = traceAnyHit(ray, valid, pc.rootIndex, c, truncated);
    if (valid) {
        if (occluder == kHitMiss) {
            uint slot = texelFetch(ptShadowSlotTexels, int(i)).x;
            vec4 sum = texelFetch(ptRadianceTexels, int(slot)) + vec4(texelFetch(ptShadowContributionTexels, int(i)).rgb, 0.0);
            uvec4 bits = floatBitsToUint(sum);
            Uint64Array w = Uint64Array(frame.radiance);
            w.v[2u * slot] = packUint2x32(bits.xy);
            w.v[2u * slot + 1u] = packUint2x32(bits.zw);
        }
        if (truncated && pc.truncated != 0) atomicAdd(UintArray(pc.truncated).v[0], 1u);
        if (kTraceStatistics)
            TraceRayStatsArray(pc.rayStats).v[i] = TraceRayStats(c.nodes, c.triangles, c.iterations, 0u);
    }
    traceWriteGroupStats(c, pc);
}
