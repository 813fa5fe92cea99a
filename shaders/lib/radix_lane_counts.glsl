// Digit counts per lane, the texel-path histogram of prims/radix_histogram and of bvh/morton's fused first
// pass: lane l's counter for digit d of chunk c is texel (c * kSubgroupSize + l) * RT_LANE_COUNT_BUCKETS + d
// of RT_LANE_COUNT_IMAGE (RadixKeyTexels' R32UI scratch). A lane that owns its counters needs no atomic: on
// lavapipe an atomic is a loop over the lanes that builds its result vector on the stack whether or not
// the shader uses it, each pass stalling on the last (lib/prims_radix.glsl); imageLoad, an add and
// imageStore do not (docs/prims.md). The including shader defines RT_LANE_COUNT_IMAGE and
// RT_LANE_COUNT_BUCKETS (a power of two, a multiple of the subgroup size).
#ifndef RT_LIB_RADIX_LANE_COUNTS_GLSL
#define RT_LIB_RADIX_LANE_COUNTS_GLSL

#include "lib/common.glsl"

// This lane's first counter of `chunk`, zeroed. RT_LANE_COUNT_BUCKETS loop iterations: with at most
// RadixSort::kMaxChunkRows rows of counting after them, within lavapipe's 65535 per subgroup.
int laneCountsStart(uint chunk) {
    int mine = int((chunk * kSubgroupSize + gl_SubgroupInvocationID) * RT_LANE_COUNT_BUCKETS);
    for (uint d = 0u; d < RT_LANE_COUNT_BUCKETS; ++d) imageStore(RT_LANE_COUNT_IMAGE, mine + int(d), uvec4(0u));
    return mine;
}

void laneCountsAdd(int mine, uint digit) {
    int counter = mine + int(digit);
    imageStore(RT_LANE_COUNT_IMAGE, counter, uvec4(imageLoad(RT_LANE_COUNT_IMAGE, counter).x + 1u));
}

// Sums the lanes' counters of `chunk` into histogram[d * chunkCount + chunk]. Every lane of the subgroup
// calls it after its last laneCountsAdd.
void laneCountsWriteHistogram(uint chunk, uint chunkCount, uint64_t histogramAddress) {
    subgroupBarrier();  // orders image memory too
    UintArray histogram = UintArray(histogramAddress);
    int chunkCounters = int(chunk * kSubgroupSize * RT_LANE_COUNT_BUCKETS);
    [[unroll]] for (uint r = 0u; r < RT_LANE_COUNT_BUCKETS / kSubgroupSize; ++r) {
        uint d = r * kSubgroupSize + gl_SubgroupInvocationID;
        uint sum = 0u;
        [[unroll]] for (uint l = 0u; l < kSubgroupSize; ++l)
            sum += imageLoad(RT_LANE_COUNT_IMAGE, chunkCounters + int(l * RT_LANE_COUNT_BUCKETS + d)).x;
        histogram.v[d * chunkCount + chunk] = sum;
    }
}

#endif
