#version 460
// bvh/hierarchy (--bvh ploc): between iterations, the survivors become the clusters, and the next
// iteration's passes get an indirect dispatch of one thread per cluster; none once kBvhPlocFinishCount or
// fewer are left (ploc_finish takes them), so iterations recorded past that cost only their empty
// dispatches, and their scans (of stale flags) are ignored here. Group counts past maxGroupsX fold into
// x * y as CommandRecorder::dispatchGroups does (linearGroupIndex undoes it).
// Contract: one invocation; reads state; writes state.clusterCount, state.current and state.args.
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { BvhPlocPush pc; };

void main() {
    if (linearInvocationIndex() != 0u) return;
    BvhPlocStateRef state = BvhPlocStateRef(pc.state);
    uint m = state.s.clusterCount;
    if (m > kBvhPlocFinishCount) {  // the iteration before ran: its survivors are in array outParity
        m = state.s.nextCount;
        state.s.clusterCount = m;
        state.s.current = pc.outParity;
    }
    uint groups = m > kBvhPlocFinishCount ? (m + kBvhWorkgroupSize - 1u) / kBvhWorkgroupSize : 0u;
    uint x = min(groups, pc.maxGroupsX);
    uint y = x == 0u ? 1u : (groups + x - 1u) / x;
    state.s.args = uvec4(x, y, 1u, 0u);
}
