#version 460
// bvh/hierarchy (--bvh ploc), first pass: one leaf cluster per sorted triangle, in Morton order, the
// input of the first PLOC iteration (shared/bvh_build.h has the cluster layout).
// Contract: threads k < n; reads keys[k] (sorted), for 63-bit codes primIds[k], the geometry texels;
// writes clustersOut[k] and, for 30-bit codes, primIds[k] (the leaf order, for traversal).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/morton.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };

void main() {
    uint k = linearInvocationIndex();
    if (k >= pc.primCount) return;
    uint64_t code;
    uint prim = mortonLoadKeyAndPrimId(pc.keys, pc.primIds, k, code);
    if (kMortonBits == 30u) UintArray(pc.primIds).v[k] = prim;
    vec3 lo, hi;
    geometryTriangleBox(prim, lo, hi);
    Vec4Array clusters = Vec4Array(pc.clustersOut);
    clusters.v[2u * k] = vec4(lo, uintBitsToFloat(k));
    clusters.v[2u * k + 1u] = vec4(hi, uintBitsToFloat(1u));  // a leaf of height 0
}
