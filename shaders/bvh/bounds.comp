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

// Loads and stores use 64-bit words where two 32-bit fields sit side by side: llvmpipe executes every
// component of a global access as its own loop over the lanes, so a vertex costs 2 such loops, not 3, a
// triangle's indices 2, not 3, and its box 4 stores, not 8 (issue 5: bounds 30 -> see docs/bvh.md).
vec3 loadVertex(uint v) {
    uvec2 xy = unpackUint2x32(Uint64Array(pc.positions).v[2u * v]);
    return vec3(uintBitsToFloat(xy), FloatArray(pc.positions).v[4u * v + 2u]);
}

uint64_t pack2(float a, float b) { return packUint2x32(uvec2(floatBitsToUint(a), floatBitsToUint(b))); }

void main() {
    uint i = linearInvocationIndex();

    uvec3 minKey = uvec3(0xFFFFFFFFu);
    uvec3 maxKey = uvec3(0u);
    if (i < pc.primCount) {
        // Triangle i's indices are uints 3i .. 3i + 2: one 64-bit word holds the even-aligned pair of them.
        uint base = 3u * i;
        bool odd = (base & 1u) != 0u;
        uvec2 pair = unpackUint2x32(Uint64Array(pc.triangles).v[(base + 1u) >> 1]);
        uint single = UintArray(pc.triangles).v[odd ? base : base + 2u];
        uvec3 tri = odd ? uvec3(single, pair) : uvec3(pair, single);
        vec3 a = loadVertex(tri.x);
        vec3 b = loadVertex(tri.y);
        vec3 c = loadVertex(tri.z);
        vec3 lo = min(min(a, b), c);
        vec3 hi = max(max(a, b), c);
        // precise: the CPU reference evaluates (a + b + c) / 3 in the same order.
        precise vec3 centre = pc.centroidMode == kBvhCentroidBBox ? (lo + hi) * 0.5 : (a + b + c) / 3.0;
        Uint64Array boxes = Uint64Array(pc.primBoxes);
        boxes.v[4u * i] = pack2(lo.x, lo.y);
        boxes.v[4u * i + 1u] = pack2(lo.z, 0.0);
        boxes.v[4u * i + 2u] = pack2(hi.x, hi.y);
        boxes.v[4u * i + 3u] = pack2(hi.z, 0.0);
        Uint64Array centroids = Uint64Array(pc.centroids);
        centroids.v[2u * i] = pack2(centre.x, centre.y);
        centroids.v[2u * i + 1u] = pack2(centre.z, 0.0);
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
