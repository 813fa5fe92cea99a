#version 460
// bvh/morton, step 2: the Morton code of each triangle's centre point (the barycentre or the centre of its
// box, the seed's two choices) on the 2^k lattice over the scene box scaled to the unit cube
// (lib/morton.glsl has the seed's bit order; or, by default, on cubic cells: MortonLattice), with the
// triangle id the sort carries along.
// Key layout (lib/morton.glsl, mortonLoadKey): 30-bit codes travel as one uint64_t per triangle, code in
// the low word and triangle id in the high one, so the sort is keys-only and reads and writes one 8-byte
// word per pair; 63-bit codes fill their own uint64_t and the ids go to primIds as the sort's values.
// Specialization constant 3 (lib/geometry_texels.glsl): box-pair geometry (GpuSceneGeometry::fromBoxes).
// Contract: reads the geometry texels and header's scene box (after bvh/bounds); writes keys[i], and for
// 63-bit codes primIds[i] = i.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "shared/bvh_build.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"
#include "lib/morton.glsl"
#define RT_GEOMETRY_BOX_PAIRS_ID 3
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhMortonPush pc; };

// Specialization constants 4 and 5: with kFusedBuckets > 0 this pass also counts the first radix-sort pass's
// digits (the code's low log2(kFusedBuckets) bits) exactly as prims/radix_histogram does, so bvh/sort skips
// that kernel and its read of every key (RadixSort::record's firstHistogramRecorded): each subgroup owns a
// chunk of pc.chunkRows rows of kSubgroupSize triangles (kFusedSubgroups chunks per work-group) and writes
// its counts to pc.histogram[d * chunkCount + chunk].
layout(constant_id = 4) const uint kFusedBuckets = 0;
layout(constant_id = 5) const uint kFusedSubgroups = 1;
shared uint sDigitCounts[kFusedBuckets * kFusedSubgroups + 1u];  // + 1: never empty
// Specialization constant 6 (MortonHistogramFusion::perLaneCounters): each lane counts in its own counters
// in set 1 binding 1 (the sort's RadixKeyTexels scratch, lib/radix_lane_counts.glsl), as prims/radix_histogram
// does with texel keys, instead of with shared atomics.
layout(constant_id = 6) const bool kFusedPerLane = false;
layout(set = 1, binding = 1, r32ui) uniform coherent uimageBuffer laneCounts;
#define RT_LANE_COUNT_IMAGE laneCounts
#define RT_LANE_COUNT_BUCKETS kFusedBuckets
#include "lib/radix_lane_counts.glsl"

// Triangle i's key (and for 63-bit codes its id), written; returns its code.
uint64_t writeKey(uint i, vec3 sceneLo, vec3 sceneHi, out bool guard) {
    vec3 a, b, c;
    geometryTriangleVertices(i, a, b, c);
    vec3 lo = min(min(a, b), c);
    vec3 hi = max(max(a, b), c);
    // precise: the CPU reference evaluates (lo + hi) / 2 and (a + b + c) / 3 in the same order.
    precise vec3 centre = pc.centroidMode == kBvhCentroidBBox ? (lo + hi) * 0.5 : (a + b + c) / 3.0;
    uint64_t code = mortonEncode(mortonLattice(centre, sceneLo, sceneHi, pc.cubeLattice != 0u));
    // Never true: codeGuard is 0 and every code is below 2^63. The comparison only gives `code` a second,
    // vector use. LLVM under llvmpipe otherwise moves extractelement(f(v), lane) through every single-use
    // vector op, so a value computed only to be stored (the bit interleave) ran lane by lane in scalar code
    // inside the key store's loop over the lanes: spheres-1M bvh/morton 9.2 -> 7.5 ms (docs/bvh.md). The
    // form matters: compared with ~codeGuard instead, the chain stayed scalar.
    guard = code == uint64_t(pc.codeGuard) - 1ul;
    if (guard) return code;
    if (kMortonBits == 30u) {
        Uint64Array(pc.keys).v[i] = code | (uint64_t(i) << 32);
    } else {
        Uint64Array(pc.keys).v[i] = code;
        UintArray(pc.primIds).v[i] = i;
    }
    return code;
}

void main() {
    // 64-bit loads: llvmpipe loops over the lanes once per component of a global load.
    Uint64Array header = Uint64Array(pc.header);  // sceneMinKey at byte 0, sceneMaxKey at 16
    uvec4 minKey = uvec4(unpackUint2x32(header.v[0]), unpackUint2x32(header.v[1]));
    uvec4 maxKey = uvec4(unpackUint2x32(header.v[2]), unpackUint2x32(header.v[3]));
    vec3 sceneLo = vec3FromOrderedKey(minKey.xyz);
    vec3 sceneHi = vec3FromOrderedKey(maxKey.xyz);
    bool guard;
    if (kFusedBuckets == 0u) {
        uint i = linearInvocationIndex();
        if (i >= pc.primCount) return;
        writeKey(i, sceneLo, sceneHi, guard);
        return;
    }
    uint chunkSize = pc.chunkRows * kSubgroupSize;
    uint chunkCount = pc.primCount / chunkSize + (pc.primCount % chunkSize != 0u ? 1u : 0u);
    uint chunk = linearGroupIndex() * kFusedSubgroups + gl_SubgroupID;
    if (chunk >= chunkCount) return;  // uniform per subgroup
    uint lane = gl_SubgroupInvocationID;
    uint last = min(pc.primCount, (chunk + 1u) * chunkSize);
    if (kFusedPerLane) {
        int mine = laneCountsStart(chunk);
        for (uint i = chunk * chunkSize + lane; i < last; i += kSubgroupSize) {
            uint64_t code = writeKey(i, sceneLo, sceneHi, guard);
            if (!guard) laneCountsAdd(mine, uint(code) & (kFusedBuckets - 1u));
        }
        laneCountsWriteHistogram(chunk, chunkCount, pc.histogram);
        return;
    }
    uint counts = gl_SubgroupID * kFusedBuckets;
    [[unroll]] for (uint r = 0u; r < kFusedBuckets / kSubgroupSize; ++r)
        sDigitCounts[counts + r * kSubgroupSize + lane] = 0u;
    subgroupBarrier();
    for (uint i = chunk * chunkSize + lane; i < last; i += kSubgroupSize) {
        uint64_t code = writeKey(i, sceneLo, sceneHi, guard);
        if (!guard) atomicAdd(sDigitCounts[counts + (uint(code) & (kFusedBuckets - 1u))], 1u);
    }
    subgroupBarrier();
    UintArray histogram = UintArray(pc.histogram);
    [[unroll]] for (uint r = 0u; r < kFusedBuckets / kSubgroupSize; ++r) {
        uint d = r * kSubgroupSize + lane;
        histogram.v[d * chunkCount + chunk] = sDigitCounts[counts + d];
    }
}
