#version 460
// raysort/gather: applies the sorted order to the queue's data (the "gather into sorted buffers" way of
// using it; engine/raysort/ray_sorter.h says which way is used and why): position i takes queue entry
// permutation[i], its ray, slot and payload (the shadow queue's contribution), into a second buffer; the
// same kernel with no permutation then copies them back, so the queue holds the sorted order in place
// and every later pass (shade, the next bounce's appends) sees it.
// Contract: reads rays through set 0 (a RayBuffer) and slots, payload at the entries; writes raysOut,
// slotsOut, payloadOut [0, count).
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "shared/ray.h"
#include "lib/common.glsl"

layout(set = 0, binding = 0) uniform usamplerBuffer raysIn;  // kTraceBindingRays: 2 texels per ray
layout(push_constant, scalar) uniform Push { RaySortGatherPush pc; };

void main() {
    uint count = min(UintArray(pc.countAddress).v[0], pc.maxCount);
    uint i = linearInvocationIndex();
    if (i >= count) return;
    uint e = pc.permutation != 0ul ? UintArray(pc.permutation).v[i] : i;
    Ray ray = Ray(uintBitsToFloat(texelFetch(raysIn, int(2u * e))),
                  uintBitsToFloat(texelFetch(raysIn, int(2u * e + 1u))));
    storeRayWords(pc.raysOut, i, ray);
    UintArray(pc.slotsOut).v[i] = UintArray(pc.slotsIn).v[e];
    if (pc.payloadIn != 0ul) {
        Uint64Array in64 = Uint64Array(pc.payloadIn), out64 = Uint64Array(pc.payloadOut);
        out64.v[2u * i] = in64.v[2u * e];
        out64.v[2u * i + 1u] = in64.v[2u * e + 1u];
    }
}
