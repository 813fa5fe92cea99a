#version 460
// bvh/hierarchy (--bvh ploc): the merges and the compaction of one iteration. A survivor i goes to slot
// positions[i] of the next array; when it merged with j > i, it first writes their node: both clusters
// are that node's child slots as they stand. Node ids need no atomic: the merge whose right cluster is j
// is this iteration's merge number j - positions[j] (the clusters dropped before j), and the iterations
// before made n - m nodes, so it is node number (n - m) + that; ids count down from n - 2 so that the
// last merge, the root, is node 0 (bvh_node.h). The height of a merged cluster is 1 + its children's
// larger one; the root's is the tree's height (the traversal stack bound).
// Contract: threads i < state.clusterCount (indirect); reads the cluster texels, nearest, keep, positions;
// writes clustersOut[positions[i]] for survivors, nodes and parents of the merged pairs' nodes, and
// header.treeHeight with the root.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };
layout(set = 0, binding = 0) uniform samplerBuffer clusters;

// Stores go out as 64-bit words: llvmpipe runs every component of a buffer store as its own loop over the
// lanes, so a vec4 as two words is half the loops (a node's 16 floats would be 16).
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Words64 { uint64_t v[]; };

void storeVec4(uint64_t base, uint vec4Index, vec4 v) {
    Words64 words = Words64(base);
    words.v[2u * vec4Index] = packUint2x32(floatBitsToUint(v.xy));
    words.v[2u * vec4Index + 1u] = packUint2x32(floatBitsToUint(v.zw));
}

void main() {
    uint i = linearInvocationIndex();
    uint m = BvhPlocStateRef(pc.state).s.clusterCount;
    if (i >= m) return;
    if (UintArray(pc.keep).v[i] == 0u) return;  // merged into its left partner
    UintArray nearest = UintArray(pc.nearest);
    UintArray positions = UintArray(pc.positions);
    uint j = nearest.v[i];
    bool merge = j > i && nearest.v[j] == i;
    vec4 a0 = texelFetch(clusters, int(2u * i));
    vec4 a1 = texelFetch(clusters, int(2u * i + 1u));
    uint slot = positions.v[i];
    if (!merge) {
        storeVec4(pc.clustersOut, 2u * slot, a0);
        storeVec4(pc.clustersOut, 2u * slot + 1u, a1);
        return;
    }
    vec4 b0 = texelFetch(clusters, int(2u * j));
    vec4 b1 = texelFetch(clusters, int(2u * j + 1u));
    uint node = pc.primCount - 2u - ((pc.primCount - m) + (j - positions.v[j]));
    uint wordA = floatBitsToUint(a1.w), wordB = floatBitsToUint(b1.w);
    uint countA = wordA & kBvhPlocCountMask, countB = wordB & kBvhPlocCountMask;
    storeVec4(pc.nodes, 4u * node, a0);
    storeVec4(pc.nodes, 4u * node + 1u, vec4(a1.xyz, uintBitsToFloat(countA)));
    storeVec4(pc.nodes, 4u * node + 2u, b0);
    storeVec4(pc.nodes, 4u * node + 3u, vec4(b1.xyz, uintBitsToFloat(countB)));
    UintArray parents = UintArray(pc.parents);
    if (countA == 0u) parents.v[floatBitsToUint(a0.w)] = node;
    if (countB == 0u) parents.v[floatBitsToUint(b0.w)] = node | kBvhParentRightBit;
    uint height = 1u + max(wordA >> kBvhPlocHeightShift, wordB >> kBvhPlocHeightShift);
    storeVec4(pc.clustersOut, 2u * slot, vec4(min(a0.xyz, b0.xyz), uintBitsToFloat(node)));
    storeVec4(pc.clustersOut, 2u * slot + 1u, vec4(max(a1.xyz, b1.xyz), uintBitsToFloat(height << kBvhPlocHeightShift)));
    if (node == 0u) BvhBuildHeaderRef(pc.header).h.treeHeight = height;
}
