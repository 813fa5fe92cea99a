#version 460
// One thread turns a queue's length (a GPU counter) into the indirect dispatches that consume it: the
// trace kernel's VkDispatchIndirectCommand with its interleaved group order (engine/vk/group_order.h:
// stride near count / golden ratio, coprime to the count), optionally a second pass's over the same
// queue, and a copy of the length for the host's per-bounce statistics. Group counts above maxGroupsX
// fold into x * y (shaders use linearGroupIndex and skip groups past the count).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/pt.h"
#include "lib/common.glsl"

layout(push_constant, scalar) uniform Push { PtQueueArgsPush pc; };

uint gcd(uint a, uint b) {
    for (uint i = 0u; i < 64u && b != 0u; ++i) {  // Euclid: fewer than 48 steps for 32-bit values
        uint t = a % b;
        a = b;
        b = t;
    }
    return a;
}

void writeDispatch(UintArray args, uint word, uint groups) {
    uint x = min(groups, pc.maxGroupsX);
    uint y = groups == 0u ? 1u : (groups + x - 1u) / x;
    args.v[word] = x;
    args.v[word + 1u] = groups == 0u ? 0u : y;
    args.v[word + 2u] = 1u;
}

void main() {
    UintArray counters = UintArray(pc.counters);
    UintArray args = UintArray(pc.args);
    uint count = counters.v[pc.countWord];
    counters.v[pc.statWord] = count;
    uint groups = (count + pc.traceWorkgroup - 1u) / pc.traceWorkgroup;
    writeDispatch(args, pc.traceArgsWord, groups);
    uint stride = 1u;
    if (groups >= 3u) {
        stride = uint(float(groups) * 0.6180339887);
        for (uint i = 0u; i < 1024u && gcd(stride, groups) != 1u; ++i) ++stride;
        if (gcd(stride, groups) != 1u) stride = 1u;
    }
    args.v[pc.traceOrderWord] = stride;
    args.v[pc.traceOrderWord + 1u] = groups;
    if (pc.otherArgsWord != kPtNoTexture)
        writeDispatch(args, pc.otherArgsWord, (count + pc.otherWorkgroup - 1u) / pc.otherWorkgroup);
}
