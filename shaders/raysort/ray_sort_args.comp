#version 460
// raysort/args: one invocation turns a count the GPU just produced (the queue's length, the chunks, runs or
// packets) into the indirect dispatches of the passes that consume it, so the sorter never waits for the
// host: ceil(count / groupSizeA) work-groups at argsA and optionally ceil(count / groupSizeB) at argsB, with
// that dispatch's interleaved work-group order (engine/vk/group_order.h: a stride near groupCount / golden
// ratio, coprime to it; as shaders/pt/pt_queue_args.comp computes it for the renderer's own trace stages)
// in a RaySortTraceOrder. Group counts past maxGroupsX fold into x * y (linearGroupIndex).
// Contract: one invocation; reads the count; writes argsA, argsB and the order's first two words.
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { RaySortArgsPush pc; };

uint divCeil(uint n, uint d) { return n / d + (n % d != 0u ? 1u : 0u); }

uint gcd(uint a, uint b) {
    for (uint i = 0u; i < 64u && b != 0u; ++i) {  // Euclid: fewer than 48 steps for 32-bit values
        uint t = a % b;
        a = b;
        b = t;
    }
    return a;
}

void writeDispatch(uint64_t address, uint groups) {
    uint x = max(min(groups, pc.maxGroupsX), 1u);
    UVec4Array(address).v[0] = uvec4(x, groups == 0u ? 0u : divCeil(groups, x), 1u, 0u);
}

void main() {
    if (linearInvocationIndex() != 0u) return;
    uint count = min(UintArray(pc.countAddress).v[0], pc.maxCount);
    writeDispatch(pc.argsA, divCeil(count, pc.groupSizeA));
    if (pc.argsB == 0ul) return;
    uint groups = divCeil(count, pc.groupSizeB);
    writeDispatch(pc.argsB, groups);
    if (pc.order == 0ul) return;
    uint stride = 1u;
    if (groups >= 3u) {
        stride = uint(float(groups) * 0.6180339887);
        for (uint i = 0u; i < 64u && gcd(stride, groups) != 1u; ++i) ++stride;
        if (gcd(stride, groups) != 1u) stride = 1u;
    }
    UintArray order = UintArray(pc.order);
    order.v[0] = stride;
    order.v[1] = groups;
}
