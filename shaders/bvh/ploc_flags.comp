#version 460
// bvh/hierarchy (--bvh ploc): which clusters survive this iteration. Two clusters that chose each other
// merge into the left one's slot; the right one is dropped (keep 0). Everyone else stays as it is.
// Contract: threads i < state.clusterCount (indirect); reads nearest; writes keep[i].
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };

void main() {
    uint i = linearInvocationIndex();
    uint m = BvhPlocStateRef(pc.state).s.clusterCount;
    if (i >= m) return;
    UintArray nearest = UintArray(pc.nearest);
    uint j = nearest.v[i];
    bool mutual = j != i && nearest.v[j] == i;
    UintArray(pc.keep).v[i] = mutual && j < i ? 0u : 1u;
}
