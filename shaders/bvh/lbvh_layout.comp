#version 460
// bvh/layout (--bvh split-list; Karras builds write the layout in lbvh_bottom_up.comp). Renumbers the
// intermediate tree (builder-specific node ids, shared/bvh_build.h) into the traversal layout of shared/bvh_node.h, whose node id is the split
// position with the root's swapped with 0, so that bvh/boxes can fill the final nodes bottom-up:
// parents[c] and leafParents[k] get the bvh_node.h id of the parent, with kBvhParentRightBit when the
// child is the right one. A child is on the right exactly when its split (or position) lies past its
// parent's split: the sorted order is the in-order of the tree. One thread per inner node; it also
// relinks that node's leaf children. The trees of 0 and 1 triangles are written here whole. With
// --max-leaf-size L > 1 it also marks the nodes that stay nodes (more than L triangles, or the root) and
// records every node's range for bvh/collapse.
// Contract: reads buildNodes, header.rootSplit, and for n = 1 triangle 0 (geometry texels); writes parents[max(n - 1, 1)],
// leafParents[n], for n < 2 nodes[0] (and primIds[0]), and for L > 1 keep[n - 1] and ranges[n - 1].
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhLayoutPush pc; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer UVec2Array { uvec2 v[]; };

void main() {
    uint b = linearInvocationIndex();
    uint n = pc.primCount;
    if (n < 2u) {
        if (b != 0u) return;
        vec4 emptyLo = vec4(aabbEmptyMin(), uintBitsToFloat(kBvhInvalidIndex));
        vec4 emptyHi = vec4(aabbEmptyMax(), uintBitsToFloat(0u));
        BvhNode root = BvhNode(emptyLo, emptyHi, emptyLo, emptyHi);
        if (n == 1u) {
            vec3 lo, hi;
            geometryTriangleBox(0u, lo, hi);
            root.leftMin = vec4(lo, uintBitsToFloat(0u));
            root.leftMax = vec4(hi, uintBitsToFloat(1u));
            UintArray(pc.primIds).v[0] = 0u;  // nothing else writes it when 30-bit keys carry the ids
        }
        BvhNodeArray(pc.nodes).v[0] = root;
        UintArray(pc.parents).v[0] = kBvhInvalidIndex;
        return;
    }
    if (b >= n - 1u) return;
    uint rootSplit = BvhBuildHeaderRef(pc.header).h.rootSplit;
    BvhBuildNodeArray buildNodes = BvhBuildNodeArray(pc.buildNodes);
    BvhBuildNode bn = buildNodes.v[b];
    uint id = bvhCanonicalId(bn.split, rootSplit);
    uint parent = kBvhInvalidIndex;
    if (bn.parent != kBvhInvalidIndex) {
        uint parentSplit = buildNodes.v[bn.parent].split;
        parent = bvhCanonicalId(parentSplit, rootSplit) | (bn.split > parentSplit ? kBvhParentRightBit : 0u);
    }
    UintArray(pc.parents).v[id] = parent;
    if (pc.maxLeafSize > 1u) {
        // The root always stays a node: the layout has no leaf roots.
        bool keep = id == 0u || bn.last - bn.first + 1u > pc.maxLeafSize;
        UintArray(pc.keep).v[id] = keep ? 1u : 0u;
        UVec2Array(pc.ranges).v[id] = uvec2(bn.first, bn.last);
    }
    UintArray leafParents = UintArray(pc.leafParents);
    if ((bn.left & kBvhLeafFlag) != 0u) leafParents.v[bn.left & ~kBvhLeafFlag] = id;
    if ((bn.right & kBvhLeafFlag) != 0u) leafParents.v[bn.right & ~kBvhLeafFlag] = id | kBvhParentRightBit;
}
