#version 460
// bvh/hierarchy (--bvh karras), pass 1 of 2: the split position of the root of the binary radix tree over
// the sorted, index-augmented codes (Karras 2012 §4), so that lbvh_bottom_up.comp knows every node's
// bvh_node.h id (bvhCanonicalId: split position, the root's swapped with 0) before the root exists.
// The root splits where the first bit in which codes 0 and n - 1 differ turns from 0 to 1 (the codes
// share every bit above it, so it is monotonic in the sorted order): a binary search. When all codes are
// equal the index decides: the root splits at 2^msb(n - 1) - 1. Also writes the whole tree of 0 or 1
// triangles, which has no inner node to build bottom-up.
// Contract: one invocation; reads keys[n] (sorted) and for n = 1 triangle 0 (geometry texels); writes header.rootNode
// and rootSplit, parents[0] = kBvhInvalidIndex, and for n < 2 nodes[0] (and primIds[0]).
#extension GL_GOOGLE_include_directive : require
#include "shared/bvh_build.h"
#include "shared/bvh_node.h"
#include "lib/common.glsl"
#include "lib/aabb.glsl"
#include "lib/morton.glsl"
#include "lib/geometry_texels.glsl"

layout(push_constant, scalar) uniform Push { BvhRootPush pc; };

void main() {
    if (linearInvocationIndex() != 0u) return;
    uint n = pc.primCount;
    UintArray(pc.parents).v[0] = kBvhInvalidIndex;
    if (n < 2u) {
        vec4 emptyLo = vec4(aabbEmptyMin(), uintBitsToFloat(kBvhInvalidIndex));
        vec4 emptyHi = vec4(aabbEmptyMax(), uintBitsToFloat(0u));
        BvhNode root = BvhNode(emptyLo, emptyHi, emptyLo, emptyHi);
        if (n == 1u) {
            vec3 lo, hi;
            geometryTriangleBox(0u, lo, hi);
            root.leftMin = vec4(lo, uintBitsToFloat(0u));
            root.leftMax = vec4(hi, uintBitsToFloat(1u));
            UintArray(pc.primIds).v[0] = 0u;  // nothing else writes it when 30-bit keys carry the ids
        }
        BvhNodeArray(pc.nodes).v[0] = root;
        return;
    }
    uint64_t first = mortonLoadKey(pc.keys, 0u);
    uint64_t diff = first ^ mortonLoadKey(pc.keys, n - 1u);
    uint split;
    if (diff == 0ul) {
        split = (1u << uint(findMSB(n - 1u))) - 1u;
    } else {
        uint bit = 63u - clz64(diff);
        // Invariant: position lo has the bit clear, position hi has it set.
        uint lo = 0u, hi = n - 1u;
        for (uint step = 0u; step < 32u && hi - lo > 1u; ++step) {
            uint mid = lo + (hi - lo) / 2u;
            if (((mortonLoadKey(pc.keys, mid) >> bit) & 1ul) != 0ul) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        split = lo;
    }
    BvhBuildHeaderRef header = BvhBuildHeaderRef(pc.header);
    header.h.rootNode = 0u;
    header.h.rootSplit = split;
}
