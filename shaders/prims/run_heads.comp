#version 460
// Head flags for runs of equal keys: flags[i] = 1 where a run starts (i == 0 or key[i] != key[i-1]), else 0.
// The ray sorter marks runs of equal ray hashes this way before compressing them (Garanzha & Loop, "Fast
// Ray Sorting and Breadth-First Packet Traversal for GPU Ray Tracing", 2010, sec. 3.2).
// Keys are uint32 or, with kKeyWords = 2, uint64. Contract: reads keys[0 .. n), writes flags[0 .. n).
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
layout(push_constant, scalar) uniform Push { RunHeadsPush pc; };

void main() {
    uint n = primCount(pc.countAddress, pc.hostCount, pc.maxCount);
    uint i = linearInvocationIndex();
    if (i >= n) return;
    uint prev = i == 0u ? 0u : i - 1u;  // no load before element 0
    bool differs;
    if (kKeyWords == 2u) {
        Uint64Array keys = Uint64Array(pc.keys);
        differs = keys.v[i] != keys.v[prev];
    } else {
        UintArray keys = UintArray(pc.keys);
        differs = keys.v[i] != keys.v[prev];
    }
    UintArray(pc.flags).v[i] = (i == 0u || differs) ? 1u : 0u;
}
