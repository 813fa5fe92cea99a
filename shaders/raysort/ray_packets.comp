#version 460
// raysort/packets (Garanzha and Loop 2010, sec. 3.5; the seed's "partition into ray packets"): ranges of
// the sorted order in which every ray has the same key and that hold at most packetSize rays, one
// work-group of the trace stage each. Runs of equal keys come from the run heads (ray_chunk_order.comp)
// compacted into runStarts; then, with kStep:
//   0  per run: its packet count, ceil(length / packetSize) (then scanned in place: each run's first packet)
//   1  per packet: its run, found by a binary search over those first packets (at most 32 steps, so the
//      work per invocation stays bounded however long a run is: a loop over a run's packets would run into
//      lavapipe's loop limit on a queue of equal keys), and (first position, rays)
// Contract: step 0 reads runStarts [0, runCount) and writes packetsInRun [0, runCount); step 1 reads both
// and writes packets [0, packetCount).
#extension GL_GOOGLE_include_directive : require
#include "shared/raysort.h"
#include "lib/common.glsl"

layout(constant_id = 2) const uint kStep = 0;
layout(push_constant, scalar) uniform Push { RaySortPacketsPush pc; };

layout(buffer_reference, std430, buffer_reference_align = 8) buffer UVec2Array { uvec2 v[]; };

uint divCeil(uint n, uint d) { return n / d + (n % d != 0u ? 1u : 0u); }

void main() {
    uint runs = min(UintArray(pc.runCountAddress).v[0], pc.maxCount);
    uint rays = min(UintArray(pc.rayCountAddress).v[0], pc.maxCount);
    UintArray starts = UintArray(pc.runStarts);
    UintArray firstPacket = UintArray(pc.packetsInRun);
    uint i = linearInvocationIndex();
    if (kStep == 0u) {
        if (i >= runs) return;
        uint end = i + 1u < runs ? starts.v[min(i + 1u, runs - 1u)] : rays;
        firstPacket.v[i] = divCeil(end - starts.v[i], pc.packetSize);
        return;
    }
    uint packets = min(UintArray(pc.packetCountAddress).v[0], pc.maxCount);
    if (i >= packets || runs == 0u) return;
    // The last run whose first packet is at or before i (first packets grow strictly: no run is empty).
    uint lo = 0u, hi = runs - 1u;
    for (uint step = 0u; step < 32u && lo < hi; ++step) {
        uint mid = hi - (hi - lo) / 2u;
        bool after = firstPacket.v[mid] <= i;
        lo = after ? mid : lo;
        hi = after ? hi : mid - 1u;
    }
    uint run = lo;
    uint end = run + 1u < runs ? starts.v[min(run + 1u, runs - 1u)] : rays;
    uint first = starts.v[run] + (i - firstPacket.v[run]) * pc.packetSize;
    UVec2Array(pc.packets).v[i] = uvec2(first, min(pc.packetSize, end - first));
}
