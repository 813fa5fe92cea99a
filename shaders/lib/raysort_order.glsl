// The queue entry a trace-stage invocation handles when the ray sorter gave the stage its order
// (shared/raysort.h, RaySortTraceOrder at TracePush::groupOrder; pt_extend.comp and pt_shadow.comp are built
// with kRaySortTraceOrder = true for that): the work-group's block comes from the interleaved group order as
// always (traceGroupIndex); with packets the block is a packet, a range of sorted positions with one key
// (its lanes past the packet's rays hold none), else kWorkgroupSize consecutive sorted positions; with a
// permutation the position names the queue entry through it, else the queue is already in sorted order.
// Needs lib/traverse.glsl (traceGroupIndex).
#ifndef RT_LIB_RAYSORT_ORDER_GLSL
#define RT_LIB_RAYSORT_ORDER_GLSL

#include "shared/raysort.h"

layout(constant_id = 7) const bool kRaySortTraceOrder = false;  // kRaySortSpecTraceOrder

layout(buffer_reference, scalar, buffer_reference_align = 8) buffer RaySortTraceOrderRef {
    RaySortTraceOrder o;
};
layout(buffer_reference, std430, buffer_reference_align = 8) buffer RaySortPacketArray { uvec2 v[]; };

// The entry of this invocation among `count` queued rays; `valid` false when it holds none.
uint raySortTraceEntry(TracePush p, uint count, out bool valid) {
    uint block = traceGroupIndex(p);
    RaySortTraceOrder order = RaySortTraceOrderRef(p.groupOrder).o;
    uint position;
    if (order.packets != 0ul) {
        bool inRange = block < order.groupCount;
        uvec2 packet = RaySortPacketArray(order.packets).v[inRange ? block : 0u];
        position = packet.x + gl_LocalInvocationIndex;
        valid = inRange && gl_LocalInvocationIndex < packet.y;
    } else {
        position = block * kWorkgroupSize + gl_LocalInvocationIndex;
        valid = position < count;
    }
    if (order.permutation != 0ul) position = UintArray(order.permutation).v[valid ? position : 0u];
    return valid ? position : 0u;
}

#endif
