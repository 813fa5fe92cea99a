#version 460
// bvh/hierarchy (--bvh ploc): between iterations, the survivors become the clusters, and the next
// iteration's passes get an indirect dispatch of one thread per cluster; none once one cluster (the root)
// is left, so iterations recorded past the end cost only their empty dispatches. Group counts past
// maxGroupsX fold into x * y as CommandRecorder::dispatchGroups does (linearGroupIndex undoes it).
// Contract: one invocation; reads state.nextCount; writes state.clusterCount and state.args.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };

void main() {
    if (linearInvocationIndex() != 0u) return;
    BvhPlocStateRef state = BvhPlocStateRef(pc.state);
    uint m = state.s.nextCount;
    state.s.clusterCount = m;
    uint groups = m > 1u ? (m + kBvhWorkgroupSize - 1u) / kBvhWorkgroupSize : 0u;  // the sized passes' groups
    uint x = min(groups, pc.maxGroupsX);
    uint y = x == 0u ? 1u : (groups + x - 1u) / x;
    state.s.args = uvec4(x, y, 1u, 0u);
}
