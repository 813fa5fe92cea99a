// The BVH as traversal shaders read it, written by both GPU builders (bvh/layout) and by the CPU
// reference builders in engine/bvh (so SAH cost, validation and the CPU ray test share one layout).
//
// A binary tree of 64-byte nodes; node 0 is always the root. Each node holds both children's boxes, so a
// traversal step loads one node and tests two boxes (Aila & Laine 2009's layout). Leaves are not nodes:
// a leaf child is a range [index, index + count) into Bvh::primIndices, the triangle ids in leaf order.
//
// Child fields, per side (left = the first 32 bytes, right = the last 32):
//   min.xyz, max.xyz  the child's box (world space); an empty child has min = +inf and max = -inf
//   min.w             uintBitsToFloat(index): count == 0: the inner node's index in the node array;
//                     count >= 1: the first slot of the leaf's range in primIndices;
//                     kBvhInvalidIndex for an empty child (only in a tree of 0 or 1 triangles)
//   max.w             uintBitsToFloat(count): 0 = inner node, >= 1 = leaf with that many triangles
// Inner-node ids are the split positions of the binary radix tree over the sorted Morton codes
// (Apetrei 2014): node s splits the sorted order between positions s and s + 1, with the root's id
// swapped with 0. The order therefore depends only on the tree, not on the builder that made it.
#ifndef RT_SHARED_BVH_NODE_H
#define RT_SHARED_BVH_NODE_H
#include "prelude.h"

RT_GPU_BEGIN

RT_GPU_CONST kBvhInvalidIndex = 0xFFFFFFFFu;
RT_GPU_CONST kBvhRootIndex = 0u;
// Bvh::parents[i] = the parent's index | kBvhParentRightBit when node i is its right child;
// kBvhInvalidIndex at the root.
RT_GPU_CONST kBvhParentRightBit = 0x80000000u;

struct BvhNode {
    vec4 leftMin;
    vec4 leftMax;
    vec4 rightMin;
    vec4 rightMax;
};

RT_GPU_END

#ifdef __cplusplus
static_assert(sizeof(rt::gpu::BvhNode) == 64);
#else
layout(buffer_reference, scalar, buffer_reference_align = 16) buffer BvhNodeArray { BvhNode v[]; };

// The bvh_node.h id of the inner node that splits at `split`, given the root's split.
uint bvhCanonicalId(uint split, uint rootSplit) {
    return split == rootSplit ? 0u : (split == 0u ? rootSplit : split);
}

uint bvhLeftIndex(BvhNode n) { return floatBitsToUint(n.leftMin.w); }
uint bvhLeftCount(BvhNode n) { return floatBitsToUint(n.leftMax.w); }
uint bvhRightIndex(BvhNode n) { return floatBitsToUint(n.rightMin.w); }
uint bvhRightCount(BvhNode n) { return floatBitsToUint(n.rightMax.w); }
#endif
#endif
