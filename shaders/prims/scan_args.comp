#version 460
// The indirect dispatch sizes of a prefix sum whose count is on the GPU (engine/prims/prefix_scan.cpp):
// level l gets one work-group per tile of its length for this count, at least one, as the host plan does
// for the maximum count. Without it every level is dispatched for the maximum, and the work-groups past
// the count only return: on lavapipe that is most of the cost of a short scan over a long buffer (the
// PLOC iterations, where the live count shrinks each time).
// Contract: one invocation; reads the count; writes args[0 .. levels).
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(push_constant, scalar) uniform Push { ScanArgsPush pc; };

void main() {
    if (linearInvocationIndex() != 0u) return;
    uint n = primCount(pc.countAddress, 0u, pc.maxCount);
    UVec4Array args = UVec4Array(pc.args);
    for (uint level = 0u; level < pc.levels; ++level) {
        uint groups = max(1u, divCeil(levelLength(n, level, pc.tileSize), pc.tileSize));
        uint x = min(groups, pc.maxGroupsX);
        args.v[level] = uvec4(x, divCeil(groups, x), 1u, 0u);
    }
}
