#version 460
// bvh/bounds, step 1 of the LBVH build: each triangle's box and centre point (the barycentre or the centre
// of its box, the seed's two choices), and the scene box as a GPU reduction: subgroup min/max, then one
// set of global atomicMin/atomicMax per subgroup on ordered-uint keys (lib/aabb.glsl), so neither float
// atomics nor a second dispatch nor work-group barriers are needed (barriers are costly on llvmpipe, and
// measured no faster here with a shared-memory stage in between).
// Contract: reads positions[] and triangles[3 * primCount]; writes primBoxes[i] and centroids[i] for
// i < primCount; atomically lowers header.sceneMinKey / raises header.sceneMaxKey, which the caller has
// filled with 0xFFFFFFFF / 0 before.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"

layout(push_constant, scalar) uniform Push { BvhBoundsPush pc; };

void main() {
    uint i = linearInvocationIndex();

    uvec3 minKey = uvec3(0xFFFFFFFFu);
    uvec3 maxKey = uvec3(0u);
    if (i < pc.primCount) {
        UintArray tris = UintArray(pc.triangles);
        Vec4Array pos = Vec4Array(pc.positions);
        vec3 a = pos.v[tris.v[3u * i + 0u]].xyz;
        vec3 b = pos.v[tris.v[3u * i + 1u]].xyz;
        vec3 c = pos.v[tris.v[3u * i + 2u]].xyz;
        vec3 lo = min(min(a, b), c);
        vec3 hi = max(max(a, b), c);
        // precise: the CPU reference evaluates (a + b + c) / 3 in the same order.
        precise vec3 centre = pc.centroidMode == kBvhCentroidBBox ? (lo + hi) * 0.5 : (a + b + c) / 3.0;
        Vec4Array boxes = Vec4Array(pc.primBoxes);
        boxes.v[2u * i] = vec4(lo, 0.0);
        boxes.v[2u * i + 1u] = vec4(hi, 0.0);
        Vec4Array(pc.centroids).v[i] = vec4(centre, 0.0);
        minKey = orderedKeyFromVec3(lo);
        maxKey = orderedKeyFromVec3(hi);
    }
    minKey = subgroupMin(minKey);
    maxKey = subgroupMax(maxKey);
    if (subgroupElect() && minKey.x != 0xFFFFFFFFu) {
        BvhBuildHeaderRef header = BvhBuildHeaderRef(pc.header);
        for (int a = 0; a < 3; ++a) {
            atomicMin(header.h.sceneMinKey[a], minKey[a]);
            atomicMax(header.h.sceneMaxKey[a], maxKey[a]);
        }
    }
}
