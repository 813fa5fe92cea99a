#version 460
// Scan step of the reduce-then-scan prefix sum (see scan_reduce.comp): each tile scans its elements and adds
// its offset, the exclusive scan of the tile sums one level up. The top level is a single tile with no
// offsets; it also writes the grand total to pc.totalAddress when that is non-zero.
// Each invocation owns kItemsPerThread consecutive elements ("blocked" arrangement): it sums them serially,
// one workgroup scan combines the per-invocation sums, and it writes its own elements back, so
// input == output (in place) is safe. Contract: reads input[0 .. len) and offsets[0 .. tiles), writes
// output[0 .. len), exclusive or inclusive (kScanInclusive).
#extension GL_GOOGLE_include_directive : require
#include "shared/prims.h"
#include "lib/common.glsl"
#include "lib/prims_count.glsl"
#include "lib/scan.glsl"

layout(constant_id = 2) const uint kItemsPerThread = 8;
layout(constant_id = 3) const uint kPairLoads = 0;  // input and output 8-byte aligned: uint64 pairs
layout(push_constant, scalar) uniform Push { ScanPush pc; };

void main() {
    const uint tileSize = kWorkgroupSize * kItemsPerThread;
    uint n = levelLength(primCount(pc.countAddress, pc.hostCount, pc.maxCount), pc.level, tileSize);
    uint tile = linearGroupIndex();
    // Tile 0 always runs so that the top level writes a total of 0 for an empty input.
    if (tile >= max(divCeil(n, tileSize), 1u)) return;
    bool inclusive = (pc.flags & kScanInclusive) != 0u;
    bool normalize = (pc.flags & kScanNormalize) != 0u;
    UintArray src = UintArray(pc.src);
    uint first = tile * tileSize + gl_LocalInvocationIndex * kItemsPerThread;
    uint values[kItemsPerThread];
    uint sum = 0u;
    if (kPairLoads != 0u) {
        // kItemsPerThread is even, so pairs never straddle invocations; the last odd element goes alone.
        [[unroll]] for (uint i = 0u; i < kItemsPerThread; i += 2u) {
            uint idx = first + i;
            uvec2 x = uvec2(0u);
            if (idx + 1u < n) {
                x = unpackUint2x32(Uint64Array(pc.src).v[idx / 2u]);
            } else if (idx < n) {
                x.x = src.v[idx];
            }
            values[i] = normalize ? min(x.x, 1u) : x.x;
            values[i + 1u] = normalize ? min(x.y, 1u) : x.y;
            sum += values[i] + values[i + 1u];
        }
    } else {
        [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
            uint idx = first + i;
            uint x = idx < n ? src.v[idx] : 0u;
            x = normalize ? min(x, 1u) : x;
            values[i] = x;
            sum += x;
        }
    }
    uint total;
    uint prefix = workgroupExclusiveAdd(sum, total);
    if (pc.offsets != 0ul) prefix += UintArray(pc.offsets).v[tile];
    UintArray dst = UintArray(pc.dst);
    [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
        uint before = prefix;
        prefix += values[i];
        values[i] = inclusive ? prefix : before;
    }
    if (kPairLoads != 0u) {
        [[unroll]] for (uint i = 0u; i < kItemsPerThread; i += 2u) {
            uint idx = first + i;
            if (idx + 1u < n) {
                Uint64Array(pc.dst).v[idx / 2u] = packUint2x32(uvec2(values[i], values[i + 1u]));
            } else if (idx < n) {
                dst.v[idx] = values[i];
            }
        }
    } else {
        [[unroll]] for (uint i = 0u; i < kItemsPerThread; ++i) {
            uint idx = first + i;
            if (idx < n) dst.v[idx] = values[i];
        }
    }
    if (pc.offsets == 0ul && pc.totalAddress != 0ul && gl_LocalInvocationIndex == 0u)
        UintArray(pc.totalAddress).v[0] = total;
}
