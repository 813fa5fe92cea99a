#version 460
// bvh/hierarchy (--bvh ploc), last pass: the last kBvhPlocFinishCount clusters (or fewer) merged by one
// work-group, the cluster array in shared memory and barriers between the steps of each iteration instead
// of a dispatch per step (on lavapipe a dispatch and barrier costs tens of microseconds, and the tail of a
// build is dozens of iterations over a few hundred clusters). Each iteration is ploc_nearest, the prefix sum
// of the survivors and ploc_merge as one: the same choices, node ids and layout. After
// kBvhPlocFinishIterations nearest-neighbour iterations, forced pairings (i with i ^ 1) end it within
// kBvhPlocFinishBound, which bounds the depth it adds.
// Contract: one work-group of kBvhWorkgroupSize; runs only for 1 < state.clusterCount <= kBvhPlocFinishCount;
// reads the live cluster array (state.current picks clustersA or clustersB); writes the nodes and parents of
// its merges and header.treeHeight with the root.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/scan.glsl"
#include "lib/ploc.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };

shared vec4 sLo[kBvhPlocFinishCount];  // (lo.xyz, index) per cluster
shared vec4 sHi[kBvhPlocFinishCount];  // (hi.xyz, count | height << 16)
shared uint sNearest[kBvhPlocFinishCount];
shared uint sPositions[kBvhPlocFinishCount];

uint nearestOf(uint i, uint m, bool forced) {
    if (forced) return (i ^ 1u) < m ? i ^ 1u : i;
    vec3 lo = sLo[i].xyz, hi = sHi[i].xyz;
    uint best = i;
    float bestArea = 1.0 / 0.0;
    uint first = i > pc.radius ? i - pc.radius : 0u;
    uint last = min(m - 1u, i + pc.radius);
    for (uint j = first; j <= last; ++j) {
        float area = plocHalfArea(min(lo, sLo[j].xyz), max(hi, sHi[j].xyz));
        bool better = j != i && (best == i || plocPairBefore(area, i, j, bestArea, best));
        best = better ? j : best;
        bestArea = better ? area : bestArea;
    }
    return best;
}

void main() {
    BvhPlocStateRef state = BvhPlocStateRef(pc.state);
    uint m = state.s.clusterCount;
    if (m <= 1u || m > kBvhPlocFinishCount) return;  // the whole work-group, so barriers stay uniform
    uint i = gl_LocalInvocationIndex;
    Vec4Array live = Vec4Array(state.s.current == 0u ? pc.clustersA : pc.clustersB);
    if (i < m) {
        sLo[i] = live.v[2u * i];
        sHi[i] = live.v[2u * i + 1u];
    }
    barrier();
    const uint n = pc.primCount;
    for (uint it = 0u; it < kBvhPlocFinishBound && m > 1u; ++it) {
        bool forced = it >= kBvhPlocFinishIterations || pc.radius == 0u;
        uint j = i < m ? nearestOf(i, m, forced) : i;
        sNearest[i] = j;
        barrier();
        bool mutual = i < m && j != i && sNearest[j] == i;
        uint keep = i < m && !(mutual && j < i) ? 1u : 0u;
        uint total;
        uint slot = workgroupExclusiveAdd(keep, total);
        sPositions[i] = slot;
        barrier();
        vec4 lo = sLo[min(i, m - 1u)], hi = sHi[min(i, m - 1u)];
        if (keep != 0u && mutual) {  // j > i: this one writes the pair's node
            vec4 b0 = sLo[j], b1 = sHi[j];
            uint node = n - 2u - ((n - m) + (j - sPositions[j]));
            uint height = plocWriteNode(node, lo, hi, b0, b1, pc.nodes, pc.parents);
            lo = vec4(min(lo.xyz, b0.xyz), uintBitsToFloat(node));
            hi = vec4(max(hi.xyz, b1.xyz), uintBitsToFloat(height << kBvhPlocHeightShift));
            if (node == 0u) BvhBuildHeaderRef(pc.header).h.treeHeight = height;
        }
        barrier();  // every cluster read before the compaction overwrites it
        if (keep != 0u) {
            sLo[slot] = lo;
            sHi[slot] = hi;
        }
        barrier();
        m = total;
    }
}
