#version 460
// Upsweep of one LSD radix-sort pass (reduce-then-scan: Merrill & Grimshaw, "High Performance and Scalable
// Radix Sorting", 2011, sec. 4; no work-group ever waits for another, as lavapipe requires).
// The unit of work is a chunk: pc.chunkRows rows of kSubgroupSize consecutive keys owned by one subgroup,
// so a subgroup never synchronizes with the others in its workgroup (kSubgroups independent chunks share
// a dispatch). Each subgroup counts its chunk's digits with shared-memory atomics in its own 256 counters,
// or, with the keys from texels (CPU devices), each lane in its own counters in set 0 binding 1.
// Contract: reads keysIn[0 .. n); writes histogram[d * chunkCount + c] for every digit d and chunk c (and,
// from texels, the lane counters of its chunks).
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
// 3: the scatter's ranking choice, unused here; 4: the digit width (RadixSortOptions::digitBits); 5: unused;
// 6: keys from texels (lib/prims_radix.glsl).
layout(constant_id = 4) const uint kDigitBits = 8;
const uint kBuckets = 1u << kDigitBits;  // a multiple of the subgroup size (RadixSort checks)
layout(push_constant, scalar) uniform Push { RadixPush pc; };

#include "lib/prims_radix.glsl"

const uint kSubgroups = kWorkgroupSize / kSubgroupSize;
shared uint sCounts[kSubgroups * kBuckets];
// With the keys from texels (CPU devices), each lane counts in its own counters (lib/radix_lane_counts.glsl):
// spheres-1M bvh/sort/histogram x0.52 against the shared atomics.
layout(set = 0, binding = 1, r32ui) uniform coherent uimageBuffer radixLaneCounts;
#define RT_LANE_COUNT_IMAGE radixLaneCounts
#define RT_LANE_COUNT_BUCKETS kBuckets
#include "lib/radix_lane_counts.glsl"

void countPerLane(uint chunk, uint chunkCount, uint chunkSize, uint n) {
    int mine = laneCountsStart(chunk);
    uint last = min(n, (chunk + 1u) * chunkSize);
    for (uint idx = chunk * chunkSize + gl_SubgroupInvocationID; idx < last; idx += kSubgroupSize)
        laneCountsAdd(mine, keyDigit(loadInputKey(idx)));
    laneCountsWriteHistogram(chunk, chunkCount, pc.histogram);
}

void main() {
    uint chunkSize = pc.chunkRows * kSubgroupSize;
    uint n = primCount(pc.countAddress, pc.hostCount, pc.maxCount);
    uint chunkCount = divCeil(n, chunkSize);
    uint chunk = linearGroupIndex() * kSubgroups + gl_SubgroupID;
    if (chunk >= chunkCount) return;  // uniform per subgroup
    if (kKeysFromTexels) {
        countPerLane(chunk, chunkCount, chunkSize, n);
        return;
    }
    uint lane = gl_SubgroupInvocationID;
    uint counts = gl_SubgroupID * kBuckets;
    [[unroll]] for (uint r = 0u; r < kBuckets / kSubgroupSize; ++r) sCounts[counts + r * kSubgroupSize + lane] = 0u;
    subgroupBarrier();
    uint first = chunk * chunkSize + lane;
    uint last = min(n, (chunk + 1u) * chunkSize);
    for (uint idx = first; idx < last; idx += kSubgroupSize) atomicAdd(sCounts[counts + keyDigit(loadInputKey(idx))], 1u);
    subgroupBarrier();
    UintArray histogram = UintArray(pc.histogram);
    [[unroll]] for (uint r = 0u; r < kBuckets / kSubgroupSize; ++r) {
        uint d = r * kSubgroupSize + lane;
        histogram.v[d * chunkCount + chunk] = sCounts[counts + d];
    }
}
