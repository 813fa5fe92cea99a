#version 460
// Downsweep of one LSD radix-sort pass (see radix_histogram.comp): moves each key-value pair of a chunk to
// its digit's running offset, which starts at histogram[digit * chunkCount + chunk] (the exclusive scan of
// the digit counts, digit-major, done between the two kernels).
// Stable ranking: a chunk is visited in rows of kSubgroupSize consecutive keys, so (row, lane) is input
// order. Within a row, each lane counts the lanes below it with the same digit and all lanes with it; every
// lane then advances its digit's offset (in shared memory, private to the subgroup) past the row's keys of
// that digit, so the lanes of one digit store the same value. (Until 2026-12-14 only the last lane of each
// digit stored: on llvmpipe a shared store is a loop over the lanes that branches on each lane's mask, and
// a data-dependent mask mispredicted there; spheres-1M bvh/sort/scatter -7 %, docs/prims.md.)
// Two ways to find equal digits, chosen by kMatchWithShuffles:
//  - ballots: one subgroupBallot per digit bit narrows the lanes with an equal digit (the "warp-level
//    multisplit" of Ashkiani et al., "GPU Multisplit", PPoPP 2016, sec. 4); uvec4 ballots work up to 128
//    lanes; cost one ballot per digit bit per row whatever the subgroup size, the right choice on 32- and
//    64-wide GPUs.
//  - shuffles: kSubgroupSize - 1 rotations compare every lane with every other; on lavapipe a shuffle is
//    one vector permute while a ballot is a loop over the lanes, so this is ~4x cheaper at 8 lanes.
// Contract: reads keysIn/valuesIn[0 .. n) and the scanned histogram; writes keysOut/valuesOut[0 .. n)
// (values only with kHasValues) and, from texels, the running offsets of its chunks.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"

layout(constant_id = 2) const uint kKeyWords = 1;
layout(constant_id = 3) const uint kMatchWithShuffles = 0;
// 0: keys only (RadixSortBuffers without values), for keys that carry their payload in their high bits.
layout(constant_id = 4) const uint kHasValues = 1;
// The digit width (RadixSortOptions::digitBits): 1 << kDigitBits buckets, a multiple of the subgroup size.
layout(constant_id = 5) const uint kDigitBits = 8;
const uint kBuckets = 1u << kDigitBits;
// 6: keys from texels (lib/prims_radix.glsl).
layout(push_constant, scalar) uniform Push { RadixPush pc; };

#include "lib/prims_radix.glsl"

const uint kSubgroups = kWorkgroupSize / kSubgroupSize;
// sOffsets[s * kBuckets + d]: where subgroup s writes its next key with digit d.
shared uint sOffsets[kSubgroups * kBuckets];
// With the keys from texels (kKeysFromTexels), the running offsets live in set 0 binding 1 instead,
// chunk c's at [c * kBuckets, (c + 1) * kBuckets) (RadixKeyTexels): on lavapipe a shared load is a loop over
// the 8 lanes whose passes stall on each other (lib/prims_radix.glsl), an imageLoad a gather. The offsets
// are a private copy in chunk order: in place in the digit-major histogram, each digit's offset in its own
// cache line, the scatter ran 1.4x slower. spheres-1M bvh/sort/scatter x0.65 (docs/prims.md).
layout(set = 0, binding = 1, r32ui) uniform coherent uimageBuffer radixRunningOffsets;

uint runningOffset(uint base, uint digit) {
    if (kKeysFromTexels) return imageLoad(radixRunningOffsets, int(base + digit)).x;
    return sOffsets[base + digit];
}

void setRunningOffset(uint base, uint digit, uint offset) {
    if (kKeysFromTexels) {
        imageStore(radixRunningOffsets, int(base + digit), uvec4(offset));
    } else {
        sOffsets[base + digit] = offset;
    }
}

// For this lane's digit among the valid lanes: how many lower lanes share it, and how many lanes in all.
void matchDigit(uint digit, bool valid, out uint rank, out uint count) {
    uint lane = gl_SubgroupInvocationID;
    if (kMatchWithShuffles != 0u) {
        uint mine = valid ? digit : 0xFFFFFFFFu;  // invalid lanes match nothing valid
        rank = 0u;
        uint above = 0u;
        [[unroll]] for (uint j = 1u; j < kSubgroupSize; ++j) {
            uint other = (lane + j) & (kSubgroupSize - 1u);
            bool same = subgroupShuffle(mine, other) == mine;
            rank += (same && other < lane) ? 1u : 0u;
            above += (same && other > lane) ? 1u : 0u;
        }
        count = rank + 1u + above;
    } else {
        uvec4 peers = subgroupBallot(valid);
        [[unroll]] for (uint b = 0u; b < kDigitBits; ++b) {
            bool bit = ((digit >> b) & 1u) != 0u;
            uvec4 votes = subgroupBallot(bit);
            peers &= bit ? votes : ~votes;
        }
        rank = subgroupBallotExclusiveBitCount(peers);
        count = subgroupBallotBitCount(peers);
    }
}

void main() {
    uint chunkSize = pc.chunkRows * kSubgroupSize;
    uint n = primCount(pc.countAddress, pc.hostCount, pc.maxCount);
    uint chunkCount = divCeil(n, chunkSize);
    uint chunk = linearGroupIndex() * kSubgroups + gl_SubgroupID;
    if (chunk >= chunkCount) return;  // uniform per subgroup
    uint lane = gl_SubgroupInvocationID;
    uint offsets = kKeysFromTexels ? chunk * kBuckets : gl_SubgroupID * kBuckets;
    UintArray histogram = UintArray(pc.histogram);
    [[unroll]] for (uint r = 0u; r < kBuckets / kSubgroupSize; ++r) {
        uint d = r * kSubgroupSize + lane;
        setRunningOffset(offsets, d, histogram.v[d * chunkCount + chunk]);
    }
    // subgroupBarrier() orders image memory too. An explicit memoryBarrierImage() in the row loop made the
    // scatter 1.7x slower on lavapipe, which lowers it to a work-group control barrier.
    subgroupBarrier();

    uint rowStart = chunk * chunkSize;
    uint rowEnd = min(n, rowStart + chunkSize);
    for (; rowStart < rowEnd; rowStart += kSubgroupSize) {
        uint idx = rowStart + lane;
        bool valid = idx < rowEnd;
        uvec2 key = uvec2(0u);
        uint value = 0u;
        if (valid) {
            key = loadInputKey(idx);
            if (kHasValues != 0u) value = UintArray(pc.valuesIn).v[idx];
        }
        uint digit = keyDigit(key);
        uint rank;
        uint count;
        matchDigit(digit, valid, rank, count);
        uint pos = runningOffset(offsets, digit) + rank;
        // Every lane has read its digit's offset before any lane advances it, and the advance is visible to
        // the next row.
        subgroupBarrier();
        // count != 0 always holds for a valid lane; the test gives count a second, vector use. llvmpipe's LLVM
        // otherwise rewrites extractelement(f(v), lane) as f(extractelement(v, lane)) through every
        // single-use vector op, so the counting (seven compares and adds) ran lane by lane inside the
        // store's lane loop: spheres-1M bvh/sort/scatter x0.82-0.86 with the test (docs/prims.md).
        if (valid && count != 0u) setRunningOffset(offsets, digit, pos - rank + count);
        subgroupBarrier();
        if (valid) {
            storeKey(pc.keysOut, pos, key);
            if (kHasValues != 0u) UintArray(pc.valuesOut).v[pos] = value;
        }
    }
}
