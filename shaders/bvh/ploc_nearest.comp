#version 460
// bvh/hierarchy (--bvh ploc): each cluster's nearest neighbour among the `radius` clusters on either side
// in the current (Morton-ordered) array, by the surface area of their union (Meister and Bittner 2018).
// Ties are broken by a total order on pairs (lib/ploc.glsl), which guarantees a merge per iteration.
// radius 0 is the forced pairing that ends the build within a known depth: i takes i ^ 1.
// Also decides which clusters survive the iteration (keep; the right one of a merging pair does not).
// Contract: threads i < state.clusterCount (indirect); reads the cluster texels; writes nearest[i], keep[i].
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "shared/bvh_node.h"
#include "lib/ploc.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };
layout(set = 0, binding = 0) uniform samplerBuffer clusters;

// The cluster that cluster i picks (i itself only when it is alone).
uint nearestOf(uint i, uint m) {
    if (pc.radius == 0u) return (i ^ 1u) < m ? i ^ 1u : i;
    vec3 lo = texelFetch(clusters, int(2u * i)).xyz;
    vec3 hi = texelFetch(clusters, int(2u * i + 1u)).xyz;
    uint best = i;
    float bestArea = 1.0 / 0.0;
    uint first = i > pc.radius ? i - pc.radius : 0u;
    uint last = min(m - 1u, i + pc.radius);
    for (uint j = first; j <= last; ++j) {
        vec3 otherLo = texelFetch(clusters, int(2u * j)).xyz;
        vec3 otherHi = texelFetch(clusters, int(2u * j + 1u)).xyz;
        float area = plocHalfArea(min(lo, otherLo), max(hi, otherHi));
        bool better = j != i && (best == i || plocPairBefore(area, i, j, bestArea, best));
        best = better ? j : best;
        bestArea = better ? area : bestArea;
    }
    return best;
}

void main() {
    uint i = linearInvocationIndex();
    uint m = BvhPlocStateRef(pc.state).s.clusterCount;
    if (i >= m) return;
    // The partner's choice is recomputed here rather than read after a barrier: the same search on the
    // same texels gives the same answer, and one dispatch and barrier fewer per iteration matter more on
    // lavapipe (tens of microseconds each) than a second search of 17 texel pairs.
    uint j = nearestOf(i, m);
    bool mutual = j != i && nearestOf(j, m) == i;
    UintArray(pc.nearest).v[i] = j;
    // Two clusters that chose each other merge into the left one's slot; the right one is dropped.
    UintArray(pc.keep).v[i] = mutual && j < i ? 0u : 1u;
}
