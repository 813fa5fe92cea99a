#version 460
// bvh/collapse (--max-leaf-size L > 1): every subtree of at most L triangles becomes one leaf, a range of
// the sorted triangles (they are contiguous: a subtree covers a range of the sorted order). The nodes
// that stay (keep = 1: more than L triangles, or the root) are renumbered by the exclusive prefix sum of
// keep, which preserves the split-position order and keeps the root at 0; their children are rewritten:
// a collapsed inner child becomes a leaf child with its box and range, a kept one gets its new id.
// Contract: reads the full tree (nodes, parents from bvh/layout and bvh/boxes), ranges, keep, newIds;
// writes outNodes and outParents[newIds[c]] for every kept c. One thread per full-tree node.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhCollapsePush pc; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer UVec2Array { uvec2 v[]; };

// Rewrites one child (w components of its two vec4s: index and count).
void relink(inout vec4 lo, inout vec4 hi) {
    uint index = floatBitsToUint(lo.w);
    uint count = floatBitsToUint(hi.w);
    if (count != 0u || index == kBvhInvalidIndex) return;  // a leaf already (or an empty child)
    if (UintArray(pc.keep).v[index] != 0u) {
        lo.w = uintBitsToFloat(UintArray(pc.newIds).v[index]);
        return;
    }
    uvec2 range = UVec2Array(pc.ranges).v[index];
    lo.w = uintBitsToFloat(range.x);
    hi.w = uintBitsToFloat(range.y - range.x + 1u);
}

void main() {
    uint c = linearInvocationIndex();
    if (pc.primCount < 2u || c >= pc.primCount - 1u) return;
    if (UintArray(pc.keep).v[c] == 0u) return;
    BvhNode node = BvhNodeArray(pc.nodes).v[c];
    relink(node.leftMin, node.leftMax);
    relink(node.rightMin, node.rightMax);
    uint id = UintArray(pc.newIds).v[c];
    BvhNodeArray(pc.outNodes).v[id] = node;
    uint parent = UintArray(pc.parents).v[c];
    UintArray(pc.outParents).v[id] = parent == kBvhInvalidIndex
                                         ? kBvhInvalidIndex
                                         : UintArray(pc.newIds).v[parent & ~kBvhParentRightBit] |
                                               (parent & kBvhParentRightBit);
}
