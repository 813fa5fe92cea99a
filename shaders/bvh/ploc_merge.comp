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
#include "lib/ploc.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };
layout(set = 0, binding = 0) uniform samplerBuffer clusters;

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
        plocStoreVec4(pc.clustersOut, 2u * slot, a0);
        plocStoreVec4(pc.clustersOut, 2u * slot + 1u, a1);
        return;
    }
    vec4 b0 = texelFetch(clusters, int(2u * j));
    vec4 b1 = texelFetch(clusters, int(2u * j + 1u));
    uint node = pc.primCount - 2u - ((pc.primCount - m) + (j - positions.v[j]));
    uint height = plocWriteNode(node, a0, a1, b0, b1, pc.nodes, pc.parents);
    plocStoreVec4(pc.clustersOut, 2u * slot, vec4(min(a0.xyz, b0.xyz), uintBitsToFloat(node)));
    plocStoreVec4(pc.clustersOut, 2u * slot + 1u, vec4(max(a1.xyz, b1.xyz), uintBitsToFloat(height << kBvhPlocHeightShift)));
    if (node == 0u) BvhBuildHeaderRef(pc.header).h.treeHeight = height;
}
