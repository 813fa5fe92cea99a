#version 460
// bvh/bounds, step 1 of the LBVH build: the scene box as a GPU reduction over the triangles' boxes:
// per-invocation folds, subgroup min/max, then one set of global atomicMin/atomicMax per subgroup on
// ordered-uint keys (lib/aabb.glsl), so neither float atomics nor a second dispatch nor work-group
// barriers are needed.
// Triangle boxes and centre points are not stored: bvh/morton and the leaf steps of the hierarchy passes
// recompute them from the geometry texels (lib/geometry_texels.glsl), which on this machine costs less
// than a 48-byte write here and the reads there (docs/bvh.md, "Memory traffic").
// When every vertex belongs to a triangle (GpuSceneGeometry::everyVertexUsed, true for loaded scenes), the
// union of the triangles' boxes is the box of the vertices: specialization constant 2 then reduces over
// the vertices, one sequential texel each instead of a triangle and three gathered vertices (bvh/bounds
// 11.4 -> 4.7 ms at 1M triangles, docs/bvh.md).
// Contract: reads the geometry texels of triangles (or vertices) [0, count); atomically lowers
// header.sceneMinKey / raises header.sceneMaxKey, which the caller has filled with 0xFFFFFFFF / 0 before.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhBoundsPush pc; };
layout(constant_id = 2) const bool kOverVertices = false;

void main() {
    // Each invocation folds kBvhBoundsItemsPerInvocation items, the work-group's block one row of
    // kWorkgroupSize consecutive items at a time, so each subgroup issues its six global atomics once per
    // that many items: on lavapipe the two threads' atomics on the one header line were most of the pass.
    uint base = linearGroupIndex() * kWorkgroupSize * kBvhBoundsItemsPerInvocation + gl_LocalInvocationIndex;
    vec3 lo = vec3(1.0 / 0.0), hi = vec3(-1.0 / 0.0);
    for (uint k = 0u; k < kBvhBoundsItemsPerInvocation; ++k) {
        uint i = base + k * kWorkgroupSize;
        if (i >= pc.count) break;
        vec3 itemLo, itemHi;
        if (kOverVertices) {
            itemLo = itemHi = geometryVertex(i);
        } else {
            geometryTriangleBox(i, itemLo, itemHi);
        }
        lo = min(lo, itemLo);
        hi = max(hi, itemHi);
    }
    bool any = base < pc.count;
    uvec3 minKey = any ? orderedKeyFromVec3(lo) : uvec3(0xFFFFFFFFu);
    uvec3 maxKey = any ? orderedKeyFromVec3(hi) : uvec3(0u);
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
